"""The sliders of the design page: which parameters, over which range and scale, with their unit and provenance.

A slider is a parameter that shapes the ride: the seat's mass, the chamber's dead volume, the cylinder's viscous
friction, the PID's gains, and the main value of each hardware component the set has (an air spring's extra volume,
an auxiliary reservoir, a hose, a linear damper). Its range spans the set's value by a factor (log scale) or a share
of it (linear scale), narrowed to the schema's allowed range; unit, provenance and description come from the set.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..params import ParameterSet
from ..params.schema import within_schema

#: Log sliders span value / LOG_SPAN to value * LOG_SPAN; linear ones value * (1 -+ LINEAR_SPAN).
LOG_SPAN, LINEAR_SPAN = 4.0, 0.5
#: Positions of a slider between its ends.
STEPS = 200


@dataclass(frozen=True)
class Slider:
    """One slider: ``low``..``high`` in the parameter's SI ``unit``; ``scale`` "log" or "linear"."""

    name: str
    value: float
    low: float
    high: float
    scale: str
    unit: str
    provenance: str
    description: str
    group: str

    def as_dict(self) -> dict:
        return asdict(self)


# (dotted name, scale, group, the range's upper end when the value is 0: a linear slider from 0)
_CORE = (
    ("seat.mass", "linear", "seat", 0.0),
    ("cylinder.dead_volume", "log", "air spring", 0.0),
    ("cylinder.viscous", "linear", "seat", 2000.0),
    ("pid.kp", "log", "PID", 1.0e-4),
    ("pid.ki", "log", "PID", 1.0e-4),
)


def _hardware(params: ParameterSet) -> list[tuple[str, str, str, float]]:
    """The hardware sliders of the components the set has."""
    out = []
    if params.actuator.kind == "air_spring":
        out.append(("actuator.extra_volume", "linear", "air spring", 1.0e-4))
    if params.reservoir.volume > 0:
        out += [("reservoir.volume", "log", "reservoir", 0.0), ("reservoir.orifice_diameter", "log", "reservoir", 0.0)]
    if params.line.length > 0:
        out += [("line.length", "log", "hose", 0.0), ("line.inner_diameter", "log", "hose", 0.0)]
    if params.damper.model == "linear":
        out.append(("damper.coefficient", "linear", "damper", 3000.0))
    return out


def _span(name: str, value: float, scale: str, upper_if_zero: float) -> tuple[float, float, str]:
    if value > 0 and scale == "log":
        lo, hi = value / LOG_SPAN, value * LOG_SPAN
    elif value > 0:
        lo, hi = value * (1.0 - LINEAR_SPAN), value * (1.0 + LINEAR_SPAN)
    else:  # a value of 0 (no viscous term, no integral action): a linear slider from 0
        lo, hi, scale = 0.0, upper_if_zero or 1.0, "linear"
    lo2, hi2 = within_schema(name, lo, hi)
    return (0.0 if lo == 0.0 else lo2), hi2, scale


def sliders(params: ParameterSet) -> list[Slider]:
    """The page's sliders for ``params``, in the page's order (the core parameters, then the hardware's)."""
    out = []
    for name, scale, group, upper in (*_CORE, *_hardware(params)):
        value = float(params.get(name))
        lo, hi, sc = _span(name, value, scale, upper)
        out.append(
            Slider(
                name,
                value,
                lo,
                hi,
                sc,
                params.unit(name),
                params.provenance.get(name, ""),
                params.description(name),
                group,
            )
        )
    return out


def slider_names(params: ParameterSet) -> list[str]:
    """The dotted names of :func:`sliders`."""
    return [s.name for s in sliders(params)]


def is_log(slider: Slider) -> bool:
    """Whether the slider moves in equal steps of log10 (its value and both ends then are positive)."""
    return slider.scale == "log" and slider.low > 0 and math.isfinite(slider.high)
