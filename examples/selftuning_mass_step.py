"""The self-tuning regulator after a mass step
===========================================

The self-tuning regulator after the operator's mass steps from 100 to 130 kg (docs/controllers.md).

    python examples/selftuning_mass_step.py

The regulator identifies the suspended mass on line (recursive least squares on the force balance with the
accelerometer under the cushion) and carries it into its pressure reference, so the seat re-centres; with the
identification frozen (``selftuning.adapt = "off"``) the same pole-placement gains leave the seat on its lower
bumper. Two floors: at rest, and a band-limited random floor (0.5-10 Hz, 1 m/s^2 r.m.s.). Prints the mass estimate
and the ride-height error y - y_ref at a few times, when each settles, and the bumper contacts.
"""

import numpy as np

import pneuseat as ps
from pneuseat.layout import A_MHAT, X_Y

STEP_TIME, MASS_AFTER, DURATION = 5.0, 130.0, 30.0
TIMES = (4.9, 5.5, 6.0, 7.0, 8.0, 10.0, 15.0, 20.0, 29.9)


def _settled(t, err, tol, after):
    """Time after ``after`` from which |err| stays within tol (None if it never does)."""
    bad = np.flatnonzero((np.abs(err) > tol) & (t >= after))
    if bad.size == 0:
        return 0.0
    return None if bad[-1] + 1 >= t.size else float(t[bad[-1] + 1] - after)


def run(floor, adapt):
    """One run: (result, mass estimate in kg, ride-height error in mm)."""
    params = ps.load_params("paper").replace(
        {"seat.mass_step_time": STEP_TIME, "seat.mass_after_step": MASS_AFTER, "selftuning.adapt": adapt}
    )
    res = ps.simulate(params, "selftuning", floor, duration=DURATION, on_at=0.0)
    m_hat = res.aux[:, A_MHAT]
    err_mm = 1e3 * res.x[:, X_Y]  # y - y0; the reference is y0 (control.ride_height_offset = 0)
    return res, m_hat, err_mm


def _window_mean(t, v, t_end, width=1.0):
    sel = (t > t_end - width) & (t <= t_end)
    return float(np.mean(v[sel]))


def main(show_plot=True):
    """Mass step with adaptation on and off, floor at rest and random; print the table and return the runs."""
    floors = {
        "floor at rest": None,
        "random floor 1 m/s^2": ps.random_floor(DURATION, seed=1, f_min=0.5, f_max=10.0, rms=1.0),
    }
    runs = {}
    for fname, floor in floors.items():
        for adapt in ("on", "off"):
            res, m_hat, err = run(floor, adapt)
            runs[fname, adapt] = (res, m_hat, err)
            rest = floor is None
            print(
                f"{fname}, adapt {adapt}: mass {res.params.seat.mass:g} -> {MASS_AFTER:g} kg at {STEP_TIME:g} s; "
                f"bumper contacts {res.end_stop_hits}"
            )
            label = "y - y_ref [mm]" if rest else "y - y_ref, 2 s mean [mm]"
            print(f"  {'t [s]':>6s} {'m_hat [kg]':>10s} {label:>24s}")
            for tt in TIMES:
                i = min(int(np.searchsorted(res.t, tt)), res.t.size - 1)
                e = err[i] if rest else _window_mean(res.t, err, res.t[i], 2.0)
                print(f"  {res.t[i]:6.2f} {m_hat[i]:10.2f} {e:24.2f}")
            n = max(1, int(round(2.0 / (res.t[1] - res.t[0]))))  # samples in 2 s
            smooth = err if rest else np.convolve(err, np.ones(n) / n, mode="same")
            t_m = _settled(res.t, m_hat - MASS_AFTER, 5.0, STEP_TIME) if adapt == "on" else None
            t_y = _settled(res.t, smooth, 2.0, STEP_TIME)
            print(
                f"  mass estimate within 5 kg of {MASS_AFTER:g} kg from "
                f"{'never' if t_m is None else f'{t_m:.1f} s after the step'}; ride height within 2 mm from "
                f"{'never' if t_y is None else f'{t_y:.1f} s after the step'}; final mass estimate "
                f"{_window_mean(res.t, m_hat, res.t[-1], 5.0):.1f} kg (5 s mean)"
            )
    if show_plot:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
        for j, fname in enumerate(floors):
            for adapt, style in (("on", "-"), ("off", "--")):
                res, m_hat, err = runs[fname, adapt]
                axes[0, j].plot(res.t, m_hat, style, label=f"adapt {adapt}")
                axes[1, j].plot(res.t, err, style, lw=0.8, label=f"adapt {adapt}")
            axes[0, j].axhline(MASS_AFTER, color="0.6", lw=0.8)
            axes[0, j].set_title(fname)
            axes[0, j].set_ylabel("mass estimate [kg]")
            axes[1, j].set_ylabel("y - y_ref [mm]")
            axes[1, j].set_xlabel("time [s]")
            axes[0, j].legend()
        plt.tight_layout()
        plt.show()
    return runs


if __name__ == "__main__":
    main()
