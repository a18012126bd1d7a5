"""A fresh process's first evaluation: what a worker process of ``tune``, ``fit`` or a sweep (and every command)
pays before its first result, with two source trees side by side in one run.

    python benchmarks/first_run_row.py --old /path/to/old/src --new src [--repeat 5]

Each measurement is a child process with ``PYTHONPATH`` = that tree (old, new, old, new, ...) that imports pneuseat,
then makes one 60 s EM3 evaluation row with the PID controller (``pneuseat.study.evaluate.evaluate_floor``: the
streamed run, the ISO 2631-1 weighting and sums) and then a second one. It prints the import time, the first row's
time (loading the compiled kernel from numba's cache, the modules the row imports, the spline table, the filter's
design) and the second row's (the run itself), the scipy subpackages the first row imported, and the medians of
each tree with their ratio old/new. Before the timed children each tree runs one untimed child (numba's cache
filled). Two more children of the new tree time ``import scipy.signal`` and ``import scipy.interpolate``, each
alone after ``import pneuseat`` (the costs the new tree stops paying).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from table import fmt_t, log

CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
import pneuseat as ps
from pneuseat.study.evaluate import evaluate_floor, resolve_input
t1 = time.perf_counter()
params = ps.load_params("paper")
before = {m for m in sys.modules if m.startswith("scipy.")}
floor = resolve_input("EM3", 60.0, 1, params)
evaluate_floor(params, "pid", floor, 60.0)
t2 = time.perf_counter()
evaluate_floor(params, "pid", floor, 60.0)
t3 = time.perf_counter()
new = sorted({m.split(".")[1] for m in sys.modules if m.startswith("scipy.") and m not in before} - {"_lib"})
print(json.dumps({"import": t1 - t0, "first": t2 - t1, "second": t3 - t2, "scipy": new}))
"""

SCIPY = r"""
import json, time
import pneuseat
t = time.perf_counter()
import {name}
print(json.dumps({{"{name}": time.perf_counter() - t}}))
"""


def child(tree: str, code: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve()))
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{tree}: the child exited {p.returncode}: {p.stderr.strip()[-400:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", required=True, help="the old tree's src folder")
    ap.add_argument("--new", default="src", help="the new tree's src folder (default: src)")
    ap.add_argument("--repeat", type=int, default=5, help="timed children of each tree (default 5)")
    a = ap.parse_args(argv)
    trees = {"old": a.old, "new": a.new}
    rows: dict[str, list[dict]] = {k: [] for k in trees}
    for k, tree in trees.items():
        log(f"first-run row: warm-up of the {k} tree ({tree}) ...")
        child(tree, CHILD)
    for i in range(a.repeat):
        for k, tree in trees.items():
            rows[k].append(child(tree, CHILD))
            log(f"first-run row: {k} {i + 1}/{a.repeat}: first row {fmt_t(rows[k][-1]['first'])}")
    scipy_cost: dict[str, float] = {}
    for name in ("scipy.signal", "scipy.interpolate"):  # each in a child of its own
        scipy_cost.update(child(a.new, SCIPY.format(name=name)))
    print(f"a fresh process: import pneuseat, then two 60 s EM3 evaluation rows (PID); median of {a.repeat}")
    med: dict[str, dict[str, float]] = {}
    for k in trees:
        med[k] = {s: statistics.median(r[s] for r in rows[k]) for s in ("import", "first", "second")}
        print(
            f"  {k}: import {fmt_t(med[k]['import'])}, first row {fmt_t(med[k]['first'])} "
            f"(each: {', '.join(fmt_t(r['first']) for r in rows[k])}), second row {fmt_t(med[k]['second'])}; "
            f"scipy subpackages the first row imported: {', '.join(rows[k][-1]['scipy']) or 'none'}"
        )
    for s in ("import", "first", "second"):
        print(f"  ratio old/new, {s}: {med['old'][s] / med['new'][s]:.2f}x")
    print(
        "  after import pneuseat, in a child of the new tree: "
        + ", ".join(f"import {n} {fmt_t(t)}" for n, t in scipy_cost.items())
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
