"""Operator models: rigid mass, cushion, biodynamic body
=====================================================

The operator as a rigid mass, on a cushion, and as a biodynamic body on the cushion (Fairley and Griffin 1989).

    python examples/biodynamic_operator.py

Prints the seat-surface transmissibility of the three operator models (passive and PID seat, sine dwells at
1 m/s^2) and the biodynamic operator's normalised apparent mass, the cushion force over the seat-surface
acceleration of a simulation, beside the closed form m0 + m1 (1 + 2 i zeta r) / (1 - r^2 + 2 i zeta r).
"""

import math

import numpy as np

import pneuseat as ps

FREQS = np.linspace(0.5, 10.0, 77)  # 0.125 Hz steps


def apparent_mass_closed_form(params, f_hz):
    """Normalised apparent mass M(f)/(m0 + m1) of the single-degree-of-freedom model with a static mass m0."""
    op = params.operator
    a, zeta, r = op.body_moving_fraction, op.body_damping_ratio, np.asarray(f_hz, float) / op.body_frequency
    return (1.0 - a) + a * (1.0 + 2j * zeta * r) / (1.0 - r * r + 2j * zeta * r)


def apparent_mass_simulated(params, f_hz, controller="pid"):
    """Normalised apparent mass from a simulated sine: first harmonic of the cushion force over that of the
    seat-surface acceleration q_acc, over the last whole periods, divided by the operator's mass."""
    periods = max(2, round(2.0 * f_hz))
    res = ps.simulate(
        params,
        controller,
        ps.Sine(f_hz, accel_amp=1.0),
        duration=5.0 + periods / f_hz,
        on_at=1.0,
        options=ps.SolverOptions(output_rate=2000.0),
    )
    sel = res.t >= res.t[-1] - periods / f_hz
    phasor = np.exp(-2j * math.pi * f_hz * res.t[sel])
    force, acc = np.mean(res["F_cushion"][sel] * phasor), np.mean(res["q_acc"][sel] * phasor)
    return force / acc / (params.seat.mass - params.operator.frame_mass)


def main(show_plot=True):
    """Transmissibility of the three operator models and the biodynamic apparent mass; return them."""
    base = ps.load_params("paper")
    models = {name: base.replace({"operator.model": name}) for name in ("rigid", "cushion", "biodynamic")}
    curves = {}
    for name, params in models.items():
        tr = ps.transmissibility(params, ["passive", "pid"], FREQS, 1.0)
        curves[name] = tr
        for c in ("passive", "pid"):
            print(
                f"{name:10s} {c:8s} resonance {tr.resonance_hz[c]:.2f} Hz, peak {tr.peak[c]:.2f}, at 5 Hz "
                f"{tr.curves[c][np.isclose(FREQS, 5.0)][0]:.3f}"
            )
    bio = models["biodynamic"]
    fine = np.linspace(0.5, 20.0, 3901)
    closed = np.abs(apparent_mass_closed_form(bio, fine))
    print(
        f"closed-form normalised apparent mass: peak {closed.max():.3f} at {fine[closed.argmax()]:.2f} Hz "
        f"(body_moving_fraction = {bio.operator.body_moving_fraction:g})"
    )
    am = {}
    for f in (2.0, 4.0, 5.0, 8.0):
        am[f] = apparent_mass_simulated(bio, f)
        print(
            f"  {f:4.1f} Hz: simulated |M|/m = {abs(am[f]):.4f}, closed form "
            f"{abs(apparent_mass_closed_form(bio, f)):.4f}"
        )
    if show_plot:
        import matplotlib.pyplot as plt

        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
        for name, tr in curves.items():
            for c, style in (("passive", "--"), ("pid", "-")):
                ax1.plot(FREQS, tr.curves[c], style, label=f"{name} {c}")
        ax1.set_xlabel("frequency [Hz]")
        ax1.set_ylabel("seat-surface transmissibility [-]")
        ax1.legend(fontsize=8)
        ax2.plot(fine, closed, label="closed form")
        ax2.plot(list(am), [abs(v) for v in am.values()], "o", label="simulated")
        ax2.set_xlabel("frequency [Hz]")
        ax2.set_ylabel("normalised apparent mass [-]")
        ax2.legend()
        plt.tight_layout()
        plt.show()
    return curves, am


if __name__ == "__main__":
    main()
