"""README.md held to the code and the runs (every section but "What the study finds", which
tests/integration/test_study.py holds to the default study).

Two measured blocks (the strategies' alpha(2 Hz) in the Python example, and the ``--accurate`` paragraph with the
convergence report's largest change), pins for the settings, defaults and counts in the prose, and a last pin that
finds every number of those sections and fails on one that no block or pin covers (a timing has no number: speed
is the benchmarks' contract, benchmarks/README.md, and the README names their targets).
"""

from __future__ import annotations

import inspect
import re

import measured
import numpy as np
import runs
from blocks_frequency import _ceil_percent, accurate_commands, accurate_options, found, require, sci

README = "README.md"
STUDY_SECTION = "## What the study finds"

#: Numbers of the README that are examples, not claims: an input the reader may give, an address.
EXAMPLES = {
    "[--road C --speed-kmh 10]": "an example road and speed",
    '"road:C@10kmh"': "an example road input",
    "[--accel-amp 1,3]": "an example of two levels",
    "tcp://HOST:8786": "Dask's scheduler address (its default port)",
    "over two parameters": "the two that `--gains A,B` names",
    "the agreement between the two": "the two methods just named",
    '`ps.fit(["rig-1.csv"], {"cylinder.dead_volume": (1e-4, 1e-3), "cylinder.viscous": (100, 3000)}, '
    'validate=["rig-2.csv"])`': "an example call: file names and bounds",
    "with 95 % intervals": "the intervals' level (pinned in docs/fitting.md)",
}


def cli_defaults(command: str) -> dict:
    """The defaults of a CLI command's options (click's view of the typer app)."""
    from typing import Any, cast

    import typer.main

    from pneuseat.cli import app

    group = cast(Any, typer.main.get_command(app))  # a group: its commands by name
    return {p.name: p.default for p in group.commands[command].params}


def run_study_default(name: str):
    from pneuseat.study import run_study

    return inspect.signature(run_study).parameters[name].default


# ------------------------------------------------------------------------------------------------ blocks ----


@measured.block("readme-strategies-example", README)
def strategies_example() -> str:
    """The six controllers' alpha(2 Hz) on 20 frequencies (the default study's strategies sweep)."""
    from pneuseat.study.run import STRATEGY_POINTS

    st = runs.study().strategies["transmissibility"]
    f = np.asarray(st["freqs_hz"])
    grid = np.linspace(0.5, 10, STRATEGY_POINTS)
    require(np.allclose(f, grid) and st["accel_amp"] == 1.0, "the study's sweep is not np.linspace(0.5, 10, 20)")
    i = int(np.flatnonzero(np.isclose(f, 2.0))[0])
    order = ["passive", "pid", "pdd2", "skyhook", "lqr", "selftuning"]
    alpha = ", ".join(f"{st['curves'][c][i]:.2f}" for c in order)
    names = ", ".join(f'"{c}"' for c in order)
    return "\n".join(
        [
            "```python",
            f'tr = ps.transmissibility("paper", [{names}], np.linspace(0.5, 10, {STRATEGY_POINTS}), 1.0)',
            f"print(tr.resonance_hz, tr.peak, tr.isolation_above_hz)  # alpha(2 Hz): {alpha}",
            'res = ps.simulate(params.replace({"seat.mass_step_time": 5.0, "seat.mass_after_step": 130.0}), '
            '"selftuning", duration=30.0)',
            "```",
        ]
    )


@measured.block("readme-accurate", README)
def accurate_paragraph() -> str:
    """``--accurate``: the commands that take it, its tolerances, the convergence report's largest change."""
    from blocks_frequency import para

    from pneuseat import SolverOptions

    d, a = SolverOptions(), accurate_options()
    require(a.rtol == a.atol and d.rtol == d.atol, "rtol and atol differ")
    _, by_variant, _ = runs.convergence()
    largest = max(abs(rel) for v in by_variant.values() for rel, _ in v.values())
    from pneuseat.cli.fit import ACCURATE_FACTOR
    from pneuseat.fitting.residuals import FIT_RTOL

    return para(
        f"`--accurate` (on {accurate_commands()}) runs the same job at {d.rtol / a.rtol:.0f}x tighter tolerances "
        f"(rtol = atol = {sci(a.rtol)} instead of {sci(d.rtol)}; `fit`, which runs at {sci(FIT_RTOL)}: "
        f"{sci(FIT_RTOL * ACCURATE_FACTOR)}), to check that a result does not depend on the "
        "solver; with `--rtol` it is refused. For the paper's cases the reported figures move by less than "
        f"{_ceil_percent(largest)} ([docs/convergence.md](docs/convergence.md))."
    )


# -------------------------------------------------------------------------------------------------- pins ----


def _bench_target(row: str) -> str:
    """A benchmark row's target as benchmarks/run.py (and the modules it imports) sets it and benchmarks/README.md
    states it ("20 s")."""
    src = "\n".join(p.read_text() for p in sorted((measured.ROOT / "benchmarks").glob("*.py")))
    targets = set(re.findall(rf'Row\("{row}",.*?target="<= ([0-9.]+ (?:s|MB))"', src))
    require(len(targets) == 1, f"benchmarks/: row {row} has targets {sorted(targets)}")
    target = targets.pop()
    table = (measured.ROOT / "benchmarks/README.md").read_text()
    require(re.search(rf"^\| {row} \|.*\| <= {re.escape(target)} \|$", table, re.M) is not None,
            f"benchmarks/README.md: row {row} does not state <= {target}")  # fmt: skip
    return target


@measured.pin("readme-quick-start", README)
def quick_start() -> list[str]:
    """The study's runs (Figs 4-6 and 7 as the study's defaults) and the speed contract's targets."""
    names = {p.name[:4] for p in runs.study().files}
    require({f"fig{k}" for k in range(4, 8)} <= names, "the study does not write Figs 4-7")
    require(not {f"fig{k}" for k in (3, 8)} & names, "the study writes more figures than Figs 4-7")
    require(run_study_default("points") == cli_defaults("study")["points"], "the CLI's study is not run_study's")
    return [
        f"Figs 4-6 ({run_study_default('freq_hz'):g} Hz sine, PID switched on at {run_study_default('on_at'):g} s),",
        f"Fig 7 (transmissibility {run_study_default('fmin'):g}-{run_study_default('fmax'):g} Hz,",
        "the paper's whole study with report: Figs 4-7,",
        "`summary.json`, Figs 4-6 as PNG",
        "CSV/JSON and a Fig 7 plot",
        f"rows 4a/4b: one `pneuseat simulate` of the Figs 4-6 run within {_bench_target('4a')} with an empty numba "
        f"cache, while numba compiles, and within {_bench_target('4b')} once it is cached",
    ]


@measured.pin("readme-paper", README)
def paper_equations() -> list[str]:
    """The paper's equations as docs/model.md numbers them (1-13) and the PDD2's law, eq 13."""
    model = (measured.ROOT / "docs/model.md").read_text()
    eqs = {int(n) for n in re.findall(r"\beqs? (\d+)", model)}
    src = (measured.ROOT / "src/pneuseat/control/pdd2.py").read_text()
    law = found(re.search(r"\beq(?:uation)?\.? ?\(?(\d+)", src, re.I), "the PDD2 module's equation")
    return [f"(eqs {min(eqs)}-{max(eqs)})", f"`pdd2` (eq {law.group(1)} with its position term)"]


@measured.pin("readme-python", README)
def python_section() -> list[str]:
    """The "From Python" bullets: input classes, the bench's default duration, the memory target."""
    from pneuseat.excitation.spectra import INPUT_CLASSES
    from pneuseat.study.evaluate import evaluate

    groups: dict[str, list[int]] = {}
    for name in INPUT_CLASSES:
        m = found(re.fullmatch(r"([A-Z]+)(\d+)", name), f"input class {name!r} as letters and a number")
        groups.setdefault(m.group(1), []).append(int(m.group(2)))
    for k, v in groups.items():
        require(v == list(range(1, max(v) + 1)), f"{k} classes are not 1..n")
    span = {k: f"{k}1-{k}{max(v)}" for k, v in groups.items()}
    duration = inspect.signature(evaluate).parameters["duration"].default
    return [
        f"(ISO 7096 classes {span['EM']}, EN 13490 {span['IT']}, ISO 5007 {span['AG']} via `ps.class_floor`;",
        f'["passive", "pid"], duration={duration:g})`',
        f"stays within the benchmark's target (benchmarks/README.md row 5a: {_bench_target('5a')} peak memory)",
    ]


@measured.pin("readme-controllers", README)
def controllers() -> list[str]:
    """The controllers: the paper's three, our three, six in all (the strategies: ``command`` replays a record)."""
    from pneuseat.control import STRATEGIES

    words = {3: "three", 6: "six"}
    paper = ["passive", "pid", "pdd2"]
    ours = [c for c in STRATEGIES if c not in paper]
    require(all(c in STRATEGIES for c in paper), "a paper controller is missing")
    return [
        f"Beside the paper's `{paper[0]}`, `{paper[1]}` and `{paper[2]}`, {words[len(ours)]} strategies of ours",
        f"the {words[len(STRATEGIES)]} controllers (passive, PID, PDD², skyhook, LQR, self-tuning)",
    ]


@measured.pin("readme-terminal", README)
def terminal() -> list[str]:
    """The terminal table's defaults (the CLI's), the study's classes, the damping sweep, the exit code."""
    from pneuseat.cli.common import EXIT_INPUT
    from pneuseat.study.damping import SPAN, STROKE_FRACTION
    from pneuseat.study.run import STUDY_CLASSES

    sim, tr, ev = cli_defaults("simulate"), cli_defaults("transmissibility"), cli_defaults("evaluate")
    cmp, dmp, tune = cli_defaults("compare"), cli_defaults("damping"), cli_defaults("tune")
    fig4 = {k: run_study_default(k) for k in ("freq_hz", "on_at", "duration")}
    require(sim["freq"] == fig4["freq_hz"] and sim["on_at"] == fig4["on_at"], "simulate's defaults: not Fig 4's")
    require(sim["duration"] == fig4["duration"] and runs.paper().excitation.accel_amp == 1.0, "not Fig 4's run")
    require(dmp["stroke_fraction"] == STROKE_FRACTION, "the damping command's default is not the test's")
    return [
        f"SEAT values on {'/'.join(STUDY_CLASSES)}",
        f"`pneuseat simulate --controller pid --freq {sim['freq']:g} --accel-amp 1 --duration {sim['duration']:g} "
        f"--on-at {sim['on_at']:g} --out DIR`",
        f"--fmin {tr['fmin']:g} --fmax {tr['fmax']:g} --points {tr['points']}",
        f"[--duration {ev['duration']:g}] [--seed {ev['seed']}]",
        f"[--params FILE ...] [--duration {cmp['duration']:g}]",
        f"[--stroke-fraction {dmp['stroke_fraction']:g}]",
        f"stepped sine sweep {SPAN[0]:g}-{SPAN[1]:g} x the resonance",
        f"[--max-stroke-use {tune['max_stroke_use']:g}]",
        f"[--top {cli_defaults('sweep-report')['top']}]",
        f"and exits with code {EXIT_INPUT}",
        *app_row(fig4),
    ]


def app_row(fig4: dict) -> list[str]:
    """The design page's row: its command's defaults, and its time response is the Fig 4 run."""
    from pneuseat.app import limits

    app = cli_defaults("app")
    same = (limits.SINE_HZ, limits.ON_AT_S, limits.TIME_RESPONSE_S) == (
        fig4["freq_hz"], fig4["on_at"], fig4["duration"])  # fmt: skip
    require(same, "the design page's time response is not the Fig 4 run")
    return [f"[--port {app['port']}] [--host {app['host']}]", "the Fig 4 response"]


# ---------------------------------------------------------------------------------- nothing left unchecked ----

#: A number: digits not glued to a name (EM3, pdd2, k1 and fig7 are names), or a number word.
_NUMBER = re.compile(
    r"(?<![A-Za-z_\d])\d+(?:[.,]\d+)*(?:e[-+]?\d+)?|\b(?:two|three|four|five|six|seven|eight|nine|ten|twelve)\b"
)
_STANDARD = re.compile(r"\b(?:ISO|EN|DIN|BS) \d+(?:-\d+)?(?::\d{4})?")


def checked_text() -> str:
    """README.md without "What the study finds", its measured blocks and its code blocks, whitespace flattened."""
    text = (measured.ROOT / README).read_text()
    start = text.index(STUDY_SECTION)
    end = text.index("\n## ", start + 1)
    text = text[:start] + text[end:]
    for body in measured.read_blocks(text, README).values():
        text = text.replace(body, "")
    text = re.sub(r"^```.*?^```$", "", text, flags=re.M | re.S)
    return measured.flat(text)


@measured.pin("readme-measured-runs", README, "evaluate --measured's agreement of the runs")
def measured_runs() -> list[str]:
    """The ISO 10326-1 agreement of the runs the README's command table states."""
    from pneuseat.study.measured import RUN_AGREEMENT

    return [f"the ±{100 * RUN_AGREEMENT:g} % agreement of the runs"]


@measured.pin("readme-every-number", README)
def every_number() -> list[str]:
    """Every number outside "What the study finds" is in a measured block, a pin's phrase or a named example."""
    text = checked_text()
    covered = np.zeros(len(text), bool)
    phrases = [p for q in measured.PINS.values() if q.path == README and q.name != "readme-every-number"
               for p in q.phrases()] + list(EXAMPLES)  # fmt: skip
    for phrase in phrases:
        for m in re.finditer(re.escape(measured.flat(phrase)), text):
            covered[m.start() : m.end()] = True
    for m in _STANDARD.finditer(text):
        covered[m.start() : m.end()] = True
    loose = [(m.group(), text[max(0, m.start() - 40) : m.end() + 20]) for m in _NUMBER.finditer(text)
             if not covered[m.start() : m.end()].all()]  # fmt: skip
    assert not loose, "README.md: numbers no block or pin checks: " + "; ".join(f"{n!r} in ...{c}..." for n, c in loose)
    return []
