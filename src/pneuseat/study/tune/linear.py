"""The linear route: :func:`tune_linear` minimises the Wk-weighted output variance of the linearised seat under the
input class's target PSD, and :func:`linear_prediction` is what that model predicts for one set of gains."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from ...analysis.random import band_integral, davenport_peak_factor, frequency_grid, frequency_responses
from ...errors import InputError, PneuseatError
from ...validate import integer
from .checks import _check_duration, _check_fraction, _check_objective
from .optimiser import _rng
from .result import LinearTuneResult, _today
from .space import DEFAULT_GAINS, LINEAR_DEFAULT_GAINS, _controller, _gain_space, _start_mapping
from .text import _error_line

#: Objectives of :func:`tune_linear` (all follow from the predicted variances; VDV for a Gaussian output).
LINEAR_OBJECTIVES: tuple[str, ...] = ("a_w", "seat_value", "vdv", "a_rms")


def _state_index(states: Sequence[str], prefix: str) -> int:
    for i, s in enumerate(states):
        if s.startswith(prefix):
            return i
    raise PneuseatError(f"the linear model has no state {prefix!r} (states: {', '.join(states)})")


def linear_prediction(params, controller: str, input: str = "EM3", duration: float = 60.0, n: int = 801) -> dict:
    """What the linearised model predicts for ``controller`` on the input class ``input``: ``a_w`` (Wk),
    ``floor_a_w``, ``seat_value``, ``a_rms``, ``vdv`` (Gaussian: (3 T)^(1/4) a_w), the seat's relative motion
    ``sigma_y`` (m) and ``stroke_use`` (twice Davenport's expected largest excursion over ``duration`` over the
    seat's travel), ``end_stop_margin`` (that excursion over the distance from the ride height to the nearer
    bumper: above 1 predicts hits), and ``stable``. Friction is removed as :func:`~pneuseat.linearize.linearize`
    does; the band is the class's synthesis band."""
    from ...analysis.weighting import weighting_response
    from ...linearize import linearize
    from ...params import as_params
    from ...params.schema import seat_height

    params = as_params(params)
    ic = _linear_input(input)
    lm = linearize(params, controller)
    f = frequency_grid(ic.f_min, ic.f_max, n)
    iy, iv = _state_index(lm.states, "y - y0"), _state_index(lm.states, "dy/dt")
    h, X = frequency_responses(lm, f, (iy, iv))
    G = np.asarray(ic.psd(f), float)
    wk2 = np.abs(weighting_response("Wk", f)) ** 2
    var_w = band_integral(f, G * wk2 * np.abs(h) ** 2)
    var_fw = band_integral(f, G * wk2)
    var_u = band_integral(f, G * np.abs(h) ** 2)
    var_y = band_integral(f, G * np.abs(X[0]) ** 2)
    var_v = band_integral(f, G * np.abs(X[1]) ** 2)
    sy, sv = math.sqrt(var_y), math.sqrt(var_v)
    peak = davenport_peak_factor(sv / (2 * math.pi * sy) * duration if sy > 0 else 0.0) * sy
    cyl, mech = params.cylinder, params.mechanism
    y_lo = seat_height(mech.kind, mech.half_link, cyl.min_length)
    y_hi = seat_height(mech.kind, mech.half_link, cyl.min_length + cyl.stroke)
    yb_lo = seat_height(mech.kind, mech.half_link, cyl.min_length + cyl.bumper_length)
    yb_hi = seat_height(mech.kind, mech.half_link, cyl.min_length + cyl.stroke - cyl.bumper_length)
    y0 = lm.equilibrium.y
    a_w = math.sqrt(var_w)
    return {
        "a_w": a_w,
        "floor_a_w": math.sqrt(var_fw),
        "seat_value": a_w / math.sqrt(var_fw),
        "a_rms": math.sqrt(var_u),
        "vdv": (3.0 * duration) ** 0.25 * a_w,
        "sigma_y": sy,
        "sigma_v": sv,
        "stroke_use": 2.0 * peak / (y_hi - y_lo),
        "end_stop_margin": peak / min(yb_hi - y0, y0 - yb_lo),
        "stable": bool(lm.stable),
        "band_hz": (ic.f_min, ic.f_max),
    }


def _linear_input(input):
    from ...excitation import spectra

    try:
        return spectra.input_class(input)
    except InputError:
        raise InputError(
            f"input = {input!r}: the linear route needs an input class with a target PSD "
            f"({', '.join(spectra.INPUT_CLASSES)})"
        ) from None


def tune_linear(
    params="paper",
    controller: str = "pdd2",
    input: str = "EM3",
    objective: str = "a_w",
    max_stroke_use: float | None = 0.8,
    duration: float = 60.0,
    gains=None,
    span: float = 100.0,
    start=None,
    require_no_hits: bool = True,
    n_freq: int = 401,
    maxiter: int = 60,
    seed: int = 0,
) -> LinearTuneResult:
    """Minimise the Wk-weighted output variance of the linearised seat under the input class's target PSD.

    The objective (``a_w``, ``seat_value``, ``vdv`` or ``a_rms``; all from :func:`linear_prediction`) is a smooth
    function of the gains (default :data:`LINEAR_DEFAULT_GAINS`, else :data:`DEFAULT_GAINS`): differential
    evolution (seed ``seed``, ``maxiter`` generations, population 10 per gain) over the same log-space bounds as
    :func:`tune`, polished by L-BFGS-B. Constraints, by the same penalty: the closed loop stable, the predicted
    ``stroke_use`` <= ``max_stroke_use`` and (``require_no_hits``) the predicted largest excursion inside the
    bumpers (``end_stop_margin`` <= 1). Seconds, not minutes; the prediction ignores friction, the end stops and
    the valve's limits, so polish on the nonlinear model:
    ``tune(params, controller, input, start=tune_linear(...))``.

    Examples
    --------
    A quick search (one generation; the default 60 take seconds):

    >>> import pneuseat as ps
    >>> r = ps.tune_linear("paper", "pdd2", "EM3", maxiter=1, n_freq=101)
    >>> sorted(r.gains)
    ['pdd2.k1', 'pdd2.k2']
    >>> r.feasible, r.after["a_w"] < r.before["a_w"]  # within the limits, and the predicted a_w (m/s^2) is lower
    (True, True)
    """
    from scipy import optimize

    from ...params import as_params

    t0 = time.perf_counter()
    base = as_params(params)
    controller = _controller(controller)
    objective = _check_objective(objective, LINEAR_OBJECTIVES)
    _linear_input(input)
    duration = _check_duration(duration)
    limit = _check_fraction("max_stroke_use", max_stroke_use)
    n_freq = integer("n_freq", n_freq, minimum=3)
    maxiter = integer("maxiter", maxiter, minimum=0)
    seed = integer("seed", seed, minimum=0)
    start_map = _start_mapping(start)
    if gains is None:
        gains = LINEAR_DEFAULT_GAINS.get(controller, DEFAULT_GAINS[controller])
    space = _gain_space(base, controller, gains, span, start_map)
    count = [0]
    failures: dict[str, int] = {}  # error -> how many evaluations it failed
    failed_at: set[tuple[float, ...]] = set()

    def predict(x) -> dict:
        g = {s.name: s.from_log(float(xi)) for s, xi in zip(space, x)}
        return linear_prediction(base.replace(g, source="tuning"), controller, input, duration, n_freq)

    def violation(p) -> float:
        v = 0.0
        if limit is not None:
            v += max(0.0, p["stroke_use"] - limit) / limit
        if require_no_hits:
            v += max(0.0, p["end_stop_margin"] - 1.0)
        return v

    x0 = np.array([g.to_log(g.start) for g in space])
    try:
        p0 = predict(x0)
    except PneuseatError as e:
        raise InputError(f"tune_linear: the start gains cannot be linearised ({_error_line(e)})") from None
    scale = p0[objective] if p0[objective] > 0 else 1.0

    def fun(x) -> float:
        count[0] += 1
        try:
            p = predict(x)
        except PneuseatError as e:  # a design without solution, gains the set refuses: counted, scored the worst
            msg = _error_line(e)
            failures[msg] = failures.get(msg, 0) + 1
            failed_at.add(tuple(np.asarray(x, dtype=float)))
            return 100.0 * scale
        if not p["stable"] or not math.isfinite(p[objective]):
            return 100.0 * scale
        return p[objective] + 10.0 * scale * violation(p)

    bounds = [g.log_bounds for g in space]
    res = optimize.differential_evolution(
        fun, bounds, maxiter=maxiter, popsize=10, tol=1e-6, polish=True, init="latinhypercube", x0=x0, **_rng(seed)
    )
    x = res.x
    cand = [(fun(x), x), (fun(x0), x0)]
    x = min((c for c in cand if tuple(np.asarray(c[1], dtype=float)) not in failed_at), key=lambda c: c[0])[1]
    after = predict(x)
    gains_best = {g.name: g.from_log(float(xi)) for g, xi in zip(space, x)}
    feasible = bool(after["stable"] and violation(after) == 0.0)
    settings = {
        "method": "differential_evolution + L-BFGS-B polish",
        "maxiter": maxiter,
        "popsize": 10,
        "seed": seed,
        "n_freq": n_freq,
        "max_stroke_use": limit,
        "require_no_hits": require_no_hits,
        "duration_s": duration,
        "penalty_weight": 10.0,
        "stopped": str(res.message),
    }
    return LinearTuneResult(
        controller=controller,
        input=_linear_input(input).name,
        objective=objective,
        gains=gains_best,
        start={g.name: g.start for g in space},
        bounds={g.name: (min(g.lo, g.hi), max(g.lo, g.hi)) for g in space},
        before=p0,
        after=after,
        feasible=feasible,
        evaluations=count[0],
        failures=failures,
        elapsed_s=time.perf_counter() - t0,
        settings=settings,
        created=_today(),
        base=base,
    )
