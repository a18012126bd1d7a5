"""Floor excitations: amplitudes, the smooth ramp and the exact integration of tables."""

import math

import numpy as np
import pytest

import pneuseat as ps
from pneuseat.excitation.floor import ramp, sine_floor


def test_sine_amplitudes():
    s = ps.Sine(2.0, accel_amp=1.0)
    assert s.displacement_amplitude() == pytest.approx(1.0 / (2 * math.pi * 2.0) ** 2)
    d = ps.Sine(2.0, disp_amp=0.005)
    assert d.acceleration_amplitude() == pytest.approx(0.005 * (4 * math.pi) ** 2)


@pytest.mark.parametrize(
    "kw",
    [
        dict(freq_hz=-1.0),
        dict(freq_hz=0.0),
        dict(freq_hz=2.0, accel_amp=-1.0),
        dict(freq_hz=2.0, accel_amp=1.0, disp_amp=0.01),
        dict(freq_hz=float("nan")),
    ],
)
def test_bad_sine(kw):
    with pytest.raises(ps.InputError):
        ps.Sine(**kw)


def test_ramp_is_smooth_and_consistent():
    T = 1.0
    t = np.linspace(-0.1, 1.2, 2601)
    r = np.array([ramp(x, T) for x in t])
    h = t[1] - t[0]
    # derivatives agree with central differences of the ramp itself (second-order accurate: h^2 ~ 2.5e-7)
    assert np.allclose(np.gradient(r[:, 0], h)[1:-1], r[1:-1, 1], atol=1e-3)
    assert np.allclose(np.gradient(r[:, 1], h)[1:-1], r[1:-1, 2], atol=1e-2)
    assert r[0, 0] == 0.0 and r[-1, 0] == 1.0
    # sine with ramp: z, dz/dt, d2z/dt2 are each other's derivatives
    Z, w = 0.01, 2 * math.pi * 2.0
    s = np.array([sine_floor(x, Z, w, T) for x in t])
    assert np.allclose(np.gradient(s[:, 0], h)[2:-2], s[2:-2, 1], atol=2e-4 * Z * w)
    assert np.allclose(np.gradient(s[:, 1], h)[2:-2], s[2:-2, 2], atol=2e-3 * Z * w * w)


def test_table_integrates_piecewise_linear_acceleration_exactly():
    # acceleration a(t) = t on [0, 1]: v = t^2/2, z = t^3/6 exactly for a linear table
    t = np.linspace(0.0, 1.0, 11)
    exc = ps.Tabulated(t, t.copy())
    info, table = exc.record(1.0, None)
    n = t.size
    assert np.allclose(table[n : 2 * n], t**2 / 2, atol=1e-15)
    assert np.allclose(table[2 * n :], t**3 / 6, atol=1e-15)


def test_table_rejects_bad_data():
    with pytest.raises(ps.InputError, match="increase strictly"):
        ps.Tabulated(np.array([0.0, 1.0, 1.0]), np.zeros(3))
    with pytest.raises(ps.InputError, match="non-finite value at index 1"):
        ps.Tabulated(np.array([0.0, 1.0, 2.0]), np.array([0.0, np.nan, 0.0]))


def test_function_excitation_matches_sine():
    """A user function a(t) sampled finely gives the same response as the built-in sine (no ramp)."""
    f, a = 2.0, 1.0
    w = 2 * math.pi * f
    res_fn = ps.simulate("paper", "passive", ps.FloorFunction(lambda t: -a * math.sin(w * t), dt=2e-4), duration=3.0)
    res_sine = ps.simulate("paper", "passive", ps.Sine(f, accel_amp=a, ramp_time=0.0), duration=3.0)
    # the table is linear between 0.2 ms samples: its interpolation error is ~ (w h)^2/8 ~ 8e-6 of the amplitude
    assert np.max(np.abs(res_fn["z_acc"] - res_sine["z_acc"])) < 1e-4
    assert np.max(np.abs(res_fn["y"] - res_sine["y"])) < 1e-5


@pytest.mark.parametrize("n", [2, 3, 4, 17, 5001])
def test_natural_spline_curvatures_agree_with_scipy_cubic_spline(n):
    # scipy.interpolate.CubicSpline (a banded LAPACK solve) as the independent reference for the elimination
    from scipy.interpolate import CubicSpline

    from pneuseat.excitation import natural_spline_curvatures

    rng = np.random.default_rng(n)
    a, h = rng.standard_normal(n), 2e-3
    cs = CubicSpline(h * np.arange(n), a, bc_type="natural")
    m_ref = np.concatenate([2.0 * cs.c[1], [0.0]])
    m = natural_spline_curvatures(a, h)
    np.testing.assert_allclose(m, m_ref, rtol=0, atol=1e-11 * max(1.0, np.abs(m_ref).max()))
    assert m[0] == 0.0 and m[-1] == 0.0  # the natural end conditions


def test_natural_spline_of_a_straight_line_has_no_curvature():
    from pneuseat.excitation import natural_spline_curvatures

    a = 0.3 + 2.0 * np.arange(50) * 1e-3
    np.testing.assert_allclose(natural_spline_curvatures(a, 1e-3), 0.0, atol=1e-6)
