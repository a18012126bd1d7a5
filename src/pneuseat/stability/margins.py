"""Closed-loop poles and the gain, phase and delay margins of one controller on the linearised seat
(docs/stability.md).

The loop is opened at the valve command (:func:`pneuseat.linearize.open_loop`): the plant from the command to
the measured signals, the controller back to the command, the valve-kink gain in between. Margins come from its
frequency response L(j w) on a log grid with the crossings refined by root bracketing; the closed-loop poles come
from the same matrices closed (``A - B C``, which is :func:`pneuseat.linearize` 's A).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..control import controller_code
from ..errors import InputError
from ..linearize import LoopSetup, OpenLoop, loop_of
from ..params import ParameterSet, as_params
from .poles import spectral_abscissa, split_poles

#: The gains of each controller's loop: scaling all of them by k scales the open loop L by k. Skyhook's force
#: law enters the command only through its inner pressure loop's gain. LQR and self-tuning compute their gains
#: from a design (weights, placed poles): scaling those does not scale L, so they have no entry here.
LOOP_GAINS = {
    "pid": ("pid.kp", "pid.ki", "pid.kd"),
    "pdd2": ("pdd2.k1", "pdd2.k2", "pdd2.k_level"),
    "skyhook": ("skyhook.pressure_gain",),
}

#: The levelling loop's gains on the valve command (every active controller but PID, whose levelling moves its
#: set-point and so passes through the PID's own gains): scaled with the loop's when levelling is on.
_LEVELLING_COMMAND_GAINS = ("levelling.gain_command", "levelling.gain_integral")

#: Points per decade of the log frequency grid on which the crossings are bracketed.
_POINTS_PER_DECADE = 200


def scale_gains(params, controller: str, k: float) -> ParameterSet:
    """The set with every loop gain of ``controller`` (:data:`LOOP_GAINS`, and the levelling loop's gains on the
    command when levelling is on) multiplied by ``k``: L becomes k L."""
    params = as_params(params)
    if controller not in LOOP_GAINS:
        why = (
            " (its gains come from its design: scale the loop of pneuseat.linearize.open_loop instead)"
            if controller in ("lqr", "selftuning")
            else ""
        )
        raise InputError(
            f"controller {controller!r} has no loop gains to scale{why}; choose one of: {', '.join(LOOP_GAINS)}"
        )
    names = list(LOOP_GAINS[controller])
    if params.levelling.mode == "on" and controller != "pid":
        names += _LEVELLING_COMMAND_GAINS
    return params.replace({g: k * params.get(g) for g in names}, source=f"gains x {k:g}")


@dataclass(frozen=True)
class Crossing:
    """A crossing of the open loop's Nyquist curve: ``"phase"`` (the negative real axis, L = -|L|: the factor
    1/|L| puts a closed-loop pole pair on the imaginary axis at this frequency) or ``"gain"`` (|L| = 1)."""

    kind: str
    freq_hz: float
    magnitude: float
    phase_deg: float

    @property
    def margin(self) -> float:
        """Phase crossing: the gain factor 1/|L|. Gain crossing: the phase margin 180 + arg L, deg, in (0, 360]."""
        return 1.0 / self.magnitude if self.kind == "phase" else 180.0 + self.phase_deg


@dataclass(frozen=True)
class Margins:
    """Closed-loop poles and the stability margins of one controller on the linearised seat.

    ``gain_margin``: the factor by which all the loop's gains (:data:`LOOP_GAINS`) can grow before a pole pair
    reaches the imaginary axis (at ``phase_crossover_hz``); ``math.inf`` when L never crosses the negative real axis
    beyond -1. ``gain_reduction_margin``: the factor below 1 at which the same happens as the gains shrink (None when
    they can shrink to zero). ``phase_margin_deg``: min over the gain crossovers of 180 + arg L (arg in (-180, 180],
    python-control's convention): the phase lag that brings that crossing onto -1; ``math.inf`` when |L| never
    crosses 1. ``delay_margin_s``: the smallest pure delay in the loop that does it. Margins describe a stable loop;
    ``stable`` says whether it is. A passive seat has no loop: ``applicable`` is False and the margins are None.
    """

    controller: str
    params_name: str
    kink: str
    poles: np.ndarray
    zero_poles: int
    stable: bool
    applicable: bool
    gain_margin: float | None = None
    phase_crossover_hz: float | None = None
    gain_reduction_margin: float | None = None
    reduction_crossover_hz: float | None = None
    phase_margin_deg: float | None = None
    gain_crossover_hz: float | None = None
    delay_margin_s: float | None = None
    crossings: tuple[Crossing, ...] = ()
    note: str = ""
    open_loop: OpenLoop | None = field(default=None, repr=False, compare=False)

    @property
    def spectral_abscissa(self) -> float:
        """max Re p over the poles other than the conserved zeros, 1/s (negative: stable)."""
        return spectral_abscissa(self.poles)  # the module function of poles.py

    @property
    def gain_margin_db(self) -> float | None:
        if self.gain_margin is None:
            return None
        return math.inf if math.isinf(self.gain_margin) else 20.0 * math.log10(self.gain_margin)

    @property
    def min_damping_ratio(self) -> float:
        """The smallest damping ratio -Re p/|p| among the poles (1 for a real pole)."""
        p = self.poles
        return float(np.min(-p.real / np.abs(p))) if p.size else 1.0

    def summary(self) -> str:
        """A few lines for a terminal."""
        poles = ", ".join(_fmt_pole(p) for p in self.poles if p.imag >= 0)
        head = (
            f"{self.controller} ({self.params_name}, kink {self.kink}): "
            f"{'stable' if self.stable else 'UNSTABLE'}, spectral abscissa {self.spectral_abscissa:.4g} 1/s, "
            f"min damping ratio {self.min_damping_ratio:.3f}"
        )
        lines = [head, f"  poles [1/s]: {poles}  (+{self.zero_poles} conserved-quantity zero poles left out)"]
        gm, pm, delay = self.gain_margin, self.phase_margin_deg, self.delay_margin_s
        if not self.applicable or gm is None or pm is None or delay is None:  # a loop has all three
            lines.append(f"  margins: not applicable ({self.note})")
            return "\n".join(lines)
        if math.isinf(gm):
            lines.append("  gain margin: infinite (L never crosses the negative real axis beyond -1)")
        else:
            lines.append(
                f"  gain margin: x{gm:.4g} ({self.gain_margin_db:.2f} dB) at "
                f"{self.phase_crossover_hz:.4g} Hz (phase crossover)"
            )
        if self.gain_reduction_margin is not None:
            lines.append(
                f"  gain reduction margin: x{self.gain_reduction_margin:.4g} at {self.reduction_crossover_hz:.4g} Hz"
            )
        if math.isinf(pm):
            lines.append("  phase margin: infinite (|L| never crosses 1)")
        else:
            lines.append(
                f"  phase margin: {pm:.2f} deg at {self.gain_crossover_hz:.4g} Hz "
                f"(gain crossover); delay margin {1e3 * delay:.4g} ms"
            )
        if self.note:
            lines.append(f"  note: {self.note}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """Plain data for JSON: poles as [re, im] pairs, margins as numbers (an infinite margin is written as
        null by :mod:`pneuseat.jsonio`, and named in ``infinite``), absent ones as None."""

        def num(v):
            return None if v is None else float(v)

        margins = {
            "gain_margin": self.gain_margin,
            "gain_margin_db": self.gain_margin_db,
            "phase_margin_deg": self.phase_margin_deg,
            "delay_margin_s": self.delay_margin_s,
        }

        return {
            "controller": self.controller,
            "params": self.params_name,
            "kink": self.kink,
            "stable": self.stable,
            "applicable": self.applicable,
            "spectral_abscissa": num(self.spectral_abscissa),
            "min_damping_ratio": self.min_damping_ratio,
            "poles": [[float(p.real), float(p.imag)] for p in self.poles],
            "zero_poles": self.zero_poles,
            "gain_margin": num(self.gain_margin),
            "gain_margin_db": num(self.gain_margin_db),
            "phase_crossover_hz": num(self.phase_crossover_hz),
            "gain_reduction_margin": num(self.gain_reduction_margin),
            "reduction_crossover_hz": num(self.reduction_crossover_hz),
            "phase_margin_deg": num(self.phase_margin_deg),
            "gain_crossover_hz": num(self.gain_crossover_hz),
            "delay_margin_s": num(self.delay_margin_s),
            "crossings": [
                {
                    "kind": c.kind,
                    "freq_hz": c.freq_hz,
                    "magnitude": c.magnitude,
                    "phase_deg": c.phase_deg,
                    "margin": c.margin,
                }
                for c in self.crossings
            ],
            "note": self.note,
            "infinite": [k for k, v in margins.items() if v is not None and math.isinf(v)],
        }

    def plot(self, path=None, show: bool = False):
        """Bode diagram and Nyquist curve of the open loop with the crossings marked; saved to ``path`` when given
        (returns the path), else the figure."""
        from ..plots.stability import plot_margins

        return plot_margins(self, path=path, show=show)


def _fmt_pole(p: complex) -> str:
    return f"{p.real:.4g}" if p.imag == 0 else f"{p.real:.4g}{p.imag:+.4g}j"


def _grid(ol: OpenLoop, closed: np.ndarray) -> np.ndarray:
    """Angular frequencies: a log grid two decades beyond the poles, denser about lightly damped open-loop poles."""
    ev = np.concatenate([np.linalg.eigvals(ol.A), closed])
    mags = np.abs(ev[np.abs(ev) > 1e-8 * max(1.0, np.abs(ev).max())])
    lo, hi = (mags.min() / 100.0, mags.max() * 100.0) if mags.size else (1e-3, 1e3)
    decades = math.log10(hi / lo)
    w = np.logspace(math.log10(lo), math.log10(hi), int(math.ceil(decades * _POINTS_PER_DECADE)) + 1)
    extra = [w]
    for p in np.linalg.eigvals(ol.A):
        wn = abs(p)
        if p.imag > 0 and wn > 0:
            z = -p.real / wn
            if z < 0.2:
                extra.append(wn * (1.0 + max(z, 1e-4) * np.linspace(-6.0, 6.0, 121)))
    w = np.unique(np.concatenate(extra))
    return w[w > 0]


def _crossings(ol: OpenLoop, w: np.ndarray) -> list[Crossing]:
    from scipy.optimize import brentq

    L = ol(1j * w)
    out = []

    def L1(x):
        return complex(ol(np.array([1j * x]))[0])

    def add(kind, x):
        v = L1(x)
        phase = 180.0 if kind == "phase" else float(math.degrees(np.angle(v)))  # on the negative real axis
        out.append(Crossing(kind, float(x / (2 * math.pi)), float(abs(v)), phase))

    im = L.imag
    for i in np.nonzero(np.sign(im[1:]) * np.sign(im[:-1]) < 0)[0]:
        x = brentq(lambda x: L1(x).imag, w[i], w[i + 1], xtol=1e-14 * w[i], rtol=1e-13)
        v = L1(x)
        # through the negative real axis at a finite |L| (not a jump through a pole, not the positive axis)
        if v.real < 0 and abs(v.imag) <= 1e-6 * abs(v) and abs(v) < 1e12:
            add("phase", x)
    g = np.log(np.abs(L))
    for i in np.nonzero(np.sign(g[1:]) * np.sign(g[:-1]) < 0)[0]:
        x = brentq(lambda x: math.log(abs(L1(x))), w[i], w[i + 1], xtol=1e-14 * w[i], rtol=1e-13)
        add("gain", x)
    return sorted(out, key=lambda c: (c.freq_hz, c.kind))


def stability_margins(
    params="paper", controller: str = "pid", kink: str = "zero-net-flow", rel_step: float = 1e-6
) -> Margins:
    """Closed-loop poles, gain and phase margins of ``controller`` on the linearised seat (:class:`Margins`).

    The loop is opened at the valve command (:func:`pneuseat.linearize.open_loop`, the valve-kink gain of the
    ``kink`` rule in it). A passive seat gives its poles and ``applicable=False`` (no loop, no margins).

    Examples
    --------
    >>> import pneuseat as ps
    >>> m = ps.stability_margins("paper", "pid")
    >>> m.stable, m.gain_margin  # the open loop never crosses the negative real axis beyond -1
    (True, inf)
    >>> print(f"{m.phase_margin_deg:.0f} deg at {m.gain_crossover_hz:.2f} Hz")
    73 deg at 0.17 Hz
    >>> ps.stability_margins("paper", "passive").applicable  # the valve is shut: no loop
    False
    """
    params = as_params(params)
    controller_code(controller)
    setup = LoopSetup(params, controller, kink, rel_step)
    ol = loop_of(setup, setup.linear_controller())
    poles, nzero = split_poles(ol.closed_loop())
    stable = bool(np.all(poles.real < 0))
    base = dict(
        controller=controller,
        params_name=params.name,
        kink=kink,
        poles=poles,
        zero_poles=nzero,
        stable=stable,
        open_loop=ol,
    )
    if not ol.has_loop:
        return Margins(applicable=False, note="the valve is shut: no feedback loop, no margins", **base)
    cross = _crossings(ol, _grid(ol, poles))
    ph = [c for c in cross if c.kind == "phase"]
    up = [c for c in ph if c.margin > 1.0]
    down = [c for c in ph if c.margin < 1.0]
    gm = min(up, key=lambda c: c.margin) if up else None
    gr = max(down, key=lambda c: c.margin) if down else None
    gc = [c for c in cross if c.kind == "gain"]
    pm = min(gc, key=lambda c: c.margin) if gc else None
    delay = min((math.radians(c.margin) / (2 * math.pi * c.freq_hz) for c in gc), default=math.inf)
    note = "" if stable else "the closed loop is unstable: the margins do not measure a distance to instability"
    return Margins(
        applicable=True,
        gain_margin=gm.margin if gm else math.inf,
        phase_crossover_hz=gm.freq_hz if gm else None,
        gain_reduction_margin=gr.margin if gr else None,
        reduction_crossover_hz=gr.freq_hz if gr else None,
        phase_margin_deg=pm.margin if pm else math.inf,
        gain_crossover_hz=pm.freq_hz if pm else None,
        delay_margin_s=delay,
        crossings=tuple(cross),
        note=note,
        **base,
    )
