"""The design page's speed (issue #17): the server-side time of one slider change, warm, against 1 s.

One change is one answer of :func:`pneuseat.app.compute.compute`, the function the server calls: the nonlinear
transmissibility of two controllers (passive, PID) at 40 frequencies, the SEAT value of a 60 s EM3 run of each, the
Fig 4 time response of each and the PID's stability margins. Each repetition moves ``seat.mass`` to a new value (a
new parameter set, as a slider does). Prints the median of the repetitions and the median of each piece.

    PYTHONPATH=src python benchmarks/app_row.py [--repeat 7] [--set paper]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

TARGET_S = 1.0


def pieces(request) -> dict[str, float]:
    """Each piece of one answer timed on its own (the same calls compute makes, per controller)."""
    from pneuseat.app import compute as cm
    from pneuseat.app.request import frequencies
    from pneuseat.study.evaluate import resolve_input

    freqs = np.asarray(frequencies(request.points))
    out = {"transmissibility": 0.0, "seat run": 0.0, "time response": 0.0, "margins": 0.0, "floor": 0.0}
    t0 = time.perf_counter()
    floor = resolve_input(request.input_class, request.seat_duration, cm.SEED, request.params)
    out["floor"] += time.perf_counter() - t0
    figures = None
    for c in request.controllers:
        t0 = time.perf_counter()
        cm._curve(request, c, freqs, "nonlinear")
        t1 = time.perf_counter()
        figures = cm._seat(request, c, floor, figures).pop("floor")
        t2 = time.perf_counter()
        cm._time_response(request, c)
        t3 = time.perf_counter()
        cm._margins(request, c)
        t4 = time.perf_counter()
        out["transmissibility"] += t1 - t0
        out["seat run"] += t2 - t1
        out["time response"] += t3 - t2
        out["margins"] += t4 - t3
    return out


def main(argv=None) -> int:
    from pneuseat.app.compute import compute
    from pneuseat.app.request import parse_request

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--set", default="paper")
    args = ap.parse_args(argv)
    body = {"set": args.set, "controllers": ["passive", "pid"], "points": 40, "seat_duration": 60.0}
    compute(parse_request(body))  # warm-up: the compiled kernel loaded from numba's cache, the imports made
    masses = np.linspace(70.0, 110.0, args.repeat)
    totals, parts = [], []
    for m in masses:
        request = parse_request({**body, "values": {"seat.mass": float(m)}})
        t0 = time.perf_counter()
        answer = compute(request)
        totals.append(time.perf_counter() - t0)
        assert "metrics" in answer
        parts.append(pieces(request))
    median = statistics.median(totals)
    print(f"one slider change ({args.set}, passive + pid, 40 frequencies, 60 s EM3), median of {args.repeat}:")
    print(f"  answer     {median:.3f} s  (target {TARGET_S:g} s: {'met' if median <= TARGET_S else 'MISSED'})")
    for key in parts[0]:
        print(f"  {key:<17}{statistics.median(p[key] for p in parts):.3f} s")
    return 0 if median <= TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
