"""Floor motion z(t) and its derivatives, evaluated in the compiled kernel (sine with ramp-in, or a table)."""

import math

from numba import njit

from ..layout import (EXC_CONST, EXC_SINE, EXC_SPLINE, EXC_TABLE, P_EXC_DT, P_EXC_KIND, P_EXC_N, P_EXC_RAMP, P_EXC_T0,
                      P_EXC_W, P_EXC_Z, P_OFF_EXC)


@njit(cache=True, inline="always")
def ramp(t, T):
    """Quintic smooth step r(t) rising 0 -> 1 over [0, T] and its first two time derivatives (C2 at both ends)."""
    if T <= 0.0 or t >= T:
        return 1.0, 0.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    x = t / T
    r = x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
    r1 = 30.0 * x * x * (1.0 - x) * (1.0 - x) / T
    r2 = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (T * T)
    return r, r1, r2


@njit(cache=True, inline="always")
def sine_floor(t, Z, w, T_ramp):
    """z = r(t) Z sin(w t) with the ramp r; returns (z, dz/dt, d2z/dt2) exactly differentiated."""
    return sine_floor_sc(t, Z, w, T_ramp, math.sin(w * t), math.cos(w * t))


@njit(cache=True, inline="always")
def sine_floor_sc(t, Z, w, T_ramp, sn, cs):
    """:func:`sine_floor` given sin(w t) and cos(w t) (the kernel shares them with its harmonic quadratures)."""
    r, r1, r2 = ramp(t, T_ramp)
    z = r * Z * sn
    zd = r1 * Z * sn + r * Z * w * cs
    zdd = r2 * Z * sn + 2.0 * r1 * Z * w * cs - r * Z * w * w * sn
    return z, zd, zdd


@njit(cache=True, inline="always")
def table_floor(t, P):
    """Floor motion from a uniform table of acceleration, piecewise linear in time, integrated exactly.

    The table holds acceleration, velocity and displacement at the nodes (P[off:off+n], then the next 2n values).
    Before the table the floor rests at its first node; after it the acceleration is zero.
    """
    n = int(P[P_EXC_N])
    off = int(P[P_OFF_EXC])
    t0, h = P[P_EXC_T0], P[P_EXC_DT]
    tau = t - t0
    if tau <= 0.0:
        return P[off + 2 * n], P[off + n], 0.0
    i = int(tau / h)
    if i >= n - 1:
        dt = tau - (n - 1) * h
        v = P[off + 2 * n - 1]
        return P[off + 3 * n - 1] + v * dt, v, 0.0
    s = tau - i * h
    a0, a1 = P[off + i], P[off + i + 1]
    v0, z0 = P[off + n + i], P[off + 2 * n + i]
    da = (a1 - a0) / h
    acc = a0 + da * s
    vel = v0 + a0 * s + 0.5 * da * s * s
    disp = z0 + v0 * s + 0.5 * a0 * s * s + da * s * s * s / 6.0
    return disp, vel, acc


@njit(cache=True)
def natural_spline_solve(a, h, m, work):
    """The knots' second derivatives m of the natural cubic spline through a (uniform step h) by elimination of
    the tridiagonal system (see :func:`pneuseat.excitation.natural_spline_curvatures`); ``work``: n scratch values."""
    n = a.shape[0]
    m[0] = 0.0
    m[n - 1] = 0.0
    if n < 3:
        return
    # M_(i-1) + 4 M_i + M_(i+1) = 6 (a_(i+1) - 2 a_i + a_(i-1)) / h^2 for i = 1 .. n-2: forward sweep, then back
    k = 6.0 / (h * h)
    c_prev = 0.0
    d_prev = 0.0
    for i in range(1, n - 1):
        r = k * (a[i + 1] - 2.0 * a[i] + a[i - 1])
        den = 4.0 - c_prev
        c_prev = 1.0 / den
        d_prev = (r - d_prev) / den
        work[i] = c_prev
        m[i] = d_prev
    for i in range(n - 3, 0, -1):
        m[i] -= work[i] * m[i + 1]


@njit(cache=True, inline="always")
def spline_floor(t, P):
    """Floor motion from a cubic spline of acceleration on a uniform grid, integrated exactly (C2 in time).

    The table holds, for n knots: acceleration a_i, its second derivative M_i, and the velocity v_i and
    displacement z_i at the knots (P[off:off+4n] in that order). Smooth in time, so the adaptive integrator's
    step follows the signal's content instead of stopping at every sample.
    """
    n = int(P[P_EXC_N])
    off = int(P[P_OFF_EXC])
    t0, h = P[P_EXC_T0], P[P_EXC_DT]
    tau = t - t0
    if tau <= 0.0:
        return P[off + 3 * n], P[off + 2 * n], P[off]
    i = int(tau / h)
    if i >= n - 1:
        dt = tau - (n - 1) * h
        v = P[off + 3 * n - 1]
        return P[off + 4 * n - 1] + v * dt, v, 0.0
    s = tau - i * h
    a0, a1 = P[off + i], P[off + i + 1]
    m0, m1 = P[off + n + i], P[off + n + i + 1]
    v0, z0 = P[off + 2 * n + i], P[off + 3 * n + i]
    b = (a1 - a0) / h - h * (2.0 * m0 + m1) / 6.0
    c3 = (m1 - m0) / (6.0 * h)
    acc = a0 + s * (b + s * (0.5 * m0 + s * c3))
    vel = v0 + s * (a0 + s * (0.5 * b + s * (m0 / 6.0 + s * c3 / 4.0)))
    disp = z0 + s * (v0 + s * (0.5 * a0 + s * (b / 6.0 + s * (m0 / 24.0 + s * c3 / 20.0))))
    return disp, vel, acc


@njit(cache=True, inline="always")
def floor_motion(t, P):
    """(z, dz/dt, d2z/dt2) of the cab floor at time t, dispatched on the excitation code in P."""
    kind = int(P[P_EXC_KIND])
    if kind == EXC_SINE:
        return sine_floor(t, P[P_EXC_Z], P[P_EXC_W], P[P_EXC_RAMP])
    if kind == EXC_TABLE:
        return table_floor(t, P)
    if kind == EXC_SPLINE:
        return spline_floor(t, P)
    if kind == EXC_CONST:  # a constant floor acceleration (used to linearise the model about rest)
        return 0.0, 0.0, P[P_EXC_Z]
    return 0.0, 0.0, 0.0
