"""A measured seat test judged by ISO 10326-1
==========================================

A measured seat test judged by ISO 10326-1: three runs of floor and seat acceleration, their SEAT value, the
agreement of the runs and the correction to the intended input class (EM3).

The "measurement" is synthetic: an EM3 floor and a seat modelled as a base-excited oscillator (1.2 Hz, 30 % of
critical damping), the seat's gain varying a little from run to run. The same as a command:

    pneuseat evaluate --measured run1.csv --measured run2.csv --measured run3.csv --input EM3 --out results

python examples/measured_seat_record.py
"""

import tempfile
from pathlib import Path

import numpy as np
from scipy import signal

import pneuseat as ps

RATE = 250.0  # Hz, the lowest rate the ISO 2631-1 weightings take


def seat_of(floor: np.ndarray, f_n: float = 1.2, zeta: float = 0.3) -> np.ndarray:
    """The seat's acceleration over a floor acceleration: (2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2)."""
    w = 2 * np.pi * f_n
    b, a = signal.bilinear([2 * zeta * w, w * w], [1.0, 2 * zeta * w, w * w], fs=RATE)
    return signal.lfilter(b, a, floor)


def write_runs(folder: Path, duration: float = 30.0) -> list[Path]:
    """Three records t,floor_acc,seat_acc, each on its own EM3 floor, the seat's gain 1.00, 0.98 and 1.08."""
    paths = []
    for run, gain in enumerate((1.00, 0.98, 1.08), start=1):
        floor = ps.class_floor("EM3", duration, seed=run, rate=RATE)
        seat = gain * seat_of(floor.acc)
        path = folder / f"run{run}.csv"
        rows = "".join(f"{t:.4f},{a:.6f},{s:.6f}\n" for t, a, s in zip(floor.t, floor.acc, seat))
        path.write_text(f"# run {run}, synthetic\nt,floor_acc,seat_acc\n{rows}")
        paths.append(path)
    return paths


def main(show_plot=True, duration=30.0):
    """Write the three runs to a temporary folder, evaluate them and print the result; returns it (JSON form)."""
    with tempfile.TemporaryDirectory(prefix="pneuseat-measured-") as tmp:
        ev = ps.evaluate_measured(write_runs(Path(tmp), duration), "EM3")
    data = ev.to_json()
    for r in data["runs"]:
        print(
            f"run {r['run']} ({r['input']}): floor a_w {r['floor']['a_w']:.3f} m/s^2, seat a_w {r['seat']['a_w']:.3f} "
            f"m/s^2 ({100 * r['seat_a_w_deviation']:+.1f} % of the mean), SEAT {r['seat_value']:.3f}"
        )
    agreement = data["agreement"]
    verdict = "agree" if agreement["agree"] else f"do not agree: run(s) {agreement['outside']} outside"
    print(f"SEAT of the means {data['seat_value']:.3f}; the runs {verdict} ({agreement['rule']})")
    corr = data["correction"]
    print(
        f"intended input {corr['input_class']}: a*_wP {corr['intended_floor_a_w']:.3f} m/s^2, measured "
        f"{corr['measured_floor_a_w']:.3f}; corrected seat a*_wS = SEAT x a*_wP = "
        f"{corr['corrected_seat_a_w']:.3f} m/s^2"
    )
    for r in data["runs"]:
        check = r["input_check"]
        print(f"run {r['run']}: floor PSD within the target's tolerance: {check['within_tolerance']}")
    return data


if __name__ == "__main__":
    main()
