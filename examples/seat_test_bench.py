"""The seat test bench: ISO 7096 inputs, ISO 2631-1
================================================

The seat test bench: ISO 7096 input classes through the passive and the PID seat, judged by ISO 2631-1.

python examples/seat_test_bench.py
"""

import pneuseat as ps


def main(show_plot=True, duration=180.0):
    """SEAT values of the paper's seat on EM3 (wheeled loaders) and EM6 (crawler machines); return the rows."""
    ev = ps.evaluate("paper", ["EM3", "EM6"], ["passive", "pid"], duration=duration, seed=1)
    for r in ev.rows:
        flags = f", {r['end_stop_hits']} end-stop hits" if r["end_stop_hits"] else ""
        print(
            f"{r['input']} {r['controller']:8s} floor a_w {r['floor']['a_w']:.2f} m/s^2, seat a_w "
            f"{r['seat']['a_w']:.2f} m/s^2, SEAT {r['seat_value']:.2f}, {', '.join(r['comfort'])}{flags}"
        )
    if show_plot:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:  # the PNG files are written too, then removed
            ev.plot(tmp, show=True)
    return ev.rows


if __name__ == "__main__":
    main()
