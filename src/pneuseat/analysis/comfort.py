"""Whole-body vibration by ISO 2631-1: weighted r.m.s., running r.m.s. and MTVV, VDV, crest factor, the comfort
reactions for an a_w and the daily exposure A(8); on one array or streamed chunk by chunk.

With ``a_w(t)`` the frequency-weighted acceleration (:mod:`pneuseat.analysis.weighting`) over a duration T
(ISO 2631-1:1997 clause 6):

* weighted r.m.s.     ``a_w = [1/T  int a_w(t)^2 dt]^(1/2)``                               (6.1, eq. 1)
* running r.m.s.      ``a_w(t0) = [1/tau  int_{t0-tau}^{t0} a_w(t)^2 dt]^(1/2)``, tau = 1 s  (6.3.1, eq. 2, "linear",
  the default) or ``[1/tau  int_{-inf}^{t0} a_w(t)^2 exp((t - t0)/tau) dt]^(1/2)``       (eq. 3, "exponential")
* MTVV                ``max over t0 of a_w(t0)``                                           (6.3.1, eq. 4)
* VDV                 ``[int a_w(t)^4 dt]^(1/4)``, m/s^1.75                                (6.3.2, eq. 5)
* crest factor        ``max |a_w(t)| / a_w``                                               (6.2.1)
* daily exposure      ``A(8) = a_w (T_day / 8 h)^(1/2)``          (Directive 2002/44/EC Annex B; ISO 2631-1 Annex B)

Sampled at fs, the integrals are sums times 1/fs. The linear running r.m.s. averages the last round(tau fs)
samples (samples before the start count as zero); the exponential one is ``m_n = alpha m_(n-1) + (1 - alpha) a_n^2``
with ``alpha = exp(-1/(tau fs))``. ``a_rms`` is the r.m.s. of the unweighted acceleration.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .iir import one_pole
from .weighting import apply_weighting, check_sample_rate, get_weighting, rest_state

#: Integration time of the running r.m.s. (ISO 2631-1 6.3.1 recommends 1 s), s.
TAU = 1.0

#: Running r.m.s. methods: ISO 2631-1 eq. 2 (linear integration) and eq. 3 (exponential).
RUNNING_METHODS = ("linear", "exponential")

#: Reference duration of the daily exposure A(8), h.
T0_HOURS = 8.0

#: ISO 2631-1:1997 Annex C.2.3, likely reactions to an overall a_w in public transport, m/s^2: (label, lower,
#: upper). The bands overlap. None: "less than" the upper value (first) or "greater than" the lower (last); the
#: middle bands are closed ("0,315 m/s^2 to 0,63 m/s^2").
COMFORT_CATEGORIES = (
    ("not uncomfortable", None, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, None),
)


def comfort_reaction(a_w: float) -> list[str]:
    """Every ISO 2631-1 Annex C comfort reaction whose band holds ``a_w`` (m/s^2), mildest first; e.g. 0.6 ->
    ["a little uncomfortable", "fairly uncomfortable"].

    Examples
    --------
    >>> import pneuseat as ps
    >>> ps.comfort_reaction(0.6)  # Annex C's bands overlap: 0.315-0.63 and 0.5-1 m/s^2 both hold 0.6
    ['a little uncomfortable', 'fairly uncomfortable']
    >>> ps.comfort_reaction(0.2)  # below 0.315 m/s^2
    ['not uncomfortable']
    """
    if not (isinstance(a_w, (int, float, np.floating, np.integer)) and math.isfinite(a_w) and a_w >= 0):
        raise InputError(f"a_w = {a_w!r} must be a finite, non-negative acceleration in m/s^2")
    out = []
    for label, lo, hi in COMFORT_CATEGORIES:
        if lo is None:
            inside = hi is not None and a_w < hi
        elif hi is None:
            inside = a_w > lo
        else:
            inside = lo <= a_w <= hi
        if inside:
            out.append(label)
    return out


def daily_exposure(a_w: float, exposure_hours: float) -> float:
    """A(8) = a_w sqrt(T / 8 h), m/s^2: the 8-hour energy-equivalent of ``a_w`` felt ``exposure_hours`` a day.

    Examples
    --------
    >>> import pneuseat as ps
    >>> ps.daily_exposure(0.5, 2.0)  # m/s^2: 0.5 sqrt(2 h / 8 h) = 0.5 / 2
    0.25
    """
    for name, v, hi in (("a_w", a_w, math.inf), ("exposure_hours", exposure_hours, 24.0)):
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and 0 <= v <= hi):
            raise InputError(f"{name} = {v!r} must be a number within [0, {hi:g}]")
    return float(a_w) * math.sqrt(exposure_hours / T0_HOURS)


def _signal(a, what: str = "acceleration") -> np.ndarray:
    x = np.asarray(a, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise InputError(f"the {what} must be a non-empty one-dimensional array, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InputError(f"the {what} holds NaN or infinite values")
    return x


def _check_running(tau, method):
    if not (isinstance(tau, (int, float)) and math.isfinite(tau) and tau > 0):
        raise InputError(f"tau = {tau!r} must be a positive integration time in seconds")
    if method not in RUNNING_METHODS:
        raise InputError(f"unknown running r.m.s. method {method!r}; valid: {', '.join(RUNNING_METHODS)}")


class _RunningMeanSquare:
    """The running mean square of a stream of squared samples, state carried from call to call."""

    def __init__(self, fs: float, tau: float, method: str):
        self.method = method
        if method == "linear":
            self.n = max(1, int(round(tau * fs)))
            self.tail = np.zeros(self.n)  # the last n squared samples (zeros before the start)
        else:
            self.alpha = math.exp(-1.0 / (tau * fs))
            self.zi = np.zeros(1)

    def update(self, a2: np.ndarray) -> np.ndarray:
        if self.method == "linear":
            both = np.concatenate([self.tail, a2])
            c = np.concatenate([[0.0], np.cumsum(both)])
            n = self.n
            ms = (c[n + 1 :] - c[1 : a2.size + 1]) / n
            self.tail = both[-n:]
            return np.maximum(ms, 0.0)
        ms, self.zi = one_pole(self.alpha, a2, self.zi)
        return ms


def running_rms(a_w, fs: float, tau: float = TAU, method: str = "linear") -> np.ndarray:
    """The running r.m.s. of the (weighted) signal ``a_w`` at every sample (ISO 2631-1 eq. 2 or 3), m/s^2."""
    x = _signal(a_w)
    fs = check_sample_rate(fs)
    _check_running(tau, method)
    return np.sqrt(_RunningMeanSquare(fs, tau, method).update(x * x))


def mtvv(a_w, fs: float, tau: float = TAU, method: str = "linear") -> float:
    """Maximum transient vibration value: the largest running r.m.s. of ``a_w`` (ISO 2631-1 eq. 4), m/s^2."""
    return float(running_rms(a_w, fs, tau, method).max())


def rms(a) -> float:
    """Root mean square of the samples ``a`` (of a_w: ISO 2631-1 eq. 1)."""
    x = _signal(a)
    return math.sqrt(float(np.dot(x, x)) / x.size)


def vdv(a_w, fs: float) -> float:
    """Vibration dose value (integral a_w^4 dt)^(1/4) of ``a_w`` sampled at ``fs`` Hz (ISO 2631-1 eq. 5), m/s^1.75."""
    x = _signal(a_w)
    if not (isinstance(fs, (int, float)) and math.isfinite(fs) and fs > 0):
        raise InputError(f"sample rate fs = {fs!r} must be a positive number of Hz")
    return (float(np.sum(x**4)) / fs) ** 0.25


def crest_factor(a_w) -> float | None:
    """Peak |a_w| over the r.m.s. of ``a_w`` (ISO 2631-1 6.2.1); None for a signal that is zero throughout."""
    x = _signal(a_w)
    r = rms(x)
    return float(np.abs(x).max()) / r if r > 0 else None


#: The longest dot product handed to BLAS in one call: OpenBLAS threads a dot product above 10,000 elements, and a
#: threaded one waits for a worker thread (milliseconds when the other cores are busy, as they are when runs go in
#: parallel) and rounds by the number of threads; a streamed run's first chunk has 10,001 samples.
_DOT_BLOCK = 10_000


def _dot(x: np.ndarray) -> float:
    """x . x, in single-threaded BLAS calls of at most :data:`_DOT_BLOCK` elements (the same sum on any machine)."""
    if x.size <= _DOT_BLOCK:
        return float(np.dot(x, x))
    return float(sum(float(np.dot(x[i : i + _DOT_BLOCK], x[i : i + _DOT_BLOCK])) for i in range(0, x.size, _DOT_BLOCK)))


class _Channel:
    """One acceleration signal's accumulated metrics: weighting filter, sums, peak, running r.m.s., all carried
    across chunks."""

    def __init__(self, weighting: str, fs: float, tau: float, method: str):
        self.weighting, self.fs = weighting, fs
        self.zi = rest_state(weighting, fs)
        self.running = _RunningMeanSquare(fs, tau, method)
        self.n = 0
        self.sum_a2 = self.sum_w2 = self.sum_w4 = 0.0
        self.peak = self.max_ms = 0.0

    def update(self, a: np.ndarray):
        if a.size == 0:
            return
        aw, self.zi = apply_weighting(a, self.fs, self.weighting, self.zi)
        w2 = aw * aw
        self.n += a.size
        self.sum_a2 += _dot(a)
        self.sum_w2 += float(np.sum(w2))
        self.sum_w4 += _dot(w2)
        self.peak = max(self.peak, float(np.abs(aw).max()))
        self.max_ms = max(self.max_ms, float(self.running.update(w2).max()))

    def result(self) -> dict:
        if self.n == 0:
            return {}
        a_w = math.sqrt(self.sum_w2 / self.n)
        return {
            "a_w": a_w,
            "a_rms": math.sqrt(self.sum_a2 / self.n),
            "vdv": (self.sum_w4 / self.fs) ** 0.25,
            "mtvv": math.sqrt(self.max_ms),
            "crest": self.peak / a_w if a_w > 0 else None,
        }


def comfort_metrics(acc, fs: float, weighting: str = "Wk", tau: float = TAU, running: str = "linear") -> dict:
    """ISO 2631-1 metrics of the acceleration ``acc`` (m/s^2, sampled at ``fs`` Hz >= 250):
    ``{a_w, a_rms, vdv, mtvv, crest}`` (a_rms unweighted, the others of the ``weighting``-weighted signal; MTVV from
    the running r.m.s. ``running`` with integration time ``tau``).

    Examples
    --------
    A 1 m/s^2 sine at 6.31 Hz (the centre of the 6.3 Hz third-octave band) for 10 s, sampled at 1 kHz:

    >>> import numpy as np
    >>> import pneuseat as ps
    >>> fs = 1000.0  # Hz
    >>> t = np.arange(0.0, 10.0, 1 / fs)
    >>> m = ps.comfort_metrics(np.sin(2 * np.pi * 10**0.8 * t), fs)
    >>> print(f"a_rms {m['a_rms']:.3f} m/s^2")  # a sine's r.m.s.: amplitude / sqrt(2)
    a_rms 0.707 m/s^2
    >>> print(f"a_w / a_rms {m['a_w'] / m['a_rms']:.2f}")  # Wk's factor at 6.3 Hz: 1.054 (ISO 2631-1 Table 3)
    a_w / a_rms 1.05
    """
    x = _signal(acc)
    get_weighting(weighting)
    fs = check_sample_rate(fs)
    _check_running(tau, running)
    ch = _Channel(weighting, fs, tau, running)
    ch.update(x)
    return ch.result()


class ComfortMetrics:
    """A consumer of :func:`pneuseat.simulate_streamed`: the ISO 2631-1 metrics of the seat (operator, ``q_acc``)
    and of the floor (``z_acc``), accumulated chunk by chunk.

    The weighting filters' states and the running r.m.s. are carried across chunks, so a chunked run gives the
    numbers :func:`comfort_metrics` gives on the whole signal. The sample rate is read from the chunks' time axis
    (at least 250 Hz; the chunks must be contiguous and uniformly sampled). ``sides``: the channels computed
    (``("seat",)`` when the floor's figures are known from an earlier run: they do not depend on the seat).
    """

    def __init__(
        self, weighting: str = "Wk", tau: float = TAU, running: str = "linear", sides: tuple = ("seat", "floor")
    ):
        get_weighting(weighting)
        _check_running(tau, running)
        if not sides or set(sides) - {"seat", "floor"}:
            raise InputError(f"ComfortMetrics: sides = {sides!r} must name 'seat' and/or 'floor'")
        self.weighting, self.tau, self.running = weighting, float(tau), running
        self.sides = tuple(sides)
        self.fs: float | None = None
        self._channels: dict[str, _Channel] = {}
        self._pending: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._t_last: float | None = None

    def update(self, chunk):
        """Carry the weighting filters and the running figures over one chunk of a streamed run."""
        t = np.asarray(chunk.t, dtype=float)
        if t.size == 0:
            return
        z = _signal(chunk["z_acc"], "floor acceleration") if "floor" in self.sides else None
        parts = [(t, _signal(chunk["q_acc"], "seat acceleration"), z)]
        if self.fs is None:
            self._pending += parts
            ts = np.concatenate([p[0] for p in self._pending])
            if ts.size < 2:
                return
            self.fs = check_sample_rate(float(f"{1.0 / (ts[1] - ts[0]):.9g}"))
            self._channels = {side: _Channel(self.weighting, self.fs, self.tau, self.running) for side in self.sides}
            parts, self._pending = self._pending, []
        for tt, q, z in parts:
            self._check_times(tt)
            for side, a in (("seat", q), ("floor", z)):
                ch = self._channels.get(side)
                if ch is not None:
                    ch.update(a)

    def _check_times(self, t: np.ndarray):
        assert self.fs is not None  # set by the first chunk
        dt = 1.0 / self.fs
        steps = np.diff(t) if self._t_last is None else np.diff(np.concatenate([[self._t_last], t]))
        if steps.size and np.max(np.abs(steps - dt)) > 1e-6 * dt:
            raise InputError(
                f"ComfortMetrics needs contiguous chunks sampled every {dt:.6g} s; got a step of "
                f"{steps[np.argmax(np.abs(steps - dt))]:.6g} s near t = {t[0]:.6g} s"
            )
        self._t_last = float(t[-1])

    def result(self) -> dict:
        """``{"seat": {a_w, a_rms, vdv, mtvv, crest}, "floor": {...}}`` (m/s^2, VDV in m/s^1.75); empty dicts before
        any chunk."""
        return {side: (self._channels[side].result() if side in self._channels else {}) for side in ("seat", "floor")}
