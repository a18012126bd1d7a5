"""ISO 2631-1 frequency weightings: the analog definition and a digital filter that keeps to it at any rate >= 250 Hz.

A weighting is the cascade of ISO 2631-1:1997 Annex A (parameters as ISO 8041 tabulates them, with the exact
Q1 = Q2 = 1/sqrt(2) and the gain K), with ``s = j 2 pi f`` and ``w_i = 2 pi f_i``:

* band-limiting high-pass  ``H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)``                    (2nd-order Butterworth)
* band-limiting low-pass   ``H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)``                   (2nd-order Butterworth)
* a-v transition           ``H_t = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)``            (absent when f4 is infinite)
* upward step              ``H_s = (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)``  (absent when
  f5 is infinite)

and ``W = K H_h H_l H_t H_s``. An infinite f3 drops the zero of H_t (Wf).

Digitisation (``method="matched"``, the default). The band-limiting high-pass, whose corner lies far below any
admissible rate, is the bilinear transform pre-warped at f1 (its double zero stays exactly at z = 1). The other
sections (low-pass, a-v transition, upward step) are digitised together: their poles are mapped exactly,
z = exp(s/fs), one more pole sits at z = 0, and the numerator is the least-squares fit of the analog complex
response, in relative error, from 0.02 x their lowest corner up to min(0.8 f_Nyquist, 8 f2).

Why not the bilinear transform alone: it maps the whole analog frequency axis onto the unit circle, compressing it
towards the Nyquist frequency. Pre-warping makes one frequency exact per section, but the a-v transition of Wk
falls as 1/f above 12.5 Hz and its digital image falls faster: at 250 Hz the pre-warped cascade is 16 % low at
63 Hz and 26 % low at 79.4 Hz (without pre-warping 30 % and 58 %), outside ISO 8041's +12/-11 % and +26/-21 %.
``method="prewarped"`` and ``method="bilinear"`` are kept for that comparison (tests/unit/test_weighting.py).
The matched design keeps within 2.1 % and 1.3 degrees of Wb, Wc, Wd, We, Wk up to 100 Hz at every rate from
250 Hz (Wj: 6.2 % and 19 degrees at 250 Hz, 1.8 % at 1 kHz; Wf: below 0.01 %), see docs/comfort.md.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .iir import bilinear_section, sosfilt, zpk_to_sos

#: Lowest sample rate accepted, Hz: the whole-body band reaches 80 Hz (ISO 8041 nominal range 0.5-80 Hz).
MIN_SAMPLE_RATE = 250.0

#: Digitisation methods of :func:`weighting_sos`; only ``"matched"`` keeps to ISO 8041 at every rate >= 250 Hz.
METHODS = ("matched", "prewarped", "bilinear")

#: The matched design fits the analog response up to min(0.8 f_Nyquist, F_TOP_FACTOR f2): the tabulated range.
F_TOP_FACTOR = 8.0

_INF = math.inf
_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)
_ISO8041 = "ISO 8041 parameter table (ISO 8041-1:2017 Table 3), as reproduced in the Larson Davis HVM200 manual"


@dataclass(frozen=True)
class Weighting:
    """The parameters of one frequency weighting (ISO 2631-1 Annex A, ISO 8041), frequencies in Hz.

    ``band`` is the nominal frequency range of its application (ISO 8041), used for documentation.
    """

    name: str
    description: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    k: float
    band: tuple[float, float]
    source: str
    q1: float = _Q_BUTTERWORTH
    q2: float = _Q_BUTTERWORTH


_WB_SOURCE = (
    "ISO 8041 parameter table as for the others (exact Q1; ISO 2631-4:2001 Table A.1 rounds it); "
    "BS 6841:1987 gives the same frequencies and Q factors"
)

#: The weightings, by name: one row a weighting, its numbers in the standards' order (f1 f2 f3 f4 Q4 f5 Q5 f6 Q6
#: K), so that the table reads against ISO 8041's parameter table (kept unformatted for that).
# fmt: off
WEIGHTINGS: dict[str, Weighting] = {w.name: w for w in (
    Weighting("Wb", "vertical, seated/standing/recumbent, rail comfort (ISO 2631-4, BS 6841)",
              0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024, (0.5, 80.0), _WB_SOURCE),
    Weighting("Wc", "horizontal x, seat back (ISO 2631-1)",
              0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0), _ISO8041),
    Weighting("Wd", "horizontal x and y, seated, standing, recumbent (ISO 2631-1)",
              0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0), _ISO8041),
    Weighting("We", "rotational, seated (ISO 2631-1)",
              0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0, (0.5, 80.0), _ISO8041),
    Weighting("Wf", "vertical, motion sickness (ISO 2631-1)",
              0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0, (0.1, 0.5), _ISO8041),
    Weighting("Wj", "vertical, recumbent, under the head (ISO 2631-1)",
              0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0, (0.5, 80.0), _ISO8041),
    Weighting("Wk", "vertical, seated, standing, recumbent (ISO 2631-1)",
              0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0, (0.5, 80.0), _ISO8041),
)}
# fmt: on


def weighting_names() -> list[str]:
    """The valid weighting names."""
    return list(WEIGHTINGS)


def get_weighting(name: str) -> Weighting:
    """The weighting called ``name``; an unknown name is an :class:`~pneuseat.errors.InputError` listing the valid."""
    try:
        return WEIGHTINGS[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown frequency weighting {name!r}; valid: {', '.join(WEIGHTINGS)}") from None


def check_sample_rate(fs) -> float:
    """``fs`` as a float, or an InputError naming it and the minimum of 250 Hz."""
    if not (isinstance(fs, (int, float, np.floating, np.integer)) and math.isfinite(fs) and fs >= MIN_SAMPLE_RATE):
        raise InputError(
            f"sample rate fs = {fs!r} Hz is below the minimum {MIN_SAMPLE_RATE:g} Hz for the ISO 2631-1 "
            "frequency weightings (their band reaches 80 Hz); resample or raise the output rate"
        )
    return float(fs)


def _sections(w: Weighting) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(kind, numerator, denominator) of each analog section in s, descending powers, gain K not included."""
    w1, w2, w3, w4, w5, w6 = (2.0 * math.pi * f for f in (w.f1, w.f2, w.f3, w.f4, w.f5, w.f6))
    out = [
        ("high-pass", np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / w.q1, w1 * w1])),
        ("low-pass", np.array([0.0, 0.0, w2 * w2]), np.array([1.0, w2 / w.q2, w2 * w2])),
    ]
    if math.isfinite(w4):
        num = np.array([0.0, 1.0 / w3, 1.0]) if math.isfinite(w3) else np.array([0.0, 0.0, 1.0])
        out.append(("a-v transition", num, np.array([1.0 / w4**2, 1.0 / (w.q4 * w4), 1.0])))
    if math.isfinite(w5):
        r = (w5 / w6) ** 2
        out.append(
            (
                "upward step",
                r * np.array([1.0 / w5**2, 1.0 / (w.q5 * w5), 1.0]),
                np.array([1.0 / w6**2, 1.0 / (w.q6 * w6), 1.0]),
            )
        )
    return out


def weighting_response(name: str, f) -> np.ndarray:
    """The analog weighting ``W(j 2 pi f)`` (complex) at the frequencies ``f`` in Hz, as ISO 2631-1 Annex A defines
    it; ``abs()`` of it is the weighting factor that ISO 2631-1 Table 3 and ISO 8041 Annex B tabulate."""
    w = get_weighting(name)
    s = 2j * math.pi * np.asarray(f, dtype=float)
    h = np.full(s.shape, w.k, dtype=complex)
    for _, b, a in _sections(w):
        h *= np.polyval(b, s) / np.polyval(a, s)
    return h


def _bilinear(b, a, fs: float, f_warp: float | None) -> np.ndarray:
    """One second-order analog section by the bilinear transform, pre-warped at ``f_warp`` Hz (None: not)."""
    if f_warp is None:
        fs_eff = fs
    else:
        wp = 2.0 * math.pi * f_warp
        fs_eff = wp / (2.0 * math.tan(wp / (2.0 * fs)))
    return bilinear_section(b, a, fs_eff)


def _matched(parts, fs: float, f_lo: float, f_top: float, extra: int = 1) -> np.ndarray:
    """Sections ``parts`` digitised together: their n poles mapped by z = exp(s/fs), ``extra`` poles at z = 0, and
    a numerator of order n + extra fitted to the analog complex response on [f_lo, f_top] in relative error.
    Returns second-order sections.

    The numerator is sought as sum_k c_k (1 + x)^(N-k) (1 - x)^k with x = z^-1 and N = n + extra, a basis that
    stays well conditioned when the rate is far above the corners (x -> 1 on the band). Its zeros are those of the
    polynomial sum_k c_k w^k mapped by z = (1 + w)/(1 - w), plus one zero at z = -1 per missing degree; nothing is
    expanded into powers of z^-1, which would lose poles near z = 1 to round-off.
    """
    poles = np.exp(np.concatenate([np.roots(a) for _, a in parts]) / fs)
    order = poles.size + extra
    f = np.concatenate([np.geomspace(f_lo, f_top, 300), np.linspace(0.25 * f_top, f_top, 200)])
    s = 2j * math.pi * f
    x = np.exp(-s / fs)  # z^-1 on the unit circle
    target = np.ones_like(s)
    for b, a in parts:
        target *= np.polyval(b, s) / np.polyval(a, s)
    target *= np.prod(1.0 - poles[None, :] * x[:, None], axis=1)  # the numerator must equal H_a * A there
    basis = np.stack([(1.0 + x) ** (order - k) * (1.0 - x) ** k for k in range(order + 1)], axis=1)
    m = basis / np.abs(target)[:, None]
    rhs = target / np.abs(target)
    norms = np.linalg.norm(m, axis=0)
    c = (
        np.linalg.lstsq(np.vstack([m.real, m.imag]) / norms, np.concatenate([rhs.real, rhs.imag]), rcond=None)[0]
        / norms
    )
    w_roots = np.roots(np.trim_zeros(c[::-1], "f"))
    zeros = np.concatenate([(1.0 + w_roots) / (1.0 - w_roots), -np.ones(order - w_roots.size)])
    gain = c[0] * 2.0**order / np.real(np.prod(1.0 - zeros))  # the numerator at z = 1 is c_0 2^order
    return zpk_to_sos(zeros, np.concatenate([poles, np.zeros(extra)]), gain)


@functools.lru_cache(maxsize=64)
def _design(name: str, fs: float, method: str) -> np.ndarray:
    w = get_weighting(name)
    parts = _sections(w)
    warp = {
        "high-pass": w.f1,
        "low-pass": w.f2,
        "a-v transition": w.f4,
        "upward step": math.sqrt(w.f5 * w.f6) if math.isfinite(w.f5) else None,
    }
    if method == "bilinear":
        sos = [_bilinear(b, a, fs, None) for _, b, a in parts]
    elif method == "prewarped":
        sos = [_bilinear(b, a, fs, warp[kind]) for kind, b, a in parts]
    else:
        hp = [_bilinear(b, a, fs, warp[kind]) for kind, b, a in parts if kind == "high-pass"]
        rest = [(b, a) for kind, b, a in parts if kind != "high-pass"]
        f_lo = 0.02 * min(f for f in (w.f2, w.f4, w.f5, w.f6) if math.isfinite(f))
        f_top = min(0.8 * 0.5 * fs, F_TOP_FACTOR * w.f2)
        sos = hp + list(_matched(rest, fs, f_lo, f_top))
    out = np.array(sos, dtype=float)
    out[0, :3] *= w.k
    out.setflags(write=False)
    return out


def weighting_sos(name: str, fs: float, method: str = "matched") -> np.ndarray:
    """The digital weighting ``name`` at sample rate ``fs`` Hz as second-order sections (scipy ``sos`` layout,
    shape (n, 6)). ``method``: ``"matched"`` (the default, within ISO 8041 at any rate >= 250 Hz), or, for
    comparison only, ``"prewarped"`` / ``"bilinear"`` (bilinear transform of each section with / without
    pre-warping, outside ISO 8041's tolerance near 80 Hz at low rates)."""
    get_weighting(name)
    fs = check_sample_rate(fs)
    if method not in METHODS:
        raise InputError(f"unknown digitisation method {method!r}; valid: {', '.join(METHODS)}")
    return _design(name, fs, method).copy()


def rest_state(name: str, fs: float) -> np.ndarray:
    """The filter state of the weighting at rest (zeros), shape (n_sections, 2), for :func:`apply_weighting`."""
    return np.zeros((weighting_sos(name, fs).shape[0], 2))


def apply_weighting(signal_in, fs: float, name: str, zi=None) -> tuple[np.ndarray, np.ndarray]:
    """The frequency-weighted ``signal_in`` (sampled at ``fs`` Hz) and the final filter state: ``(y, zf)``.

    ``zi`` is the state to start from (None: at rest); passing each call's ``zf`` as the next call's ``zi`` filters
    a signal chunk by chunk exactly as in one piece.

    Examples
    --------
    >>> import numpy as np
    >>> import pneuseat as ps
    >>> fs = 1000.0  # Hz
    >>> t = np.arange(0.0, 10.0, 1 / fs)
    >>> a = np.sin(2 * np.pi * 10**0.8 * t)  # 1 m/s^2 at 6.31 Hz, the 6.3 Hz band's centre
    >>> y, zf = ps.apply_weighting(a, fs, "Wk")
    >>> gain = np.sqrt(np.mean(y[5000:] ** 2) / np.mean(a[5000:] ** 2))  # after the filter's start
    >>> print(f"{gain:.2f}")  # ISO 2631-1 Table 3: Wk = 1.054 at 6.3 Hz
    1.05
    >>> y1, z1 = ps.apply_weighting(a[:3000], fs, "Wk")  # in two chunks, the state carried over
    >>> y2, _ = ps.apply_weighting(a[3000:], fs, "Wk", zi=z1)
    >>> bool(np.allclose(np.concatenate([y1, y2]), y))
    True
    """
    sos = weighting_sos(name, fs)
    x = np.asarray(signal_in, dtype=float)
    if x.ndim != 1:
        raise InputError(f"the signal to weight must be one-dimensional, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InputError("the signal to weight holds NaN or infinite values")
    if zi is None:
        zi = np.zeros((sos.shape[0], 2))
    else:
        zi = np.asarray(zi, dtype=float)
        if zi.shape != (sos.shape[0], 2):
            raise InputError(
                f"filter state zi has shape {zi.shape}; weighting {name} at {fs:g} Hz needs {(sos.shape[0], 2)}"
            )
    if x.size == 0:
        return x.copy(), zi.copy()
    return sosfilt(sos, x, zi)
