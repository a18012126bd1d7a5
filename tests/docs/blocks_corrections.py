"""Pins of issue 18's corrections: how docs/model.md reads eq 13 (the PDD²'s position term) and what the paper set's
dead volume is (an auxiliary volume, by its size), held to the model and to the set's values."""

from __future__ import annotations

import math

import measured
import runs_b as rb
from runs_b import require

PAGE = "docs/model.md"
PAPER = "src/pneuseat/params/sets/paper.toml"


def _zero_poles(k_level: float) -> tuple[int, bool]:
    """The linearised PDD² loop's poles at zero, and whether it is stable, with the position term's gain k_level."""
    import pneuseat as ps

    lin = ps.linearize(rb.paper().replace({"pdd2.k_level": k_level}), "pdd2")
    return lin.zero_poles, lin.stable


@measured.pin("model-eq13-readings", PAGE, "what eq 13 does read as printed and with its position term")
def eq13_readings() -> list[str]:
    """As printed (k_level = 0) the ride height is a neutral mode: a second pole at zero beside the one every loop
    has here; the position term (the shipped k_level) takes it into the left half-plane, the loop stable."""
    printed, _ = _zero_poles(0.0)
    meant, stable = _zero_poles(rb.paper().pdd2.k_level)
    require(printed == 2, f"eq 13 as printed has {printed} poles at zero, not a second one")
    require(meant == 1 and stable, "the position term does not move the neutral pole into the left half-plane")
    require(rb.paper().pdd2.k_level > 0, "the shipped set has no position term")
    return [
        "the linearised loop has a second pole at zero",
        "the neutral pole moves into the left half-plane",
        "the meant K3 is −`k_level`",
    ]


def _dead_volume_figures() -> tuple[float, float, float, float]:
    """(dead volume in L, its length along the bore in mm, the bore in mm, the stroke swept to the ride position
    in mm), from the set's values: V / A, 2 sqrt(A / pi), ride_position x stroke."""
    c = rb.paper().cylinder
    return (
        1e3 * c.dead_volume,
        1e3 * c.dead_volume / c.area,
        1e3 * 2.0 * math.sqrt(c.area / math.pi),
        1e3 * c.ride_position * c.stroke,
    )


@measured.pin("model-dead-volume-size", PAGE, "the dead volume's size against the bore and the stroke")
def dead_volume_size() -> list[str]:
    """0.4 L is more of the bore than the piston sweeps to mid-stroke: an auxiliary volume, not a port's."""
    litres, along, bore, swept = _dead_volume_figures()
    require(along > swept, "the dead volume is not longer than the stroke swept to the ride position")
    require(rb.paper().cylinder.ride_position == 0.5, "the ride position is not mid-stroke")
    return [
        f"`cylinder.dead_volume = {litres:.1f} L`",
        f"is {along:.0f} mm of the {bore:.0f} mm bore, more than the {swept:.0f} mm the piston sweeps to mid-stroke",
    ]


@measured.pin("paper-dead-volume-label", PAPER, "the set file's label of the dead volume")
def dead_volume_label() -> list[str]:
    """The set file's comment gives the same numbers and calls it an auxiliary volume."""
    _, along, _, swept = _dead_volume_figures()
    return [
        f"an auxiliary volume the 2 Hz resonance needs ({along:.0f} mm of the bore, more than the {swept:.0f} mm "
        "swept to mid-stroke)"
    ]
