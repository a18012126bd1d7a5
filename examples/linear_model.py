"""The linearised seat: poles and state space
==========================================

The seat linearised about its equilibrium: poles, and the system for scipy.signal (or python-control).

python examples/linear_model.py
"""

import numpy as np
from scipy import signal

import pneuseat as ps


def main(show_plot=True):
    """Print each controller's closed-loop poles, check |H| at 2 Hz with a scipy simulation; return them."""
    models = {}
    for c in ("passive", "pid", "pdd2"):
        lm = ps.linearize("paper", c)
        models[c] = lm
        poles = ", ".join(f"{p.real:.3g}{p.imag:+.3g}j" for p in lm.poles if p.imag >= 0)
        print(f"{c:8s} stable={lm.stable} zero poles (conserved quantities)={lm.zero_poles}  poles: {poles}")
        t = np.linspace(0.0, 20.0, 4001)
        _, q, _ = signal.lsim(lm.to_scipy(), U=np.sin(2 * np.pi * 2.0 * t), T=t)  # 1 m/s^2 floor sine, 2 Hz
        print(
            f"         2 Hz: |H| = {lm.transmissibility([2.0])[0]:.3f}; scipy lsim amplitude over the last "
            f"second {np.abs(q[t > 19]).max():.3f}"
        )
    if show_plot:
        import matplotlib.pyplot as plt

        f = np.linspace(0.2, 10, 300)
        for c, lm in models.items():
            plt.plot(f, lm.transmissibility(f), label=c)
        plt.xlabel("frequency [Hz]")
        plt.ylabel("transmissibility [-]")
        plt.legend()
        plt.show()
    return models


if __name__ == "__main__":
    main()
