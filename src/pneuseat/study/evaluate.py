"""The software seat test bench: random floor inputs (ISO 7096 classes, ISO 8608 roads, measured files) through
the seat, judged by ISO 2631-1 comfort metrics and the SEAT value (issue #5)."""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..analysis.psd import WelchAccumulator
from ..control import controller_code
from ..errors import InputError
from ..params.schema import seat_height
from ..run.stream import simulate_streamed

#: An ISO 8608 road input as the test bench names it: ``road:<class A-H>@<speed>kmh``.
ROAD_INPUT = re.compile(r"^road:([A-Ha-h])@([0-9.]+)\s*km/?h$")


@dataclass
class Floor:
    """A resolved floor input: its name as reported, the excitation, and its target PSD if it has one."""

    name: str
    excitation: object
    target_psd: Callable | None = None
    band: tuple[float, float] | None = None


def resolve_input(spec: str, duration: float, seed: int, params) -> Floor:
    """``"EM3"`` (an input class), ``"road:C@10kmh"`` (ISO 8608 road at a speed) or a CSV file's path."""
    from ..excitation import measured, road, spectra

    m = ROAD_INPUT.match(spec.strip())
    if m:
        cls, speed = m.group(1).upper(), float(m.group(2))
        return Floor(f"road:{cls}@{speed:g}kmh", road.road_floor(cls, speed, duration, seed=seed, params=params))
    path = Path(spec)
    if path.suffix.lower() == ".csv" or path.exists():
        return Floor(path.name, measured.read_floor_csv(path))
    try:
        ic = spectra.input_class(spec)
    except InputError:
        ic = None
    if ic is not None:
        return Floor(ic.name, spectra.class_floor(ic.name, duration, seed=seed), ic.psd, (ic.f_min, ic.f_max))
    raise InputError(
        f"input {spec!r} is neither an input class ({', '.join(spectra.INPUT_CLASSES)}), a road "
        "'road:<A-H>@<speed>kmh', nor a CSV file"
    )


@dataclass
class Evaluation:
    """One row per input x controller (the issue's JSON form: :meth:`to_json`), and what the plots draw.

    ``spectra[(input, controller)]``: the Welch PSDs (:meth:`pneuseat.analysis.psd.WelchAccumulator.result`);
    ``weighted[(input, controller)]``: the first seconds of the floor and seat accelerations, Wk-weighted
    (:func:`weighted_excerpt`); ``floors[input]``: the resolved :class:`Floor`.
    """

    rows: list[dict]
    spectra: dict = field(default_factory=dict)
    floors: dict = field(default_factory=dict)
    weighted: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """The rows as the issue's JSON form: ``{"results": rows}``."""
        return {"results": self.rows}

    def to_dataframe(self):
        """One row per input x controller: the seat's metrics, the floor's as ``floor_*`` columns, the comfort."""
        import pandas as pd

        flat = []
        for r in self.rows:
            d = {k: v for k, v in r.items() if k not in ("floor", "seat", "comfort")}
            d.update({f"floor_{k}": v for k, v in r["floor"].items()})
            d.update(r["seat"])
            d["comfort"] = "; ".join(r["comfort"])
            flat.append(d)
        return pd.DataFrame(flat)

    def plot(self, out_dir, show: bool = False):
        """``psd_<input>.png`` and ``weighted_<input>.png`` per input in ``out_dir``; returns their paths."""
        from ..plots.evaluation import plot_evaluation

        return plot_evaluation(self, out_dir, show=show)


def weighted_excerpt(spectrum: dict) -> dict | None:
    """The excerpt a Welch spectrum kept (its ``excerpt``: ``t``, seat ``q``, floor ``z``, m/s^2) weighted with
    ISO 2631-1 Wk: ``{"t", "floor", "seat"}``; None when there is no spectrum or fewer than two samples."""
    from ..analysis.weighting import apply_weighting

    ex = spectrum.get("excerpt") if spectrum else None
    if ex is None or ex["t"].size < 2:
        return None
    fs = 1.0 / (ex["t"][1] - ex["t"][0])
    return {"t": ex["t"], "floor": apply_weighting(ex["z"], fs, "Wk")[0], "seat": apply_weighting(ex["q"], fs, "Wk")[0]}


def evaluate_floor(
    params,
    controller: str,
    floor: Floor,
    duration: float,
    options=None,
    consumers: list | None = None,
    floor_figures: dict | None = None,
) -> dict:
    """One evaluation row: ``floor`` (a resolved input, or any excitation wrapped in a :class:`Floor`) through the
    seat with ``controller`` for ``duration`` seconds (see :func:`evaluate` for the keys). ``consumers`` get
    every chunk too (e.g. a PSD accumulator). ``floor_figures``: the row's ``floor`` figures from an earlier run
    of the same floor and duration (the floor's acceleration does not depend on the seat), not computed again."""
    from ..analysis.comfort import ComfortMetrics, comfort_reaction

    cyl, mech = params.cylinder, params.mechanism
    travel = seat_height(mech.kind, mech.half_link, cyl.min_length + cyl.stroke) - seat_height(
        mech.kind, mech.half_link, cyl.min_length
    )
    comfort = ComfortMetrics("Wk", sides=("seat",) if floor_figures else ("seat", "floor"))
    run = simulate_streamed(
        params,
        controller,
        floor.excitation,
        duration,
        options=options,
        consumers=[comfort, *(consumers or [])],
        accelerations=False,  # the row reads the height range and the saturation; comfort weights the rest
    )
    cm = comfort.result()
    seat, fl = cm["seat"], (dict(floor_figures) if floor_figures else cm["floor"])
    m = run.metrics
    return {
        "input": floor.name,
        "controller": controller,
        "floor": fl,
        "seat": seat,
        "seat_value": seat["a_w"] / fl["a_w"] if fl["a_w"] > 0 else None,
        "comfort": comfort_reaction(seat["a_w"]),
        "stroke_use": (m["y_max"] - m["y_min"]) / travel,
        "end_stop_hits": run.end_stop_hits,
        "separation_events": run.separation_events,
        "valve_saturation_fraction": m["valve_saturation_fraction"],
        "invalid_from": run.invalid_from,
        "air_g_per_s": 1e3 * run.air_in / run.duration,
    }


def evaluate(
    params="paper",
    inputs: Sequence[str] = ("EM3",),
    controllers: Sequence[str] = ("passive", "pid"),
    duration: float = 180.0,
    seed: int = 1,
    options=None,
    progress: Callable[[int, int, str], None] | None = None,
) -> Evaluation:
    """Run every input through every controller's seat for ``duration`` seconds and judge it.

    Per row: floor and seat {a_w, a_rms, vdv, mtvv, crest} (ISO 2631-1, Wk), ``seat_value`` = a_w(seat)/a_w(floor),
    ``comfort`` (every ISO 2631-1 Annex C category the seat's a_w falls in), ``stroke_use`` (seat travel used over
    the seat's full travel), ``end_stop_hits``, ``separation_events``, ``valve_saturation_fraction`` (share of the
    output samples with the valve command at a limit of its range; 0 for the passive seat), ``invalid_from`` and
    ``air_g_per_s``.

    Examples
    --------
    A short test on the EM3 input (ISO 7096 runs 180 s; 10 s is the shortest allowed):

    >>> import pneuseat as ps
    >>> ev = ps.evaluate("paper", ["EM3"], ["pid"], duration=10.0)
    >>> row = ev.rows[0]
    >>> row["input"], row["controller"], sorted(row["seat"])
    ('EM3', 'pid', ['a_rms', 'a_w', 'crest', 'mtvv', 'vdv'])
    >>> row["seat_value"] == row["seat"]["a_w"] / row["floor"]["a_w"]  # the SEAT value, by its definition
    True
    >>> ev.to_dataframe().shape[0]  # one row per input x controller
    1
    """
    from ..params import as_params

    params = as_params(params)
    if isinstance(controllers, str):
        controllers = [c.strip() for c in controllers.split(",") if c.strip()]
    for c in controllers:
        controller_code(c)
    if not inputs:
        raise InputError("give at least one input (--input, --road or --floor-csv)")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration >= 10.0):
        raise InputError(f"duration = {duration!r} must be at least 10 s (ISO 7096 uses 180 s)")
    floors = [resolve_input(s, duration, seed, params) for s in inputs]
    rows, spectra, weighted = [], {}, {}
    total, done = len(floors) * len(controllers), 0
    for fl in floors:
        for c in controllers:
            welch = WelchAccumulator()
            rows.append(evaluate_floor(params, c, fl, duration, options=options, consumers=[welch]))
            spectra[(fl.name, c)] = welch.result()
            wk = weighted_excerpt(spectra[(fl.name, c)])
            if wk is not None:
                weighted[(fl.name, c)] = wk
            done += 1
            if progress is not None:
                progress(done, total, f"{fl.name} / {c}")
    return Evaluation(rows, spectra, {fl.name: fl for fl in floors}, weighted)
