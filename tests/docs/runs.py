"""The runs the measured blocks of the documentation share, each computed once per process (memoised)."""

from __future__ import annotations

import atexit
import functools
import shutil
import tempfile

import pneuseat as ps


def scratch(prefix: str) -> str:
    """A temporary folder removed when the process ends."""
    path = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


@functools.cache
def study():
    """``pneuseat study`` with its defaults (the README's "What the study finds")."""
    from pneuseat.study import run_study

    return run_study(scratch("pneuseat-docs-study-"))


@functools.cache
def paper():
    return ps.load_params("paper")


# ---- docs/transmissibility.md and docs/convergence.md (tests/docs/blocks_frequency.py) ------------------------


@functools.cache
def frictionless_dwells(controller: str, accel_amp: float):
    """Dwells of the frictionless paper set (``linear_params``) over the study's 40 frequencies, with the linear
    model beside (docs/transmissibility.md's agreement table; tests/integration/test_transmissibility.py's cases)."""
    import numpy as np

    from pneuseat.linear_plant import linear_params

    freqs = np.linspace(0.5, 10.0, 40)
    return ps.transmissibility(linear_params(paper()), [controller], freqs, accel_amp, method="both")


def convergence_module():
    """tests/physics/test_convergence_report.py, which defines the convergence report's figures and variants."""
    import importlib
    import sys
    from pathlib import Path

    here = str(Path(__file__).resolve().parents[1] / "physics")
    if here not in sys.path:
        sys.path.insert(0, here)
    return importlib.import_module("test_convergence_report")


@functools.cache
def convergence():
    """The convergence report: (default figures, {variant: {figure: (relative change, where)}}, its module)."""
    report = convergence_module()
    ref = report.figures(paper(), report.DEFAULT)
    return ref, {name: report.changes(ref, report.figures(paper(), o)) for name, o in report.VARIANTS.items()}, report


@functools.cache
def convergence_point(controller: str, freq_hz: float, rtol: float) -> float:
    """alpha of one 1 m/s^2 dwell at ``freq_hz`` at rtol = atol = ``rtol`` (a curve needs three frequencies: two
    more just above it)."""
    freqs = [freq_hz, 1.01 * freq_hz, 1.02 * freq_hz]
    tr = ps.transmissibility(paper(), [controller], freqs, 1.0, options=ps.SolverOptions(rtol=rtol, atol=rtol))
    return float(tr.curves[controller][0])


@functools.cache
def solver_steps(controller: str, rtol: float) -> dict:
    """The solver's counters of the Fig 4 run (2 Hz, 1 m/s^2, 20 s, on at 5 s) at rtol = atol = ``rtol``."""
    opts = ps.SolverOptions(rtol=rtol, atol=rtol)
    return ps.simulate(paper(), controller, ps.Sine(2.0, accel_amp=1.0), duration=20.0, on_at=5.0, options=opts).stats


@functools.cache
def em3_steps(controller: str, rtol: float) -> dict:
    """The solver's counters of the convergence report's EM3 run (30 s, seed 1) at rtol = atol = ``rtol``."""
    from pneuseat.run.stream import simulate_streamed
    from pneuseat.study.evaluate import resolve_input

    floor = resolve_input("EM3", 30.0, 1, paper())
    opts = ps.SolverOptions(rtol=rtol, atol=rtol)
    return simulate_streamed(paper(), controller, floor.excitation, 30.0, options=opts).stats


# ---- docs/model.md "Supply" and docs/controllers.md's PID (tests/docs/blocks_supply.py) -----------------------


def fig4_settings() -> dict:
    """The study's Fig 4 run as ``run_study`` makes it by default: frequency, switch-on time and duration."""
    import inspect

    from pneuseat.study import run_study

    defaults = inspect.signature(run_study).parameters
    return {k: defaults[k].default for k in ("freq_hz", "on_at", "duration")}


@functools.cache
def fig4_supply(pressure: float) -> dict:
    """The summary of the study's Fig 4 run (PID, a sine at the set's ``excitation.accel_amp``) on the paper set
    with ``supply.pressure`` = ``pressure`` Pa."""
    p = paper().replace({"supply.pressure": pressure}, source="docs: the reading of p_0")
    f = fig4_settings()
    exc = ps.Sine(f["freq_hz"], accel_amp=p.excitation.accel_amp)
    return ps.simulate(p, "pid", exc, duration=f["duration"], on_at=f["on_at"]).summary()


# ---- docs/controllers.md (tests/docs/blocks_controllers.py) ---------------------------------------------------

#: The 19 frequencies of docs/controllers.md's table of the six controllers, Hz.
STRATEGY_FREQS = (0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0)
#: The six controllers in docs/controllers.md's order.
STRATEGIES = ("passive", "pid", "pdd2", "skyhook", "lqr", "selftuning")


@functools.cache
def strategy_dwells():
    """Sine dwells of the six controllers at 1 m/s^2 on STRATEGY_FREQS, nonlinear and linearised."""
    return ps.transmissibility(paper(), list(STRATEGIES), list(STRATEGY_FREQS), 1.0, method="both")


@functools.cache
def selftuning_frozen_dwells():
    """The same dwells of the self-tuning regulator with its identification frozen (``selftuning.adapt = "off"``)."""
    frozen = paper().replace({"selftuning.adapt": "off"})
    return ps.transmissibility(frozen, ["selftuning"], list(STRATEGY_FREQS), 1.0, method="both")


def dwell_limit() -> float:
    """The dwells' default time limit, s."""
    from pneuseat.run.dwell import DwellOptions

    return DwellOptions().max_time


@functools.cache
def selftuning_dwell_limit(max_time: float) -> float:
    """alpha(2 Hz) of the self-tuning regulator's dwell with the time limit ``max_time`` (5 and 8 Hz beside it:
    dwells that settle)."""
    from pneuseat.run.dwell import DwellOptions

    tr = ps.transmissibility(paper(), ["selftuning"], [2.0, 5.0, 8.0], 1.0, dwell=DwellOptions(max_time=max_time))
    return float(tr.curves["selftuning"][0])


@functools.cache
def sine_2hz(controller: str):
    """A controller under a 2 Hz, 1 m/s^2 floor for 20 s (the valve commands of docs/controllers.md)."""
    return ps.simulate(paper(), controller, ps.Sine(2.0, accel_amp=1.0), duration=20.0)


@functools.cache
def em3_60s(controller: str, changes: tuple = ()) -> dict:
    """A controller on EM3, 60 s, seed 1 (``changes``: (key, value) pairs on the paper set): the evaluation's row."""
    from pneuseat.study.evaluate import evaluate

    return evaluate(paper().replace(dict(changes)), ["EM3"], [controller], duration=60.0, seed=1).rows[0]


#: docs/controllers.md's calibration scan of the self-tuning regulator: (natural frequency Hz, real pole Hz, zeta).
SELFTUNING_SCAN = (
    *((1.0, 2.0, 0.7), (1.0, 2.0, 1.0), (1.0, 5.0, 1.0), (1.0, 10.0, 0.7), (1.0, 10.0, 1.0), (1.0, 10.0, 1.4)),
    *((1.0, 20.0, 1.0), (1.0, 20.0, 1.4), (1.5, 2.0, 1.0), (1.5, 10.0, 1.0), (0.8, 10.0, 1.0), (1.2, 10.0, 1.0)),
)


def selftuning_poles(wn: float, fa: float, zeta: float) -> tuple:
    """The paper set's changes (pairs for :func:`em3_60s` and :func:`mass_step`) that place the self-tuning
    regulator's poles: natural frequency ``wn`` Hz, real pole ``fa`` Hz, damping ratio ``zeta``."""
    return (("selftuning.natural_frequency", wn), ("selftuning.real_pole", fa), ("selftuning.damping_ratio", zeta))


MASS_STEP = {"seat.mass_step_time": 5.0, "seat.mass_after_step": 130.0}


@functools.cache
def mass_step(controller: str = "selftuning", changes: tuple = (), floor: str = "rest"):
    """The operator's mass 100 -> 130 kg at 5 s, 30 s, controller on from 0; ``changes`` (key, value) pairs on
    the paper set; ``floor`` "rest" or "random" (0.5-10 Hz, 1 m/s^2 r.m.s., seed 1)."""
    params = paper().replace({**MASS_STEP, **dict(changes)})
    exc = ps.Rest() if floor == "rest" else ps.random_floor(30.0, seed=1, f_min=0.5, f_max=10.0, rms=1.0)
    return ps.simulate(params, controller, exc, duration=30.0, on_at=0.0)


@functools.cache
def levelling_step(controller: str, levelling: str, floor: str, changes: tuple = ()):
    """docs/controllers.md's levelling runs: ``floor`` "rest" (100 -> 130 kg at 5 s, 30 s) or "sine" (100 -> 110 kg
    at 5 s under a 2 Hz, 0.5 m/s^2 floor, 60 s), with ``levelling.mode`` on or off (``changes``: more pairs)."""
    if floor == "rest":
        return mass_step(controller, (("levelling.mode", levelling), *changes))
    step = {"seat.mass_step_time": 5.0, "seat.mass_after_step": 110.0, "levelling.mode": levelling}
    return ps.simulate(paper().replace({**step, **dict(changes)}), controller, ps.Sine(2.0, accel_amp=0.5), 60.0)
