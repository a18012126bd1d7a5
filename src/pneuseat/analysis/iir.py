"""Digital IIR filters as the weighting needs them: second-order sections applied chunk by chunk, a one-pole
smoother, the bilinear transform of a section and the grouping of zeros and poles into sections.

Why not :mod:`scipy.signal`: importing it imports scipy.stats, optimize, interpolate, sparse, spatial and ndimage
and parses their docstrings, paid by every process that weights an acceleration once: each command, and each
worker process of ``tune``, ``fit`` and the sweeps (measured by ``benchmarks/first_run_row.py``;
benchmarks/README.md, "A fresh process's first run"). The four operations here are a few lines each; tests
compare every one with :mod:`scipy.signal` (``tests/unit/test_iir.py``).

* :func:`sosfilt` ``(sos, x, zi) -> (y, zf)``: the cascade of sections ``sos`` (scipy's layout, rows
  ``[b0, b1, b2, 1, a1, a2]``) in transposed direct form II, state ``zi`` of shape (n_sections, 2) as scipy's
  ``sosfilt`` keeps it, so that chunks filtered one after the other give the whole signal's output.
* :func:`one_pole` ``(alpha, x, zi) -> (y, zf)``: ``y_n = alpha y_(n-1) + (1 - alpha) x_n`` (scipy's
  ``lfilter([1 - alpha], [1, -alpha], x, zi=zi)``).
* :func:`bilinear_section` ``(b, a, fs) -> [b0, b1, b2, 1, a1, a2]``: an analog section of degree <= 2 (coefficients
  in descending powers of s) by ``s = 2 fs (1 - z^-1) / (1 + z^-1)``.
* :func:`zpk_to_sos` ``(z, p, k) -> sos``: zeros, poles and gain of a real filter as sections; the poles nearest
  the unit circle go last, each with the zeros nearest to them (scipy's ``zpk2sos`` with its default pairing
  does the same; the sections may differ in order and pairing, the response does not).
"""

from __future__ import annotations

import numpy as np

from .._jit import kernel


@kernel
def _sos_run(sos, x, z, y):  # pragma: no cover - compiled
    n_sec = sos.shape[0]
    for n in range(x.shape[0]):
        v = x[n]
        for s in range(n_sec):
            out = sos[s, 0] * v + z[s, 0]
            z[s, 0] = sos[s, 1] * v - sos[s, 4] * out + z[s, 1]
            z[s, 1] = sos[s, 2] * v - sos[s, 5] * out
            v = out
        y[n] = v


@kernel
def _one_pole_run(alpha, x, z, y):  # pragma: no cover - compiled
    b0 = 1.0 - alpha
    state = z[0]
    for n in range(x.shape[0]):
        out = b0 * x[n] + state
        state = alpha * out
        y[n] = out
    z[0] = state


def sosfilt(sos, x, zi) -> tuple[np.ndarray, np.ndarray]:
    """``x`` through the sections ``sos`` (shape (n, 6), ``sos[:, 3] == 1``) from the state ``zi`` (shape (n, 2)):
    the output and the final state (``zi`` is not changed)."""
    sos = np.ascontiguousarray(sos, dtype=float)
    x = np.ascontiguousarray(x, dtype=float)
    z = np.array(zi, dtype=float, order="C")  # a copy: the caller's state stays as it was
    y = np.empty_like(x)
    _sos_run(sos, x, z, y)
    return y, z


def one_pole(alpha: float, x, zi) -> tuple[np.ndarray, np.ndarray]:
    """``y_n = alpha y_(n-1) + (1 - alpha) x_n`` from the state ``zi`` (shape (1,)): the output and the final
    state."""
    x = np.ascontiguousarray(x, dtype=float)
    z = np.array(zi, dtype=float, order="C").reshape(1)
    y = np.empty_like(x)
    _one_pole_run(float(alpha), x, z, y)
    return y, z


def _poly_in_x(coeffs_s, fs: float, order: int) -> np.ndarray:
    """sum_j c_j s^j with s = 2 fs (1 - x)/(1 + x), times (1 + x)^order: coefficients in ascending powers of x."""
    c = 2.0 * fs
    out = np.zeros(order + 1)
    for j, cj in enumerate(coeffs_s[::-1]):  # cj multiplies s^j
        term = np.polynomial.polynomial.polymul(
            np.polynomial.polynomial.polypow([1.0, -1.0], j), np.polynomial.polynomial.polypow([1.0, 1.0], order - j)
        )
        out += cj * c**j * term
    return out


def bilinear_section(b, a, fs: float) -> np.ndarray:
    """The analog section ``b(s)/a(s)`` (descending powers of s, degree <= 2) by the bilinear transform at rate
    ``fs``: ``[b0, b1, b2, 1, a1, a2]`` in powers of z^-1."""
    b = np.trim_zeros(np.atleast_1d(np.asarray(b, dtype=float)), "f")
    a = np.trim_zeros(np.atleast_1d(np.asarray(a, dtype=float)), "f")
    order = max(b.size, a.size) - 1
    if order > 2 or a.size == 0:
        raise ValueError(f"bilinear_section: a section of degree <= 2 with a non-zero denominator, got {b}, {a}")
    bz = np.zeros(3)
    az = np.zeros(3)
    bz[: order + 1] = _poly_in_x(b, fs, order)
    az[: order + 1] = _poly_in_x(a, fs, order)
    return np.concatenate([bz / az[0], az / az[0]])


def _split(roots: np.ndarray) -> tuple[list[complex], list[float]]:
    """The roots of a real polynomial as complex roots with positive imaginary part (one of each conjugate pair)
    and real roots."""
    tol = 100.0 * np.finfo(float).eps
    cplx, real = [], []
    for r in roots:
        if abs(r.imag) <= tol * max(1.0, abs(r)):
            real.append(float(r.real))
        elif r.imag > 0:
            cplx.append(complex(r))
    n_neg = sum(1 for r in roots if r.imag < -tol * max(1.0, abs(r)))
    if n_neg != len(cplx):
        raise ValueError("zpk_to_sos: the complex zeros and poles must come in conjugate pairs")
    return cplx, real


def _take_zeros(target: complex, cplx: list[complex], real: list[float]) -> list[complex]:
    """Remove from ``cplx``/``real`` the two zeros for a section whose pole is ``target``: the nearest zero, with its
    conjugate when it is complex, else with the nearest other real zero."""
    best_c = min(range(len(cplx)), key=lambda i: abs(cplx[i] - target), default=None)
    best_r = min(range(len(real)), key=lambda i: abs(real[i] - target), default=None)
    use_c = best_c is not None and (
        best_r is None or abs(cplx[best_c] - target) <= abs(real[best_r] - target) or len(real) < 2
    )
    if use_c:
        zc = cplx.pop(best_c)
        return [zc, zc.conjugate()]
    z1 = real.pop(best_r)
    j = min(range(len(real)), key=lambda i: abs(real[i] - target))
    return [complex(z1), complex(real.pop(j))]


def zpk_to_sos(z, p, k: float) -> np.ndarray:
    """Zeros ``z``, poles ``p`` (conjugate pairs and real values) and gain ``k`` of a real digital filter as second-
    order sections, shape (n, 6); the gain sits in the first section."""
    z = np.atleast_1d(np.asarray(z, dtype=complex))
    p = np.atleast_1d(np.asarray(p, dtype=complex))
    n_sec = (max(z.size, p.size) + 1) // 2
    z = np.concatenate([z, np.zeros(2 * n_sec - z.size)])
    p = np.concatenate([p, np.zeros(2 * n_sec - p.size)])
    zc, zr = _split(z)
    pc, pr = _split(p)
    sections = []
    while pc or pr:
        # the pole nearest the unit circle (a complex one with its conjugate, a real one with the next nearest)
        ic = min(range(len(pc)), key=lambda i: 1.0 - abs(pc[i]), default=None)
        ir = min(range(len(pr)), key=lambda i: 1.0 - abs(pr[i]), default=None)
        if ic is not None and (ir is None or 1.0 - abs(pc[ic]) <= 1.0 - abs(pr[ir])):
            pole = pc.pop(ic)
            poles = [pole, pole.conjugate()]
        else:
            first = pr.pop(ir)
            j = min(range(len(pr)), key=lambda i: 1.0 - abs(pr[i]))
            poles = [complex(first), complex(pr.pop(j))]
            pole = complex(first)
        zeros = _take_zeros(pole, zc, zr)
        b = np.real(np.poly(zeros))
        a = np.real(np.poly(poles))
        sections.append(np.concatenate([b, a]))
    sos = np.array(sections[::-1], dtype=float)  # the poles nearest the unit circle last
    sos[0, :3] *= k
    return sos
