"""The study file of a parameter sweep: what to vary, how to sample it, what to run and what to keep.

A study file is TOML (see ``docs/sweeps.md``)::

    params = "paper"                       # a shipped set or a path (relative to the study file)
    controllers = ["passive", "pid"]
    metrics = ["seat_value", "a_w"]        # names of the metric registry (pneuseat.METRICS)
    accurate = false                       # optional: true runs every case at 100x tighter tolerances
    [[excitations]]
    input = "EM3"                          # an input class, "road:C@10kmh", a CSV path, or sine = 2.0 (Hz)
    duration = 60
    seed = 1
    [sampling]                             # optional: method = "grid" (default), "random" or "lhs"
    method = "lhs"
    n = 64
    seed = 7
    [vary]                                 # dotted parameter names, as `pneuseat params export` prints them
    "seat.mass" = [60.0, 80.0, 100.0]      # a list: every value (crossed with the other lists)
    "cylinder.dead_volume" = { min = 2e-4, max = 4e-4 }           # a range: sampled (random, lhs) ...
    "spring.stiffness" = { min = 0.0, max = 4000.0, steps = 5 }   # ... or a grid of `steps` values
    "seat.mass_after_step" = { dist = "normal", mean = 80.0, sd = 10.0 }  # a distribution (random, lhs)

Every error names the key, the value and what is allowed.
"""

from __future__ import annotations

import hashlib
import json
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .. import validate
from ..analysis.metrics import metric_names
from ..errors import InputError

SAMPLING_METHODS = ("grid", "random", "lhs")
DISTRIBUTIONS = ("uniform", "normal", "lognormal")
_TOP_KEYS = {"params", "controllers", "metrics", "excitations", "vary", "sampling", "name", "accurate"}
_EXC_KEYS = {"input", "sine", "accel_amp", "duration", "seed"}


@dataclass(frozen=True)
class ExcitationSpec:
    """One floor excitation of the sweep: an input for the test bench (class, road, CSV) or a sine."""

    input: str | None = None
    sine_hz: float | None = None
    accel_amp: float = 1.0
    duration: float = 60.0
    seed: int = 1

    @property
    def label(self) -> str:
        """The ``excitation`` column of the results."""
        if self.sine_hz is not None:
            return f"sine:{self.sine_hz:g}Hz@{self.accel_amp:g}"
        return str(self.input)


@dataclass(frozen=True)
class Vary:
    """How one parameter varies: ``values`` (a list), or a range ``lo``..``hi`` (``steps`` values on a grid, else
    sampled uniformly), or a distribution ``dist`` with ``mean`` and ``sd`` (of the log for lognormal)."""

    name: str
    values: tuple | None = None
    lo: float | None = None
    hi: float | None = None
    steps: int | None = None
    dist: str = "uniform"
    mean: float | None = None
    sd: float | None = None

    @property
    def is_list(self) -> bool:
        return self.values is not None or self.steps is not None


@dataclass(frozen=True)
class SweepSpec:
    """A validated study file."""

    params: str
    controllers: tuple[str, ...]
    metrics: tuple[str, ...]
    excitations: tuple[ExcitationSpec, ...]
    vary: tuple[Vary, ...]
    method: str = "grid"
    n: int = 0
    seed: int = 0
    name: str = "sweep"
    accurate: bool = False
    source: str = field(default="<dict>", compare=False)

    def to_dict(self) -> dict:
        """The study as a plain dict (the content of a study file), without its source."""
        d = asdict(self)
        d.pop("source")
        return d

    def fingerprint(self) -> str:
        """A hash of everything that decides the cases and their results (not where the file lies)."""
        return hashlib.sha1(json.dumps(self.to_dict(), sort_keys=True, default=str).encode()).hexdigest()[:16]


def _err(where: str, msg: str) -> InputError:
    return InputError(f"{where}: {msg}")


def _checked(where: str, check, *args, **kwargs):
    """``check(*args, **kwargs)``, a validator of :mod:`pneuseat.validate`, its one-line message (the key, the value,
    what is allowed) after ``where`` (the file and the table the key is in)."""
    try:
        return check(*args, **kwargs)
    except InputError as err:
        raise _err(where, str(err)) from None


def _excitation(where, i, d) -> ExcitationSpec:
    w = f"{where}: excitations[{i}]"
    if not isinstance(d, dict):
        raise _err(w, f'must be a table like {{ input = "EM3", duration = 60, seed = 1 }}, got {d!r}')
    unknown = set(d) - _EXC_KEYS
    if unknown:
        raise _err(w, f"unknown key(s) {', '.join(sorted(unknown))}; allowed: {', '.join(sorted(_EXC_KEYS))}")
    if ("input" in d) == ("sine" in d):
        raise _err(w, 'give exactly one of input = "EM3" (class, "road:C@10kmh" or a CSV path) or sine = HZ')
    duration = _checked(w, validate.at_least, "duration", d.get("duration", 60.0), 10.0, "s")
    seed = _checked(w, validate.integer, "seed", d.get("seed", 1), minimum=0)
    if "sine" in d:
        return ExcitationSpec(
            sine_hz=_checked(w, validate.positive, "sine", d["sine"], "Hz"),
            accel_amp=_checked(w, validate.positive, "accel_amp", d.get("accel_amp", 1.0), "m/s^2"),
            duration=duration,
            seed=seed,
        )
    if "accel_amp" in d:
        raise _err(w, "accel_amp applies to a sine; an input class sets its own level")
    if not isinstance(d["input"], str) or not d["input"].strip():
        raise _err(w, f'input = {d["input"]!r} must be a class name ("EM3"), "road:C@10kmh" or a CSV path')
    return ExcitationSpec(input=d["input"].strip(), duration=duration, seed=seed)


def _vary(where, name, v, names) -> Vary:
    w = f"{where}: vary.{name!r}"
    if name not in names:
        sec = name.split(".", 1)[0]
        near = [n for n in names if n.startswith(sec + ".")] or names
        raise _err(w, f"unknown parameter; valid names: {', '.join(near)}")
    if isinstance(v, list):
        if not v:
            raise _err(w, "the list of values is empty")
        return Vary(name, values=tuple(v))
    if not isinstance(v, dict):
        raise _err(
            w,
            f'= {v!r} must be a list of values, {{ min, max }} (optionally steps), or {{ dist = "normal", mean, sd }}',
        )
    allowed = {"min", "max", "steps", "dist", "mean", "sd"}
    unknown = set(v) - allowed
    if unknown:
        raise _err(w, f"unknown key(s) {', '.join(sorted(unknown))}; allowed: {', '.join(sorted(allowed))}")
    dist = _checked(w, validate.one_of, "dist", v.get("dist", "uniform"), DISTRIBUTIONS, "distribution")
    if dist == "uniform":
        if "min" not in v or "max" not in v:
            raise _err(w, "a range needs min and max")
        lo, hi = _checked(w, validate.number, "min", v["min"]), _checked(w, validate.number, "max", v["max"])
        if not lo < hi:
            raise _err(w, f"min = {lo:g} must be below max = {hi:g}")
        steps = None
        if "steps" in v:
            steps = _checked(w, validate.integer, "steps", v["steps"], minimum=2)
        return Vary(name, lo=lo, hi=hi, steps=steps)
    if "steps" in v or "min" in v or "max" in v:
        raise _err(w, f"dist = {dist!r} takes mean and sd only")
    mean = _checked(w, validate.number, "mean", v.get("mean"))
    sd = _checked(w, validate.positive, "sd", v.get("sd"))
    return Vary(name, dist=dist, mean=mean, sd=sd)


def parse_spec(data: dict, source: str = "<dict>", base_dir: Path | None = None) -> SweepSpec:
    """Validate a study (as parsed TOML) into a :class:`SweepSpec`; paths are relative to ``base_dir``."""
    from ..control import STRATEGIES
    from ..params import load_params

    where = source
    if not isinstance(data, dict):
        raise _err(where, "a study must be a TOML table")
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise _err(where, f"unknown key(s) {', '.join(sorted(unknown))}; allowed: {', '.join(sorted(_TOP_KEYS))}")
    params = data.get("params", "paper")
    if not isinstance(params, str):
        raise _err(where, f'params = {params!r} must be a set name ("paper") or a path')
    if base_dir is not None and (params.endswith(".toml") or "/" in params) and not Path(params).is_absolute():
        params = str((base_dir / params).resolve())
    base = load_params(params)
    names = base.names()
    controllers = data.get("controllers", ["passive", "pid"])
    if not isinstance(controllers, (str, list)):
        raise _err(where, f'controllers = {controllers!r} must be a non-empty list, e.g. ["passive", "pid"]')
    controllers = _checked(where, validate.names, "controllers", controllers, STRATEGIES, "controller")
    metrics = data.get("metrics", ["seat_value", "a_w"])
    if not isinstance(metrics, (str, list)):
        raise _err(where, f'metrics = {metrics!r} must be a non-empty list of metric names, e.g. ["seat_value"]')
    metrics = _checked(where, validate.names, "metrics", metrics, metric_names("evaluate"), "metric")
    excs = data.get("excitations")
    if excs is None:
        raise _err(where, 'no [[excitations]]: give at least one, e.g. [[excitations]] input = "EM3"')
    if isinstance(excs, dict):
        excs = [excs]
    if not isinstance(excs, list) or not excs:
        raise _err(where, "excitations must be one or more [[excitations]] tables")
    excitations = []
    for i, e in enumerate(excs):
        ex = _excitation(where, i, e)
        if (
            ex.input is not None
            and base_dir is not None
            and ex.input.lower().endswith(".csv")
            and not Path(ex.input).is_absolute()
        ):
            ex = ExcitationSpec(input=str((base_dir / ex.input).resolve()), duration=ex.duration, seed=ex.seed)
        excitations.append(ex)
    vary_d = data.get("vary", {})
    if not isinstance(vary_d, dict):
        raise _err(where, "[vary] must be a table of dotted parameter names")
    vary = tuple(_vary(where, k, v, names) for k, v in vary_d.items())
    samp = data.get("sampling", {})
    if not isinstance(samp, dict):
        raise _err(where, "[sampling] must be a table: method, n, seed")
    unknown = set(samp) - {"method", "n", "seed"}
    if unknown:
        raise _err(where, f"sampling: unknown key(s) {', '.join(sorted(unknown))}; allowed: method, n, seed")
    method = _checked(where, validate.one_of, "sampling.method", samp.get("method", "grid"), SAMPLING_METHODS, "method")
    n = seed = 0
    ranged = [v for v in vary if not v.is_list]
    if method == "grid":
        if ranged:
            raise _err(
                where,
                f"vary.{ranged[0].name!r} is a range or distribution without steps: give steps = N "
                'for a grid, or [sampling] method = "lhs" / "random" with n',
            )
        if samp.get("n") is not None:
            raise _err(where, 'sampling.n applies to method = "random" or "lhs"; a grid runs every value')
    else:
        if samp.get("n") is None:
            raise _err(where, f"sampling.n is missing: method = {method!r} needs the number of points, e.g. n = 64")
        n = _checked(where, validate.integer, "sampling.n", samp["n"], minimum=1)
        seed = _checked(where, validate.integer, "sampling.seed", samp.get("seed", 0), minimum=0)
        if not ranged:
            raise _err(where, f"sampling.method = {method!r} needs at least one range or distribution in [vary]")
    name = data.get("name", Path(source).stem if source != "<dict>" else "sweep")
    accurate = data.get("accurate", False)
    if not isinstance(accurate, bool):
        raise _err(where, f"accurate = {accurate!r} must be true or false (true: 100x tighter solver tolerances)")
    return SweepSpec(
        params=params,
        controllers=tuple(controllers),
        metrics=tuple(metrics),
        excitations=tuple(excitations),
        vary=vary,
        method=method,
        n=n,
        seed=seed,
        name=str(name),
        accurate=accurate,
        source=source,
    )


def load_spec(path) -> SweepSpec:
    """Read and validate a study file (TOML)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"study file {str(p)!r} not found")
    try:
        data = tomllib.loads(p.read_text())
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"{p}: not valid TOML: {e}") from None
    return parse_spec(data, source=str(p), base_dir=p.parent.resolve())
