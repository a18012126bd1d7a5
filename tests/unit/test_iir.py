"""pneuseat's own IIR pieces (pneuseat.analysis.iir) against closed forms and against scipy.signal, an independent
implementation of the same operations (the package itself no longer imports it on the weighting's path)."""

import math

import numpy as np
import pytest
from scipy import signal

from pneuseat.analysis import iir


def _random_sos(rng, n):
    """n stable sections: poles inside the unit circle, arbitrary zeros."""
    rows = []
    for _ in range(n):
        r, th = rng.uniform(0.2, 0.995), rng.uniform(0.0, math.pi)
        a = [1.0, -2.0 * r * math.cos(th), r * r]
        rows.append(np.r_[rng.standard_normal(3), a])
    return np.array(rows)


def test_one_section_impulse_response_is_the_closed_form():
    # a resonator 1 / (1 - 2 r cos(th) z^-1 + r^2 z^-2): h[n] = r^n sin((n + 1) th) / sin(th)
    r, th = 0.97, 0.4
    sos = np.array([[1.0, 0.0, 0.0, 1.0, -2.0 * r * math.cos(th), r * r]])
    x = np.zeros(200)
    x[0] = 1.0
    y, _ = iir.sosfilt(sos, x, np.zeros((1, 2)))
    n = np.arange(200)
    np.testing.assert_allclose(y, r**n * np.sin((n + 1) * th) / math.sin(th), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("n_sections", [1, 3, 5])
def test_sosfilt_agrees_with_scipy_from_any_state(n_sections):
    rng = np.random.default_rng(n_sections)
    sos = _random_sos(rng, n_sections)
    x = rng.standard_normal(4000)
    zi = rng.standard_normal((n_sections, 2))
    y, zf = iir.sosfilt(sos, x, zi)
    y_ref, zf_ref = signal.sosfilt(sos, x, zi=zi)
    np.testing.assert_allclose(y, y_ref, rtol=1e-12, atol=1e-12 * np.abs(y_ref).max())
    np.testing.assert_allclose(zf, zf_ref, rtol=1e-12, atol=1e-12 * np.abs(zf_ref).max())


def test_sosfilt_in_chunks_equals_one_piece_and_leaves_the_state_alone():
    rng = np.random.default_rng(7)
    sos = _random_sos(rng, 3)
    x = rng.standard_normal(3001)
    z0 = np.zeros((3, 2))
    whole, _ = iir.sosfilt(sos, x, z0)
    parts, z = [], z0
    for chunk in np.array_split(x, 7):
        y, z = iir.sosfilt(sos, chunk, z)
        parts.append(y)
    np.testing.assert_array_equal(np.concatenate(parts), whole)
    assert np.all(z0 == 0.0)  # the caller's state is not written


def test_one_pole_step_response_and_scipy():
    alpha = 0.99
    y, zf = iir.one_pole(alpha, np.ones(500), np.zeros(1))
    n = np.arange(500)
    np.testing.assert_allclose(y, 1.0 - alpha ** (n + 1), rtol=1e-12)  # the geometric sum in closed form
    rng = np.random.default_rng(3)
    x, zi = rng.standard_normal(2000), np.array([0.4])
    y, zf = iir.one_pole(alpha, x, zi)
    y_ref, zf_ref = signal.lfilter([1.0 - alpha], [1.0, -alpha], x, zi=zi)
    np.testing.assert_allclose(y, y_ref, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(zf, zf_ref, rtol=1e-12)


@pytest.mark.parametrize(
    "b, a",
    [
        ([1.0, 0.0, 0.0], [1.0, 3.0, 9.0]),  # high-pass
        ([81.0], [1.0, 12.7, 81.0]),  # low-pass, a shorter numerator
        ([0.5, 1.0], [1.0, 0.3, 4.0]),
        ([1.0, 2.0, 3.0], [2.0, 1.0, 5.0]),  # a denominator not monic
        ([2.0], [1.0, 5.0]),  # first order
    ],
)
@pytest.mark.parametrize("fs", [250.0, 1000.0])
def test_bilinear_section_agrees_with_scipy(b, a, fs):
    bz, az = signal.bilinear(b, a, fs=fs)
    bz, az = np.r_[bz, np.zeros(3 - bz.size)], np.r_[az, np.zeros(3 - az.size)]
    np.testing.assert_allclose(iir.bilinear_section(b, a, fs), np.r_[bz / az[0], az / az[0]], rtol=1e-13, atol=1e-15)


def test_bilinear_section_maps_the_analog_response_at_the_warped_frequency():
    # H_d(e^{j w T}) = H_a(j 2 fs tan(w T / 2)): the bilinear transform's defining property
    b, a, fs = [1.0, 0.0, 0.0], [1.0, 2.0 * math.pi * 3.0, (2.0 * math.pi * 5.0) ** 2], 500.0
    sec = iir.bilinear_section(b, a, fs)
    for f in (1.0, 10.0, 100.0):
        zinv = np.exp(-2j * math.pi * f / fs)
        h_d = np.polyval(sec[2::-1], zinv) / np.polyval(sec[:2:-1], zinv)
        s = 2j * fs * math.tan(math.pi * f / fs)
        assert h_d == pytest.approx(np.polyval(b, s) / np.polyval(a, s), rel=1e-12)


def test_bilinear_section_refuses_a_third_order_section():
    with pytest.raises(ValueError, match="degree <= 2"):
        iir.bilinear_section([1.0], [1.0, 1.0, 1.0, 1.0], 100.0)


@pytest.mark.parametrize("seed", range(12))
def test_zpk_to_sos_keeps_the_response_of_scipys_sections(seed):
    rng = np.random.default_rng(seed)
    nc, nr = rng.integers(0, 4), rng.integers(0, 4)
    pc = rng.uniform(0.1, 0.99, nc) * np.exp(1j * rng.uniform(0.05, 3.0, nc))
    poles = np.r_[pc, pc.conj(), rng.uniform(-0.99, 0.99, nr)]
    zc = rng.uniform(0.1, 2.0, rng.integers(0, 3)) * np.exp(1j * rng.uniform(0.05, 3.0))
    zeros = np.r_[zc, zc.conj(), rng.uniform(-2.0, 2.0, rng.integers(0, 4))]
    if poles.size + zeros.size == 0:
        poles = np.array([0.5])
    sos = iir.zpk_to_sos(zeros, poles, 2.5)
    ref = signal.zpk2sos(zeros, poles, 2.5)
    assert sos.shape == ref.shape
    assert np.all(sos[:, 3] == 1.0)
    f = np.linspace(0.01, 0.49, 200)
    h = signal.sosfreqz(sos, worN=f, fs=1.0)[1]
    h_ref = signal.sosfreqz(ref, worN=f, fs=1.0)[1]
    np.testing.assert_allclose(h, h_ref, rtol=1e-9)
    # and against the zeros, poles and gain themselves (an independent evaluation of the same rational function)
    z = np.exp(2j * math.pi * f)
    h_zpk = 2.5 * np.prod(z[:, None] - zeros[None, :], axis=1) / np.prod(z[:, None] - poles[None, :], axis=1)
    h_zpk *= z ** (poles.size - zeros.size)
    np.testing.assert_allclose(h, h_zpk, rtol=1e-9)


def test_zpk_to_sos_puts_the_poles_nearest_the_unit_circle_last():
    poles = np.r_[0.99 * np.exp(0.2j), 0.99 * np.exp(-0.2j), 0.3, -0.5]
    sos = iir.zpk_to_sos(np.r_[1.0, -1.0, 0.5, 0.2], poles, 1.0)
    assert sos[-1, 5] == pytest.approx(0.99**2)  # the last section holds the pair of radius 0.99
