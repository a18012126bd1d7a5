"""Figs 4-6: the PID switched on during a sine
===========================================

The paper's Figs 4-6 experiment: a 2 Hz sine floor, the pressure PID switched on after 5 s, 20 s in all.

python examples/simulate_pid.py
"""

import pneuseat as ps


def main(show_plot=True, out_dir=None):
    """Run the experiment, print the r.m.s. acceleration reduction and plot; return the Result."""
    params = ps.load_params("paper")
    excitation = ps.Sine(freq_hz=2.0, accel_amp=params.excitation.accel_amp)
    result = ps.simulate(params, controller="pid", excitation=excitation, duration=20.0, on_at=5.0)
    s = result.summary()
    print(
        f"{s['excitation']}: r.m.s. operator acceleration {s['a_rms_before']:.3f} m/s^2 before, "
        f"{s['a_rms_after']:.3f} m/s^2 after switch-on -> reduction {s['reduction']:.2f}x "
        "(paper: nearly 2.5x)"
    )
    if show_plot or out_dir is not None:
        result.plot(out_dir=out_dir, show=show_plot)
    return result


if __name__ == "__main__":
    main()
