"""Fig 7: transmissibility, passive against PID
============================================

Fig 7: transmissibility of acceleration, passive against PID, nonlinear sine dwells beside the linear model.

python examples/transmissibility_fig7.py
"""

import numpy as np

import pneuseat as ps


def main(show_plot=True, out_path=None):
    """Compute both curves 0.5-10 Hz at 1 m/s^2, print the derived figures, plot; return the result."""
    tr = ps.transmissibility(
        "paper", controllers=["passive", "pid"], freqs_hz=np.linspace(0.5, 10.0, 40), accel_amp=1.0, method="both"
    )
    for c in tr.controllers:
        iso = tr.isolation_above_hz[c]
        print(
            f"{c:8s} resonance {tr.resonance_hz[c]:.2f} Hz, peak {tr.peak[c]:.2f}, isolates above {iso:.2f} Hz"
            if iso is not None
            else f"{c}: does not isolate in range"
        )
    print(
        f"peak reduction passive/active {tr.peak_reduction():.2f}; curves agree within 10 % above "
        f"{tr.agree_above_hz():.2f} Hz"
    )
    if show_plot or out_path is not None:
        tr.plot(path=out_path, show=show_plot)
    return tr


if __name__ == "__main__":
    main()
