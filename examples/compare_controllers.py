"""Controllers compared: comfort against air
=========================================

Controllers side by side on a random floor: comfort (SEAT value) against air cost (issue #6).

    python examples/compare_controllers.py

The same as ``pneuseat compare --controllers passive,pid,pdd2 --input EM3 --duration 30 --out DIR``.
"""

from pneuseat.study.compare import compare


def main(show_plot=True, duration=30.0):
    """EM3 (earth-moving machine class) for ``duration`` s, passive against PID against PDD2; print the table."""
    cmp = compare("paper", ["passive", "pid", "pdd2"], ["EM3"], duration=duration, seed=1)
    print(
        f"{'controller':10s} {'SEAT':>6s} {'a_w':>7s} {'VDV':>7s} {'stroke':>6s} {'hits':>5s} {'duty':>5s} "
        f"{'g/s':>6s} {'NL/min':>7s} {'W':>6s}"
    )
    for r in cmp.rows:
        print(
            f"{r['controller']:10s} {r['seat_value']:6.3f} {r['a_w']:7.3f} {r['vdv']:7.2f} {r['stroke_use']:6.2f} "
            f"{r['end_stop_hits']:5d} {r['valve_duty']:5.2f} {r['air_g_per_s']:6.3f} {r['air_nl_per_min']:7.2f} "
            f"{r['air_power_w']:6.1f}"
        )
    if show_plot:
        import tempfile
        from pathlib import Path

        import matplotlib.image as mpimg
        import matplotlib.pyplot as plt

        with tempfile.TemporaryDirectory() as tmp:
            img = mpimg.imread(cmp.plot(Path(tmp) / "compare.png"))
        plt.imshow(img)
        plt.axis("off")
        plt.show()
    return cmp


if __name__ == "__main__":
    main()
