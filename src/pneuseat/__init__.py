"""pneuseat: simulation, analysis and design of active pneumatic seat suspensions.

>>> import pneuseat as ps
>>> params = ps.load_params("paper")
>>> res = ps.simulate(params, controller="pid", excitation=ps.Sine(freq_hz=2.0, accel_amp=1.0), duration=20.0)
>>> df = res.to_dataframe()
"""

from ._cache import refresh_kernel_cache

refresh_kernel_cache()

from .analysis.metrics import METRICS, check_metric
from .control import CONTROLLERS
from .equilibrium import Equilibrium, equilibrium
from .errors import InputError, ParameterError, PneuseatError, SolverError
from .excitation import FloorFunction, Rest, Sine, Tabulated, random_floor
from .linearize import LinearModel, linearize
from .params import ParameterSet, load_params, shipped_sets
from .run.simulate import simulate
from .run.stream import RunningMetrics, StreamedRun, simulate_streamed
from .solve.options import SolverOptions
from .solve.result import SIGNALS, Result
from .transmissibility import DwellOptions, Transmissibility, transmissibility

#: Names loaded on first use: their modules (and the modules they import) are not needed by a plain simulation.
_LAZY = {
    "Evaluation": "study.evaluate",
    "evaluate": "study.evaluate",
    "evaluate_measured": "study.measured",
    "read_seat_record": "study.measured",
    "ComfortMetrics": "analysis.comfort",
    "comfort_metrics": "analysis.comfort",
    "comfort_reaction": "analysis.comfort",
    "daily_exposure": "analysis.comfort",
    "apply_weighting": "analysis.weighting",
    "read_floor_csv": "excitation.measured",
    "road_floor": "excitation.road",
    "INPUT_CLASSES": "excitation.spectra",
    "class_floor": "excitation.spectra",
    "input_class": "excitation.spectra",
    "damping_test": "study.damping",
    "DampingResult": "study.damping",
    "LOADS": "study.damping",
    "sweep": "sweeps",
    "sweep_report": "sweeps",
    "load_spec": "sweeps",
    "SweepSpec": "sweeps",
    "stability_margins": "stability",
    "stability_map": "stability",
    "open_loop": "linearize",
    "tune": "study.tune",
    "tune_linear": "study.tune",
    "fit": "fitting.driver",
    "FitResult": "fitting.result",
    "read_record": "fitting.records",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'pneuseat' has no attribute {name!r}")


def _version() -> str:
    """The installed distribution's version (one source: pyproject.toml)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pneuseat")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "0+unknown"


__version__ = _version()

__all__ = [
    "CONTROLLERS",
    "Equilibrium",
    "FloorFunction",
    "InputError",
    "ParameterError",
    "ParameterSet",
    "PneuseatError",
    "Rest",
    "Result",
    "SIGNALS",
    "Sine",
    "SolverError",
    "SolverOptions",
    "Tabulated",
    "equilibrium",
    "load_params",
    "shipped_sets",
    "simulate",
    "__version__",
    "LinearModel",
    "linearize",
    "DwellOptions",
    "Transmissibility",
    "transmissibility",
    "random_floor",
    "RunningMetrics",
    "StreamedRun",
    "simulate_streamed",
    "Evaluation",
    "evaluate",
    "evaluate_measured",
    "read_seat_record",
    "read_floor_csv",
    "road_floor",
    "INPUT_CLASSES",
    "class_floor",
    "input_class",
    "ComfortMetrics",
    "comfort_metrics",
    "comfort_reaction",
    "daily_exposure",
    "METRICS",
    "check_metric",
    "apply_weighting",
    "sweep",
    "sweep_report",
    "load_spec",
    "SweepSpec",
    "stability_margins",
    "stability_map",
    "open_loop",
    "tune",
    "tune_linear",
    "fit",
    "FitResult",
    "read_record",
]
