"""Six controller strategies: transmissibility
===========================================

The six controller strategies side by side: transmissibility 0.5-10 Hz at 1 m/s^2 (docs/controllers.md).

    python examples/controller_strategies.py

Sine dwells on the paper set for ``passive``, ``pid``, ``pdd2``, ``skyhook``, ``lqr`` and ``selftuning``; prints
what each controller measures, its resonance, peak, value at 2 Hz, the frequency above which it isolates
(alpha < 1), the end-stop hits and the dwells that did not become periodic, then the LQR design's poles.
"""

import numpy as np

import pneuseat as ps
from pneuseat.control import SENSORS
from pneuseat.design.lqr import design_lqr

CONTROLLERS = ["passive", "pid", "pdd2", "skyhook", "lqr", "selftuning"]
FREQS = np.array([0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0])


def _row(name, tr, c, i2):
    """One table line: resonance, peak, alpha at 2 Hz, isolation frequency, end-stop hits, non-periodic dwells."""
    a = tr.curves[c]
    iso = tr.isolation_above_hz[c]
    iso_txt = "none" if iso is None else "everywhere" if a[0] < 1.0 else f"{iso:.2f} Hz"
    loose = [f"{f:g}" for f, ok in zip(FREQS, tr.periodic[c]) if not ok]
    res = tr.resonance_hz[c]
    res_txt = "grid edge" if res <= FREQS[0] else f"{res:.2f} Hz"
    return (
        f"{name:22s} {res_txt:>9s} {tr.peak[c]:6.3f} {a[i2]:7.3f} {iso_txt:>13s} "
        f"{int(tr.end_stop_hits[c].sum()):5d}  {', '.join(loose) or '-'}"
    )


def main(show_plot=True):
    """Transmissibility of every controller on the paper set; print the table and return the curves."""
    params = ps.load_params("paper")
    tr = ps.transmissibility(params, CONTROLLERS, FREQS, 1.0)
    i2 = int(np.flatnonzero(np.isclose(FREQS, 2.0))[0])
    print(
        "Transmissibility at 1 m/s^2 (first harmonic, operator over floor), paper set, "
        f"{FREQS.size} frequencies {FREQS[0]:g}-{FREQS[-1]:g} Hz"
    )
    print(
        f"{'controller':22s} {'resonance':>9s} {'peak':>6s} {'at 2 Hz':>7s} {'alpha<1 above':>13s} "
        f"{'hits':>5s}  not periodic at [Hz]"
    )
    for c in CONTROLLERS:
        print(_row(c, tr, c, i2))
    # the self-tuning regulator with its identification frozen at the nominal model: fixed-gain pole placement
    frozen = ps.transmissibility(params.replace({"selftuning.adapt": "off"}), ["selftuning"], FREQS, 1.0)
    print(_row("selftuning, adapt off", frozen, "selftuning", i2))
    print(
        "(resonance: the frequency of the largest alpha; 'grid edge' when that is the lowest frequency, i.e. no "
        "resonance on the grid.\n A dwell that is not periodic gives alpha over the last periods of its 60 s)"
    )
    print("sensors:")
    for c in CONTROLLERS:
        print(f"  {c:11s} {SENSORS[c]}")
    design = design_lqr(params)
    cl, ob = design.closed_loop_poles, design.observer_poles
    print("LQR design (linearised seat, states y - y0, dy/dt, p - p_eq):")
    print("  gain K = [" + ", ".join(f"{k:.4g}" for k in design.K) + "]  (V/m, V s/m, V/Pa)")
    for name, poles in (("closed-loop poles", cl), ("observer poles", ob)):
        txt = ", ".join(
            f"{p.real:.1f}{p.imag:+.1f}j ({abs(p) / (2 * np.pi):.2f} Hz)" for p in sorted(poles, key=abs) if p.imag >= 0
        )
        print(f"  {name}: {txt}")
    if show_plot:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 5))
        for c in CONTROLLERS:
            ax.plot(FREQS, tr.curves[c], "o-" if c != "passive" else "k--", ms=3, label=c)
        ax.plot(FREQS, frozen.curves["selftuning"], ":", color="0.3", label="selftuning, adapt off")
        ax.axhline(1.0, color="0.6", lw=0.8)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("transmissibility of acceleration [-]")
        ax.set_title("paper set, sine dwells at 1 m/s^2")
        ax.legend()
        plt.tight_layout()
        plt.show()
    return tr, frozen


if __name__ == "__main__":
    main()
