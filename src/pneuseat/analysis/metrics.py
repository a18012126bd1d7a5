"""The one registry of metric names: every command, JSON document and sweep column uses these names.

A name is seat-side (the operator's acceleration, ``q_acc``) unless it is prefixed ``floor_`` (the floor's,
``z_acc``): ``a_w`` is the seat's weighted r.m.s., ``floor_a_w`` the floor's. Only the acceleration metrics have a
floor side. In a result row the per-side metrics sit under ``"seat"`` and ``"floor"`` with the bare names
(:func:`split_metric` maps one form to the other).

Two suffixes qualify a registry name in a document without making a new name (:func:`metric_of_key`):

* ``_before`` / ``_after``: the metric over the analysis window that ends at the controller's switch-on / at the
  end of the run (``pneuseat simulate``'s summary: ``a_rms_before``, ``p_pp_after``, ``air_g_per_s_after``);
* ``_hz``: the frequencies of a sweep at which the count is non-zero (the damping test's flags:
  ``end_stop_hits_hz``, ``separation_events_hz``).

``Metric.reported_by`` names the outputs that carry a metric (``simulate``: its summary.json / ``--json``;
``evaluate``: an evaluation row, its JSON and CSV, and so a sweep column; ``damping``; ``transmissibility``;
``study``: study.json and the report; ``compare``: a comparison row, compare.json and compare.csv);
:func:`metric_names` filters on it.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError

#: Prefix of the floor-side acceleration metrics.
FLOOR_PREFIX = "floor_"
#: Suffixes of a metric measured over the window before the controller's switch-on / at the end of the run.
WINDOW_SUFFIXES = ("_before", "_after")
#: Suffix of the list of a sweep's frequencies (Hz) at which a count metric is non-zero.
FREQUENCIES_SUFFIX = "_hz"

#: The outputs a metric can be reported by.
OUTPUTS = ("simulate", "evaluate", "damping", "transmissibility", "study", "compare")


@dataclass(frozen=True)
class Metric:
    """A metric's unit (SI, ``-`` for a ratio, ``count``), one-line meaning, and the outputs that report it."""

    unit: str
    description: str
    reported_by: tuple[str, ...] = ()


_EV = ("evaluate", "study")
_EVC = ("evaluate", "study", "compare")
_SIM = ("simulate", "study")
_SIMC = ("simulate", "study", "compare")

#: Acceleration metrics, each with a seat side (bare name) and a floor side (``floor_`` name); ISO 2631-1, Wk.
ACCELERATION_METRICS: dict[str, Metric] = {
    "a_w": Metric("m/s^2", "frequency-weighted r.m.s. acceleration (ISO 2631-1 eq. 1, Wk)", _EVC),
    "a_rms": Metric("m/s^2", "unweighted r.m.s. acceleration", ("simulate", "evaluate", "study")),
    "vdv": Metric("m/s^1.75", "vibration dose value, (integral of a_w^4 dt)^(1/4) (ISO 2631-1 eq. 5)", _EVC),
    "mtvv": Metric(
        "m/s^2", "maximum transient vibration value: largest 1 s running r.m.s. of a_w (ISO 2631-1 eq. 4)", _EV
    ),
    "crest": Metric("-", "crest factor: peak |a_w| over a_w (ISO 2631-1 6.2.1)", _EV),
}

#: Metrics of the whole run (no floor side).
RUN_METRICS: dict[str, Metric] = {
    "seat_value": Metric("-", "SEAT value: a_w of the seat over a_w of the floor (ISO 7096, ISO 10326-1)", _EVC),
    "comfort": Metric("-", "every ISO 2631-1 Annex C comfort reaction whose band holds the seat's a_w", _EV),
    "stroke_use": Metric("-", "fraction of the seat's travel between the end stops used during the run", _EVC),
    "end_stop_hits": Metric(
        "count",
        "contacts with the end-stop bumpers during the run (in a sweep: per frequency)",
        ("simulate", "evaluate", "damping", "study", "compare"),
    ),
    "separation_events": Metric(
        "count",
        "times the operator would have left the seat (downward acceleration > g; in a sweep: per frequency)",
        ("simulate", "evaluate", "damping", "study", "compare"),
    ),
    "invalid_from": Metric(
        "s",
        "time of the first separation, from which the model is not valid; null if none",
        ("simulate", "evaluate", "study", "compare"),
    ),
    "air_g_per_s": Metric("g/s", "mean air mass drawn from the supply", ("simulate", "evaluate", "study", "compare")),
    "air_nl_per_min": Metric(
        "NL/min",
        "the same air use in normal litres per minute (ISO 8778 ANR reference conditions, 1.185 kg/m^3)",
        _SIMC,
    ),
    "air_power_w": Metric("W", "air power of that use, M R T_supply ln(p_supply / p_atm) (isothermal exergy)", _SIMC),
    "valve_saturation_fraction": Metric(
        "-",
        "share of the time after switch-on the valve command sits at a limit of its range (0 for the passive seat)",
        ("simulate", "evaluate", "study", "compare"),
    ),
    "valve_duty": Metric(
        "-",
        "share of the time the valve is open to the supply or the exhaust, not at its closed "
        "position (a port's flow area above 1 % of the largest; 0 for the passive seat)",
        ("compare",),
    ),
    "reduction": Metric(
        "-",
        "a_rms of the operator before the controller's switch-on over a_rms at the end of the run (paper Fig 4)",
        _SIM,
    ),
    "p_pp": Metric("Pa", "peak-to-peak chamber pressure (paper Fig 6)", _SIM),
    "supply_pressure_min": Metric(
        "Pa",
        "lowest absolute pressure at the valve's supply port over the run: the tank's sag, or the regulator's "
        "pressure (supply.pressure for an ideal supply)",
        _SIM,
    ),
    "T_pp": Metric("K", "peak-to-peak chamber temperature (paper Fig 6)", _SIM),
}

#: Metrics of a frequency sweep (transmissibility curve, damping test), per controller.
SWEEP_METRICS: dict[str, Metric] = {
    "peak_transmissibility": Metric(
        "-",
        "largest acceleration transmissibility (operator over floor, first "
        "harmonic) over the sweep, refined by a parabola: the damping test's H "
        "(ISO 10326-1 10.3, Formula (5))",
        ("damping", "transmissibility", "study"),
    ),
    "resonance_hz": Metric("Hz", "frequency of that peak", ("damping", "transmissibility", "study")),
    "isolation_above_hz": Metric(
        "Hz", "frequency above which the transmissibility stays below 1 (null if never)", ("transmissibility", "study")
    ),
}

#: Every metric name -> Metric, in the order tables and columns show them.
METRICS: dict[str, Metric] = {
    **ACCELERATION_METRICS,
    **{
        FLOOR_PREFIX + k: Metric(
            m.unit, "floor " + m.description, tuple(o for o in m.reported_by if o != "compare" or k == "a_w")
        )
        for k, m in ACCELERATION_METRICS.items()
    },  # a comparison row carries the floor's a_w only
    **RUN_METRICS,
    **SWEEP_METRICS,
}


def metric_names(reported_by: str | None = None) -> list[str]:
    """All valid metric names, in registry order; with ``reported_by`` (one of :data:`OUTPUTS`) only those that
    output carries (``metric_names("evaluate")``: the columns of an evaluation row, which a sweep can keep)."""
    if reported_by is None:
        return list(METRICS)
    if reported_by not in OUTPUTS:
        raise InputError(f"reported_by = {reported_by!r}; choose one of: {', '.join(OUTPUTS)}")
    return [k for k, m in METRICS.items() if reported_by in m.reported_by]


def check_metric(name: str) -> Metric:
    """The :class:`Metric` called ``name``; an unknown name is an InputError listing the valid ones.

    Examples
    --------
    >>> import pneuseat as ps
    >>> m = ps.check_metric("seat_value")
    >>> m.unit, m.description
    ('-', 'SEAT value: a_w of the seat over a_w of the floor (ISO 7096, ISO 10326-1)')
    >>> ps.check_metric("seat value")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    pneuseat.errors.InputError: unknown metric 'seat value'; valid: ...
    """
    try:
        return METRICS[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown metric {name!r}; valid: {', '.join(METRICS)}") from None


def split_metric(name: str) -> tuple[str | None, str]:
    """``(side, key)`` of a metric name: ``"floor_vdv"`` -> ("floor", "vdv"), ``"vdv"`` -> ("seat", "vdv"), and
    ``(None, name)`` for a run metric such as ``"seat_value"``."""
    check_metric(name)
    if name.startswith(FLOOR_PREFIX):
        return "floor", name[len(FLOOR_PREFIX) :]
    if name in ACCELERATION_METRICS:
        return "seat", name
    return None, name


def window_key(name: str, window: str) -> str:
    """The document key of metric ``name`` over a window: ``window_key("a_rms", "before") == "a_rms_before"``."""
    check_metric(name)
    suffix = "_" + str(window)
    if suffix not in WINDOW_SUFFIXES:
        raise InputError(f"window = {window!r}; choose one of: {', '.join(s[1:] for s in WINDOW_SUFFIXES)}")
    return name + suffix


def metric_of_key(key: str) -> str | None:
    """The registry metric a document key reports, or None when it is not a metric's name.

    ``"a_w"`` -> ``"a_w"``; ``"floor_a_rms_after"`` -> ``"floor_a_rms"`` (window suffix);
    ``"end_stop_hits_hz"`` -> ``"end_stop_hits"`` (the sweep frequencies where it is non-zero); ``"alpha"`` -> None.
    """
    if not isinstance(key, str):
        return None
    if key in METRICS:
        return key
    for suffix in (*WINDOW_SUFFIXES, FREQUENCIES_SUFFIX):
        if key.endswith(suffix) and key[: -len(suffix)] in METRICS:
            base = key[: -len(suffix)]
            if suffix == FREQUENCIES_SUFFIX and METRICS[base].unit != "count":
                return None
            return base
    return None
