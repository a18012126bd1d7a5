"""One answer of the design page: a pure function of a checked :class:`~.request.Request`, JSON-able.

Per controller, in turn: the nonlinear transmissibility (sine dwells at the request's frequencies, the set's
``excitation.accel_amp``; the linearised curve when asked), the SEAT value, a_w, end-stop hits and air use of a run
on the chosen ISO 7096 input class, the Fig 4 time response (a 2 Hz sine with the controller switched on at 5 s)
and, for an active controller, the closed-loop stability margins. ``cancelled()`` is asked between the pieces: when
it says True the answer is ``{"cancelled": True}`` and no more work is started.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..excitation import Sine
from ..run.simulate import simulate
from ..stability import stability_margins
from ..study.evaluate import evaluate_floor, resolve_input
from ..transmissibility import transmissibility
from . import limits
from .request import Request, frequencies

#: The seed of the input class's random floor (the same floor for every controller and every request).
SEED = 1


class Cancelled(Exception):
    """A newer request of the same page has replaced this one."""


def _curve(request: Request, controller: str, freqs: np.ndarray, method: str) -> dict[str, Any]:
    tr = transmissibility(request.params, [controller], freqs, method=method)
    return {
        "alpha": tr.curves[controller],
        "resonance_hz": tr.resonance_hz[controller],
        "peak_transmissibility": tr.peak[controller],
        "isolation_above_hz": tr.isolation_above_hz[controller],
        "flagged_hz": tr.flagged_hz.get(controller, []) if method != "linear" else [],
    }


def _seat(request: Request, controller: str, floor, floor_figures) -> dict[str, Any]:
    row = evaluate_floor(request.params, controller, floor, request.seat_duration, floor_figures=floor_figures)
    return {
        "seat_value": row["seat_value"],
        "seat_a_w": row["seat"]["a_w"],
        "floor_a_w": row["floor"]["a_w"],
        "end_stop_hits": row["end_stop_hits"],
        "air_g_per_s": row["air_g_per_s"],
        "floor": row["floor"],
    }


def _time_response(request: Request, controller: str) -> dict[str, Any]:
    amp = request.params.excitation.accel_amp
    res = simulate(
        request.params,
        controller,
        Sine(freq_hz=limits.SINE_HZ, accel_amp=amp),
        duration=limits.TIME_RESPONSE_S,
        on_at=limits.ON_AT_S,
    )
    t, q, z = res.t, res.signal("q_acc"), res.signal("z_acc")
    step = max(1, int(np.ceil(t.size / limits.TIME_POINTS)))
    return {"t": t[::step], "q_acc": q[::step], "z_acc": z[::step]}


def _margins(request: Request, controller: str) -> dict[str, Any] | None:
    if controller == "passive":
        return None
    m = stability_margins(request.params, controller)
    return {
        "stable": m.stable,
        "phase_margin_deg": m.phase_margin_deg,
        "gain_margin": m.gain_margin,
        "gain_margin_infinite": m.gain_margin is not None and np.isinf(m.gain_margin),
        "delay_margin_s": m.delay_margin_s,
        "note": m.note,
    }


def compute(request: Request, cancelled: Callable[[], bool] = lambda: False) -> dict[str, Any]:
    """The page's figures for ``request`` (see the module's docstring); ``{"cancelled": True}`` when
    ``cancelled()`` turns True between two pieces of work."""
    try:
        return _compute(request, cancelled)
    except Cancelled:
        return {"cancelled": True, "seq": request.seq}


def _compute(request: Request, cancelled: Callable[[], bool]) -> dict[str, Any]:
    def checkpoint():
        if cancelled():
            raise Cancelled

    freqs = np.asarray(frequencies(request.points))
    checkpoint()
    floor = resolve_input(request.input_class, request.seat_duration, SEED, request.params)
    per: dict[str, dict[str, Any]] = {}
    floor_figures = None
    for c in request.controllers:
        checkpoint()
        out: dict[str, Any] = {"nonlinear": _curve(request, c, freqs, "nonlinear")}
        if request.linear:
            out["linear"] = _curve(request, c, freqs, "linear")
        checkpoint()
        out["seat"] = _seat(request, c, floor, floor_figures)
        floor_figures = out["seat"].pop("floor")
        checkpoint()
        out["time"] = _time_response(request, c)
        out["margins"] = _margins(request, c)
        per[c] = out
    metrics = {}
    for c, out in per.items():
        nl, seat, mg = out["nonlinear"], out["seat"], out["margins"]
        metrics.update(
            {
                f"resonance_hz.{c}": nl["resonance_hz"],
                f"peak_transmissibility.{c}": nl["peak_transmissibility"],
                f"isolation_above_hz.{c}": nl["isolation_above_hz"],
                f"seat_value.{c}": seat["seat_value"],
                f"seat_a_w.{c}": seat["seat_a_w"],
                f"end_stop_hits.{c}": seat["end_stop_hits"],
                f"air_g_per_s.{c}": seat["air_g_per_s"],
                f"phase_margin_deg.{c}": mg["phase_margin_deg"] if mg else None,
                f"delay_margin_s.{c}": mg["delay_margin_s"] if mg else None,
            }
        )
    return {
        "seq": request.seq,
        "set": request.params.name,
        "freqs_hz": freqs,
        "accel_amp": request.params.excitation.accel_amp,
        "input_class": request.input_class,
        "seat_duration": request.seat_duration,
        "floor_a_w": floor_figures["a_w"] if floor_figures else None,
        "controllers": per,
        "metrics": metrics,
    }
