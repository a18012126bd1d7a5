"""Input spectral classes of the seat-test standards, and floor accelerations synthesised to match them.

A class is the target power spectral density (PSD) of the vertical acceleration at the seat base in a laboratory
seat test, and the unweighted r.m.s. acceleration in the standard's band:

* ISO 7096:2000 (earth-moving machinery) EM1-EM9;
* EN 13490:2001 (industrial trucks) IT1-IT4;
* ISO 5007:2003 (agricultural wheeled tractors) AG1-AG3.

Every class's PSD is white noise through a Butterworth band-pass, a high-pass of order n_h at f_h and a low-pass of
order n_l at f_l, scaled by G:

    G(f) = G * |H_hp(f)|^2 * |H_lp(f)|^2,   |H_hp|^2 = (f/f_h)^(2 n_h) / (1 + (f/f_h)^(2 n_h)),
                                            |H_lp|^2 = 1 / (1 + (f/f_l)^(2 n_l))     [(m/s^2)^2/Hz]

The numbers (f_h, n_h, f_l, n_l, G, the r.m.s. and its band) are those of the HVLab Human Response to Vibration
toolbox for MATLAB (Human Factors Research Unit, ISVR, University of Southampton; functions ``hvtestspectrum`` issue
1.1, 2009, and ``hvtestsignal`` issue 2.1, 2010, by C. Lewis), which implements the three standards; the standards'
own text is not public and was not seen. docs/inputs.md lists them with what could and could not be checked.

:func:`class_floor` synthesises a floor acceleration whose spectrum *is* the class's PSD (random phases, amplitudes
from the PSD: its integral over the band is matched, not an r.m.s. imposed afterwards).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import Tabulated

# band edges of the r.m.s. in the standards: the lower edge of the 1 Hz one-third octave and the upper edges of the
# 10 Hz and 16 Hz one-third octaves (10^(-0.05), 10^(1.05), 10^(1.25) Hz, rounded as the standards write them)
BAND_LOW = 0.89
BAND_HIGH_10 = 11.22
BAND_HIGH_16 = 17.78

HVLAB = (
    "HVLab HRV toolbox (ISVR, Univ. of Southampton): hvtestspectrum.m issue 1.1 (2009) for the filters and G, "
    "hvtestsignal.m issue 2.1 (2010) for the r.m.s. and its band"
)


@dataclass(frozen=True)
class ButterworthPSD:
    """G(f) = gain |H_hp(f)|^2 |H_lp(f)|^2 with Butterworth magnitudes; callable on an array of Hz."""

    gain: float  # (m/s^2)^2/Hz, G
    f_hp: float  # Hz, high-pass cut-off
    n_hp: int  # high-pass order
    f_lp: float  # Hz, low-pass cut-off
    n_lp: int  # low-pass order

    def __call__(self, f) -> np.ndarray:
        f = np.abs(np.asarray(f, dtype=float))
        xh = (f / self.f_hp) ** (2 * self.n_hp)
        xl = (f / self.f_lp) ** (2 * self.n_lp)
        return self.gain * xh / (1.0 + xh) / (1.0 + xl)

    def describe(self) -> str:
        return (
            f"{self.gain:g} (m/s^2)^2/Hz x Butterworth high-pass order {self.n_hp} at {self.f_hp:g} Hz x "
            f"low-pass order {self.n_lp} at {self.f_lp:g} Hz"
        )


@dataclass(frozen=True)
class InputClass:
    """One input spectral class: ``psd(f)`` in (m/s^2)^2/Hz, the band [f_min, f_max] Hz in which the standard gives
    ``target_rms`` (m/s^2, unweighted), the machines it stands for and the source of its numbers."""

    name: str
    psd: Callable[[np.ndarray], np.ndarray]
    f_min: float
    f_max: float
    target_rms: float | None
    machines: str
    source: str
    note: str = ""
    standard: str = ""

    def band_rms(self, f_min: float | None = None, f_max: float | None = None) -> float:
        """sqrt of the PSD's integral over [f_min, f_max] (default the class's band), m/s^2."""
        from scipy.integrate import quad

        lo, hi = (self.f_min if f_min is None else f_min), (self.f_max if f_max is None else f_max)
        return math.sqrt(quad(lambda x: float(self.psd(x)), lo, hi, limit=400, points=_peaks(self.psd, lo, hi))[0])

    @property
    def peak_hz(self) -> float:
        f = np.linspace(self.f_min, self.f_max, 20001)
        return float(f[np.argmax(self.psd(f))])


def _peaks(psd, lo, hi):
    f = np.linspace(lo, hi, 2001)
    return [float(f[np.argmax(psd(f))])]


_EM = "ISO 7096:2000 (earth-moving machinery)"
_IT = "EN 13490:2001 (industrial trucks)"
_AG = "ISO 5007:2003 (agricultural wheeled tractors)"
#: How the machine group of each EM class was assigned (said once wherever the groups are listed).
UNVERIFIED_GROUPS = (
    "machine groups of ISO 7096 sec 1.3, assigned to the classes in the order the standard lists them; "
    "the assignment was not verified against the standard's table"
)

# name: (standard, G, f_hp, n_hp, f_lp, n_lp, r.m.s., upper band edge, machines)       source: HVLAB (see above)
_TABLE = {
    "EM1": (_EM, 2.82, 1.5, 4, 2.5, 4, 1.71, BAND_HIGH_10, "rigid-frame dumpers > 4 500 kg, articulated-frame dumpers"),
    "EM2": (_EM, 2.72, 1.5, 4, 3.0, 4, 2.05, BAND_HIGH_10, "scrapers without axle or frame suspension"),
    "EM3": (_EM, 1.93, 1.5, 4, 3.0, 4, 1.73, BAND_HIGH_10, "wheeled loaders > 4 500 kg"),
    "EM4": (_EM, 0.60, 1.5, 4, 3.0, 4, 0.96, BAND_HIGH_10, "graders"),
    "EM5": (_EM, 1.11, 1.5, 4, 3.5, 1, 1.94, BAND_HIGH_16, "wheeled dozers, soil compactors, backhoe loaders"),
    "EM6": (_EM, 0.79, 6.5, 2, 9.0, 2, 1.65, BAND_HIGH_16, "crawler loaders, crawler-dozers <= 50 000 kg"),
    "EM7": (_EM, 9.25, 3.0, 8, 3.5, 8, 2.36, BAND_HIGH_10, "compact dumpers <= 4 500 kg"),
    "EM8": (_EM, 1.45, 3.0, 4, 3.0, 2, 1.05, BAND_HIGH_16, "compact loaders <= 4 500 kg"),
    "EM9": (_EM, 2.10, 3.5, 4, 4.0, 2, 1.63, BAND_HIGH_16, "skid-steer loaders <= 4 500 kg"),
    "IT1": (
        _IT,
        1.66,
        4.5,
        4,
        5.0,
        2,
        1.58,
        BAND_HIGH_16,
        "industrial trucks (the truck group of each IT class was not sourced)",
    ),
    "IT2": (_IT, 1.45, 3.0, 4, 3.0, 2, 1.05, BAND_HIGH_16, "industrial trucks (group not sourced); same PSD as EM8"),
    "IT3": (_IT, 0.60, 1.5, 4, 3.0, 4, 0.96, BAND_HIGH_10, "industrial trucks (group not sourced); same PSD as EM4"),
    "IT4": (_IT, 1.64, 1.5, 4, 3.0, 4, 1.59, BAND_HIGH_16, "industrial trucks (group not sourced)"),
    "AG1": (
        _AG,
        9.25,
        3.0,
        8,
        3.5,
        8,
        2.26,
        BAND_HIGH_10,
        "agricultural wheeled tractors, lightest mass class (mass limits not sourced)",
    ),
    "AG2": (
        _AG,
        7.22,
        2.1,
        8,
        2.6,
        8,
        1.94,
        BAND_HIGH_10,
        "agricultural wheeled tractors, middle mass class (mass limits not sourced)",
    ),
    "AG3": (
        _AG,
        5.85,
        1.95,
        8,
        2.45,
        8,
        1.74,
        BAND_HIGH_10,
        "agricultural wheeled tractors, heaviest mass class (mass limits not sourced)",
    ),
}

_NOTES = {
    "EM7": (
        "the PSD's integral over 0.89-11.22 Hz gives 2.26 m/s^2, 4.5 % below the 2.36 m/s^2 r.m.s. of the "
        "source; the source's EM7 filters and G equal those of AG1 (whose 2.26 m/s^2 they match), so one of "
        "EM7's numbers there is likely a copy slip. Without the standard's text it cannot be resolved: the "
        "synthesis follows the PSD."
    ),
}


def _build() -> dict[str, InputClass]:
    out = {}
    for name, (std, g, fh, nh, fl, nl, rms, fhi, machines) in _TABLE.items():
        unverified = f" ({UNVERIFIED_GROUPS})" if name.startswith("EM") else ""
        out[name] = InputClass(
            name=name,
            psd=ButterworthPSD(g, fh, nh, fl, nl),
            f_min=BAND_LOW,
            f_max=fhi,
            target_rms=rms,
            machines=machines + unverified,
            source=f"{std}; numbers from {HVLAB}",
            note=_NOTES.get(name, ""),
            standard=std,
        )
    return out


INPUT_CLASSES: dict[str, InputClass] = _build()


def input_class(name: str) -> InputClass:
    """The input class called ``name`` ("EM3", "em3" and "EM 3" alike); :class:`InputError` lists the valid ones.

    Examples
    --------
    >>> import pneuseat as ps
    >>> em3 = ps.input_class("em 3")
    >>> em3.name, em3.f_min, em3.f_max, em3.target_rms  # band in Hz, target r.m.s. in m/s^2
    ('EM3', 0.89, 11.22, 1.73)
    """
    key = str(name).replace(" ", "").replace("_", "").upper()
    try:
        return INPUT_CLASSES[key]
    except KeyError:
        raise InputError(f"unknown input spectral class {name!r}; valid: {', '.join(INPUT_CLASSES)}") from None


def class_floor(
    name: str,
    duration: float,
    seed: int = 0,
    *,
    rate: float | None = None,
    ramp_time: float = 1.0,
    f_lo: float | None = None,
    f_hi: float | None = None,
) -> Tabulated:
    """A floor acceleration (m/s^2) of ``duration`` s whose PSD is the class's target between ``f_lo`` and ``f_hi``
    (default the class's band, 0.89-11.22 or 0.89-17.78 Hz), random phases from ``seed``, sampled at ``rate`` Hz
    (default 200 Hz) and joined by a cubic spline. The floor starts at rest and is ramped in over ``ramp_time`` s.

    Examples
    --------
    >>> import numpy as np
    >>> import pneuseat as ps
    >>> floor = ps.class_floor("EM3", 60.0, seed=1)
    >>> floor.describe()
    'EM3 floor (0.89-11.22 Hz, seed 1): 12001 samples at 200 Hz'
    >>> steady = floor.acc[floor.t > 1.0]  # after the 1 s ramp-in, m/s^2
    >>> print(f"{np.sqrt(np.mean(steady**2)):.2f} m/s^2, target {ps.input_class('EM3').target_rms} m/s^2")
    1.73 m/s^2, target 1.73 m/s^2
    """
    ic = input_class(name)
    lo = ic.f_min if f_lo is None else f_lo
    hi = ic.f_max if f_hi is None else f_hi
    t, acc = synthesize(ic.psd, duration, seed, lo, hi, rate=rate, ramp_time=ramp_time, what=f"class_floor({ic.name})")
    return Tabulated(t, acc, name=f"{ic.name} floor ({lo:g}-{hi:g} Hz, seed {seed})", interpolation="cubic")


def synthesize(
    psd: Callable[[np.ndarray], np.ndarray],
    duration: float,
    seed: int,
    f_lo: float,
    f_hi: float,
    *,
    rate: float | None = None,
    ramp_time: float = 1.0,
    what: str = "synthesize",
) -> tuple[np.ndarray, np.ndarray]:
    """Random-phase acceleration (t, a) with one-sided PSD ``psd(f)`` on [f_lo, f_hi], from rest.

    Over the record T = n/rate the signal is a sum of cosines at the FFT lines f_k = k/T with amplitudes
    sqrt(2 G(f_k) / T) and phases uniform in [0, 2 pi) from ``seed``: its mean square is sum G(f_k)/T, the PSD's
    integral over the band (to the line spacing). The *displacement* of the same lines is multiplied by the smooth
    quintic ramp r(t) and differentiated exactly, a = r a0 + 2 r' v0 + r'' z0, so the floor starts at rest and its
    displacement stays bounded (no velocity offset from integrating a ramped acceleration).
    """
    _check_positive(what, duration=duration, f_lo=f_lo, f_hi=f_hi)
    if not (isinstance(ramp_time, (int, float)) and math.isfinite(ramp_time) and 0 <= ramp_time < duration):
        raise InputError(f"{what}: ramp_time = {ramp_time!r} must be >= 0 s and below duration = {duration:g} s")
    if f_lo >= f_hi:
        raise InputError(f"{what}: f_lo = {f_lo:g} Hz must be below f_hi = {f_hi:g} Hz")
    rate = float(rate) if rate is not None else max(200.0, 10.0 * f_hi)
    if not (math.isfinite(rate) and rate >= 2.5 * f_hi):
        raise InputError(f"{what}: rate = {rate!r} Hz must be at least 2.5 f_hi = {2.5 * f_hi:g} Hz")
    n = int(math.ceil(duration * rate)) + 1
    t = np.arange(n) / rate
    f, spec, band = line_spectrum(psd, n, rate, seed, f_lo, f_hi, what)
    w = 2.0 * np.pi * f
    a0 = np.fft.irfft(spec, n)
    if ramp_time <= 0.0:
        return t, a0
    zs = np.zeros_like(spec)
    vs = np.zeros_like(spec)
    zs[band] = -spec[band] / w[band] ** 2  # z'' = a  ->  Z = -A / w^2
    vs[band] = spec[band] / (1j * w[band])  # v' = a  ->  V = A / (i w)
    z0, v0 = np.fft.irfft(zs, n), np.fft.irfft(vs, n)
    r, r1, r2 = ramp(t, ramp_time)
    return t, r * a0 + 2.0 * r1 * v0 + r2 * z0


def line_spectrum(
    psd: Callable[[np.ndarray], np.ndarray],
    n: int,
    rate: float,
    seed: int,
    f_lo: float,
    f_hi: float,
    what: str = "synthesize",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The one-sided FFT lines (f, X, in-band mask) of a random-phase signal of n samples at ``rate`` Hz whose PSD is
    ``psd(f)`` on [f_lo, f_hi]: ``np.fft.irfft(X, n)`` is the signal, a sum of cosines of amplitude
    sqrt(2 G(f_k) rate / n) at the lines f_k = k rate / n, phases uniform from ``seed``."""
    if n > 50_000_000:
        raise InputError(f"{what}: {n} samples exceed 5e7; shorten the run or lower the rate")
    f = np.fft.rfftfreq(n, 1.0 / rate)
    band = (f >= f_lo) & (f <= f_hi) & (f > 0)
    if band.sum() < 2:
        raise InputError(f"{what}: the band {f_lo:g}-{f_hi:g} Hz holds fewer than 2 lines of a {n / rate:g} s record")
    g = np.zeros_like(f)
    g[band] = np.maximum(np.asarray(psd(f[band]), dtype=float), 0.0)
    amp = np.sqrt(2.0 * g * (rate / n))  # line amplitudes (line spacing rate/n)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, f.size)
    spec = np.zeros(f.size, dtype=complex)
    spec[band] = 0.5 * n * amp[band] * np.exp(1j * phase[band])
    return f, spec, band


def ramp(t: np.ndarray, T: float):
    """The quintic smooth step of excitation.floor.ramp (0 -> 1 over [0, T], C2), vectorised."""
    x = np.clip(t / T, 0.0, 1.0)
    r = x**3 * (10.0 + x * (-15.0 + 6.0 * x))
    r1 = 30.0 * x * x * (1.0 - x) ** 2 / T
    r2 = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (T * T)
    return r, r1, r2


def _check_positive(what: str, **values) -> None:
    for name, v in values.items():
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0):
            raise InputError(f"{what}: {name} = {v!r} must be a positive number")


__all__ = [
    "INPUT_CLASSES",
    "InputClass",
    "ButterworthPSD",
    "input_class",
    "class_floor",
    "synthesize",
    "line_spectrum",
    "ramp",
]
