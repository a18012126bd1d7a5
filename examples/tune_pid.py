"""Tuning the PID's gains
======================

Tune the pressure PID's gains (pid.kp, pid.ki) against an ISO 7096 EM5 floor, then load the tuned overlay.

A tiny run (20 s of input, one training seed, 8 evaluations) to show the API in a few seconds; a real tuning uses
the defaults (60 s, seeds 1 and 2, 200 evaluations: about two minutes), see docs/tuning.md.
The same from the command line: pneuseat tune --controller pid --input EM5 --out DIR

    python examples/tune_pid.py
"""

import tempfile
from pathlib import Path

import pneuseat as ps
from pneuseat.study.tune import tune


def main(show_plot=True):
    """Tune, print the gains and the objective before/after, write and reload tuned.toml; return the TuneResult."""
    params = ps.load_params("paper")
    result = tune(
        params,
        controller="pid",
        input="EM5",
        objective="seat_value",
        duration=20.0,
        seeds=(1,),
        validate_seeds=(101,),
        budget=8,
        max_stroke_use=0.8,
    )
    print("\n".join(result.summary_lines()))
    with tempfile.TemporaryDirectory() as tmp:
        paths = result.write(tmp)
        tuned = ps.load_params(Path(tmp) / "tuned.toml")  # an overlay on "paper": only the tuned gains
        print(
            f"wrote {', '.join(p.name for p in paths)}; tuned.toml loads: pid.kp = {tuned.pid.kp:.4g} V/Pa "
            f"({tuned.provenance['pid.kp']})"
        )
    if show_plot:
        result.plot(show=True)
    return result


if __name__ == "__main__":
    main()
