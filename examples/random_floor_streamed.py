"""A long run on a random floor, streamed
======================================

A long run on a random floor, kept as running metrics only (memory stays that of one chunk).

python examples/random_floor_streamed.py
"""

import pneuseat as ps


def main(show_plot=True, duration=180.0):
    """180 s of band-limited random floor acceleration (0.5-18 Hz, 1 m/s^2 r.m.s.), passive against PID."""
    floor = ps.random_floor(duration, seed=1, f_min=0.5, f_max=18.0, rms=1.0)
    runs = {}
    for c in ("passive", "pid"):
        run = ps.simulate_streamed("paper", c, floor, duration, chunk=10.0)
        m = run.metrics
        runs[c] = run
        print(
            f"{c:8s} seat r.m.s. {m['q_rms']:.3f} m/s^2 (floor {m['z_rms']:.3f}), ratio {m['rms_ratio']:.3f}, "
            f"VDV {m['q_vdv']:.2f} m/s^1.75, seat travel {1e3 * (m['y_max'] - m['y_min']):.1f} mm, "
            f"end-stop hits {run.end_stop_hits}, air {1e3 * run.air_in / run.duration:.3f} g/s"
        )
    if show_plot:
        res = ps.simulate("paper", "pid", floor, 20.0)
        import matplotlib.pyplot as plt

        plt.plot(res.t, res["z_acc"], lw=0.6, label="floor")
        plt.plot(res.t, res["q_acc"], lw=0.8, label="operator (PID)")
        plt.xlabel("time [s]")
        plt.ylabel("acceleration [m/s^2]")
        plt.legend()
        plt.show()
    return runs


if __name__ == "__main__":
    main()
