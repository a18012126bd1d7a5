"""Floor excitations: what the cab floor does, as objects the kernel reads through a flat record.

* :class:`Sine` — a sine of given frequency and acceleration or displacement amplitude, with a smooth ramp-in;
* :class:`Tabulated` — a floor acceleration sampled on a time grid (measured data, synthesised random input);
* :class:`FloorFunction` — any Python function of time a(t), sampled onto a fine grid for the compiled kernel.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..layout import EXC_NONE, EXC_SINE, EXC_SPLINE, EXC_TABLE
from .floor import natural_spline_solve


@dataclass(frozen=True)
class Rest:
    """No floor motion: the seat should stay at its static equilibrium."""

    def describe(self) -> str:
        """A one-line description of the floor, for reports and summaries."""
        return "floor at rest"

    def record(self, duration: float, params) -> tuple[dict, np.ndarray]:
        """The kernel's description of the floor over ``duration`` s: its code, constants and table (or none)."""
        return {"kind": EXC_NONE, "Z": 0.0, "w": 0.0, "ramp": 0.0}, np.zeros(0)


@dataclass(frozen=True)
class Sine:
    """Sine floor motion z = Z sin(2 pi f t), ramped in smoothly over ``ramp_time`` seconds.

    Give ``accel_amp`` (m/s^2) or ``disp_amp`` (m), not both; with neither, the parameter set's
    ``excitation.accel_amp`` is used. ``ramp_time`` defaults to the set's ``excitation.ramp_time``.

    Examples
    --------
    >>> import pneuseat as ps
    >>> sine = ps.Sine(freq_hz=2.0, accel_amp=1.0)
    >>> print(f"{sine.displacement_amplitude() * 1e3:.3f} mm")  # Z = a / (2 pi f)^2 = 1 / (4 pi)^2 m
    6.333 mm
    >>> print(f"{ps.Sine(freq_hz=2.0, disp_amp=0.01).acceleration_amplitude():.4f} m/s^2")  # Z (2 pi f)^2 = 0.16 pi^2
    1.5791 m/s^2
    """

    freq_hz: float
    accel_amp: float | None = None
    disp_amp: float | None = None
    ramp_time: float | None = None

    def __post_init__(self):
        if not (isinstance(self.freq_hz, (int, float)) and math.isfinite(self.freq_hz) and self.freq_hz > 0):
            raise InputError(f"Sine: freq_hz = {self.freq_hz!r} must be a positive number of Hz")
        if self.accel_amp is not None and self.disp_amp is not None:
            raise InputError("Sine: give accel_amp (m/s^2) or disp_amp (m), not both")
        for name in ("accel_amp", "disp_amp"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise InputError(f"Sine: {name} = {v!r} must be a positive number")
        if self.ramp_time is not None and not (math.isfinite(self.ramp_time) and self.ramp_time >= 0):
            raise InputError(f"Sine: ramp_time = {self.ramp_time!r} must be >= 0 s")

    @property
    def omega(self) -> float:
        """Angular frequency 2 pi f, rad/s."""
        return 2.0 * math.pi * self.freq_hz

    def displacement_amplitude(self, params=None) -> float:
        """Floor displacement amplitude Z, m: ``disp_amp``, or the acceleration amplitude over omega^2."""
        if self.disp_amp is not None:
            return float(self.disp_amp)
        a = self.accel_amp if self.accel_amp is not None else params.excitation.accel_amp
        return float(a) / self.omega**2

    def acceleration_amplitude(self, params=None) -> float:
        """Floor acceleration amplitude Z omega^2, m/s^2."""
        return self.displacement_amplitude(params) * self.omega**2

    def describe(self) -> str:
        """A one-line description of the floor, for reports and summaries."""
        amp = (
            f"{self.disp_amp * 1e3:g} mm"
            if self.disp_amp is not None
            else f"{self.accel_amp:g} m/s^2"
            if self.accel_amp is not None
            else "default amplitude"
        )
        return f"sine {self.freq_hz:g} Hz, {amp}"

    def record(self, duration: float, params) -> tuple[dict, np.ndarray]:
        """The kernel's description of the floor over ``duration`` s: its code, constants and table (or none)."""
        ramp = self.ramp_time if self.ramp_time is not None else params.excitation.ramp_time
        return {
            "kind": EXC_SINE,
            "Z": self.displacement_amplitude(params),
            "w": self.omega,
            "ramp": float(ramp),
        }, np.zeros(0)


@dataclass(frozen=True, eq=False)
class Tabulated:
    """Floor acceleration a(t) given at the times t (s, increasing), linear or cubic between the points.

    ``interpolation="linear"`` joins the samples by straight lines (exactly what was measured, but a kink at every
    sample makes the adaptive integrator step sample by sample); ``"cubic"`` uses a natural cubic spline, smooth
    in time, for band-limited signals sampled well above their content (synthesised random floors).
    A non-uniform grid is resampled onto a uniform one at its smallest spacing. Velocity and displacement are the
    exact integrals of the interpolated acceleration, starting from rest. Given as ``command=`` to a run of
    controller ``command``, the table holds the valve command in V instead (linear; docs/controllers.md).

    Examples
    --------
    >>> import numpy as np
    >>> import pneuseat as ps
    >>> t = np.arange(0.0, 4.0, 0.005)  # s, 200 samples a second
    >>> floor = ps.Tabulated(t, 0.5 * np.sin(2 * np.pi * 1.5 * t), name="1.5 Hz")  # m/s^2
    >>> floor.describe()
    '1.5 Hz: 800 samples at 200 Hz'
    >>> res = ps.simulate("paper", "passive", floor, duration=3.0)
    >>> print(f"{np.abs(res['z_acc']).max():.2f} m/s^2")  # the table's amplitude, linear between samples
    0.50 m/s^2
    """

    t: np.ndarray
    acc: np.ndarray
    name: str = "table"
    interpolation: str = "linear"

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float)
        a = np.asarray(self.acc, dtype=float)
        if t.ndim != 1 or a.shape != t.shape or t.size < 2:
            raise InputError(
                f"Tabulated: t and acc must be 1-D arrays of equal length >= 2; got shapes {t.shape} and {a.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(a))):
            bad = int(np.flatnonzero(~(np.isfinite(t) & np.isfinite(a)))[0])
            raise InputError(f"Tabulated: non-finite value at index {bad} (t = {t[bad]!r}, acc = {a[bad]!r})")
        dt = np.diff(t)
        if np.any(dt <= 0):
            bad = int(np.flatnonzero(dt <= 0)[0]) + 1
            raise InputError(
                f"Tabulated: time must increase strictly; t[{bad}] = {t[bad]!r} <= t[{bad - 1}] = {t[bad - 1]!r}"
            )
        if self.interpolation not in ("linear", "cubic"):
            raise InputError(f"Tabulated: interpolation = {self.interpolation!r}; choose 'linear' or 'cubic'")
        h = float(dt.min())
        if dt.max() - h > 1e-9 * max(1.0, abs(t[-1])):
            n = int(math.floor((t[-1] - t[0]) / h + 1e-9)) + 1
            tu = t[0] + h * np.arange(n)
            a = np.interp(tu, t, a)
            t = tu
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "acc", a)

    @property
    def dt(self) -> float:
        """Sampling interval of the table, s."""
        return float(self.t[1] - self.t[0])

    def describe(self) -> str:
        """A one-line description of the floor, for reports and summaries."""
        return f"{self.name}: {self.t.size} samples at {1 / self.dt:g} Hz"

    def record(self, duration: float, params) -> tuple[dict, np.ndarray]:
        """The kernel's description of the floor over ``duration`` s: its code, constants and table (or none)."""
        if self.interpolation == "cubic":
            return self._cubic_record()
        a = self.acc
        h = self.dt
        v = np.concatenate([[0.0], np.cumsum(0.5 * h * (a[1:] + a[:-1]))])
        z = np.zeros_like(a)
        z[1:] = np.cumsum(h * v[:-1] + h * h * (2.0 * a[:-1] + a[1:]) / 6.0)
        return {
            "kind": EXC_TABLE,
            "Z": 0.0,
            "w": 0.0,
            "ramp": 0.0,
            "t0": float(self.t[0]),
            "dt": h,
            "n": a.size,
        }, np.concatenate([a, v, z])

    def _cubic_record(self) -> tuple[dict, np.ndarray]:
        return {
            "kind": EXC_SPLINE,
            "Z": 0.0,
            "w": 0.0,
            "ramp": 0.0,
            "t0": float(self.t[0]),
            "dt": self.dt,
            "n": self.acc.size,
        }, self._spline()

    def _spline(self) -> np.ndarray:
        """The spline's table, made once per floor (a tuning runs one floor hundreds of times); read-only."""
        table = self.__dict__.get("_spline_cache")
        if table is None:
            table = _spline_table(self.acc, self.dt)
            table.flags.writeable = False
            object.__setattr__(self, "_spline_cache", table)
        return table


def natural_spline_curvatures(a: np.ndarray, h: float) -> np.ndarray:
    """The second derivatives M_i at the knots of the natural cubic spline through ``a`` on a uniform grid of step
    ``h`` (M_0 = M_(n-1) = 0): the tridiagonal system M_(i-1) + 4 M_i + M_(i+1) = 6 (a_(i+1) - 2 a_i + a_(i-1)) / h^2,
    diagonally dominant, solved by elimination in O(n). tests/unit/test_excitation.py compares it with
    scipy.interpolate.CubicSpline, which a run does not import (docs/design.md, "Dependencies")."""
    a = np.ascontiguousarray(a, dtype=float)
    m = np.zeros(a.size)
    if a.size:
        natural_spline_solve(a, float(h), m, np.empty(a.size))
    return m


def _spline_table(a: np.ndarray, h: float) -> np.ndarray:
    """Natural cubic spline of a on a uniform grid: (a, second derivatives M, velocity, displacement at knots)."""
    m = natural_spline_curvatures(a, h)
    b = (a[1:] - a[:-1]) / h - h * (2.0 * m[:-1] + m[1:]) / 6.0
    c3 = (m[1:] - m[:-1]) / (6.0 * h)
    dv = h * (a[:-1] + h * (0.5 * b + h * (m[:-1] / 6.0 + h * c3 / 4.0)))
    v = np.concatenate([[0.0], np.cumsum(dv)])
    dz = h * (v[:-1] + h * (0.5 * a[:-1] + h * (b / 6.0 + h * (m[:-1] / 24.0 + h * c3 / 20.0))))
    z = np.concatenate([[0.0], np.cumsum(dz)])
    return np.concatenate([a, m, v, z])


@dataclass(frozen=True, eq=False)
class FloorFunction:
    """Any floor acceleration a(t) as a Python function of time (m/s^2), sampled every ``dt`` seconds."""

    func: Callable[[float], float]
    dt: float = 1e-3
    name: str = "function"

    def __post_init__(self):
        if not callable(self.func):
            raise InputError(f"FloorFunction: func = {self.func!r} must be callable as func(t) -> m/s^2")
        if not (math.isfinite(self.dt) and 0 < self.dt <= 0.05):
            raise InputError(f"FloorFunction: dt = {self.dt!r} must be in (0, 0.05] s")

    def describe(self) -> str:
        """A one-line description of the floor, for reports and summaries."""
        return f"{self.name} sampled at {1 / self.dt:g} Hz"

    def record(self, duration: float, params) -> tuple[dict, np.ndarray]:
        """The kernel's description of the floor over ``duration`` s: its code, constants and table (or none)."""
        n = int(math.ceil(duration / self.dt)) + 2
        t = self.dt * np.arange(n)
        try:
            a = np.asarray(np.vectorize(self.func, otypes=[float])(t), dtype=float)
        except Exception as e:  # a user function's own error, reported with its time
            raise InputError(f"FloorFunction: func(t) failed: {e}") from None
        return Tabulated(t, a, self.name).record(duration, params)


def random_floor(
    duration: float,
    seed: int = 0,
    f_min: float = 0.5,
    f_max: float = 18.0,
    rms: float = 1.0,
    psd: Callable[[np.ndarray], np.ndarray] | None = None,
    ramp_time: float = 1.0,
    rate: float | None = None,
) -> Tabulated:
    """A random floor acceleration (m/s^2): random phases on a spectrum between f_min and f_max, reproducible by
    ``seed``, scaled to ``rms`` over the run. The spectrum is flat (band-limited white) unless ``psd(f)`` gives its
    shape. Smoothly ramped in over ``ramp_time``; sampled at ``rate`` (default 8 f_max) and joined by a cubic spline.

    Examples
    --------
    >>> import numpy as np
    >>> import pneuseat as ps
    >>> floor = ps.random_floor(10.0, seed=1, f_min=1.0, f_max=10.0, rms=0.8)
    >>> floor.dt, floor.interpolation  # s: sampled at 8 f_max = 80 Hz
    (0.0125, 'cubic')
    >>> print(f"{np.sqrt(np.mean(floor.acc**2)):.3f} m/s^2")  # r.m.s. over the run, as asked
    0.800 m/s^2
    """
    for name, v in (("duration", duration), ("f_min", f_min), ("f_max", f_max), ("rms", rms)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(f"random_floor: {name} = {v!r} must be a positive number")
    if f_min >= f_max:
        raise InputError(f"random_floor: f_min = {f_min:g} Hz must be below f_max = {f_max:g} Hz")
    rate = float(rate or max(8.0 * f_max, 50.0))
    if rate < 2.5 * f_max:
        raise InputError(f"random_floor: rate = {rate:g} Hz must be at least 2.5 f_max = {2.5 * f_max:g} Hz")
    n = int(math.ceil(duration * rate)) + 1
    rng = np.random.default_rng(seed)
    f = np.fft.rfftfreq(n, 1.0 / rate)
    band = (f >= f_min) & (f <= f_max)
    amp = np.zeros_like(f)
    shape = np.ones(band.sum()) if psd is None else np.asarray(psd(f[band]), dtype=float)
    amp[band] = np.sqrt(np.maximum(shape, 0.0))
    spec = amp * np.exp(2j * np.pi * rng.random(f.size))
    a = np.fft.irfft(spec, n)
    t = np.arange(n) / rate
    from .floor import ramp as _ramp

    r = np.array([_ramp(ti, ramp_time)[0] for ti in t[: int(ramp_time * rate) + 2]])
    a[: r.size] *= r
    scale = rms / max(float(np.sqrt(np.mean(a**2))), 1e-300)
    return Tabulated(
        t, a * scale, name=f"random {f_min:g}-{f_max:g} Hz, {rms:g} m/s^2 rms, seed {seed}", interpolation="cubic"
    )


def as_excitation(exc):
    """Accept an excitation object, ``None`` (floor at rest) or a plain function of time."""
    if exc is None:
        return Rest()
    if isinstance(exc, (Rest, Sine, Tabulated, FloorFunction)):
        return exc
    if callable(exc):
        return FloorFunction(exc)
    raise InputError(f"excitation {exc!r} is not one of Sine, Tabulated, FloorFunction, a function of time, or None")


__all__ = ["Rest", "Sine", "Tabulated", "FloorFunction", "as_excitation", "random_floor"]
