"""LQR state feedback with a Kalman observer, designed on the linearised seat.

The kernel part (compiled) runs the observer from the stroke sensor and the pressure transducer and feeds its
estimate back; the design part (:func:`design_lqr`, Python) computes the gain and the observer from the linearised
model (:mod:`pneuseat.linearize`) by two algebraic Riccati equations (``scipy.linalg.solve_continuous_are``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .._jit import kernel
from ..layout import N_CTRL_TABLE, P_OFF_CTRL, P_PEQ, P_UCLOSED, P_Y0, P_YREF, X_C2, X_C3, X_CF, X_CI

#: Offsets inside the LQR table: observer A (4 x 4, row-major), input column B (4), gain L (4 x 2), gain K (4).
T_A, T_B, T_L, T_K, T_REF = 0, 16, 20, 28, 32
_OBS = (X_CI, X_CF, X_C2, X_C3)
#: Intensity of the pressure-rate model error the observer allows for, Pa^2/s: (10 kPa/s)^2 over 1 kHz (chosen:
#: about the rate a 1 % error of the valve's flow makes at full opening).
PRESSURE_RATE_NOISE = 1.0e4 ** 2 * 1e-3  # observer states: estimates of y - y0, dy/dt, p - p_eq, T - T_eq


@kernel
def lqr_command(x, P):
    """u = u_closed - K (x_hat - x_ref), V, with x_ref = (dy, 0, r dy, 0), dy = y_ref - y0: the linearised
    seat's resting state at the reference height (r: the pressure deviation that holds it there, Pa/m)."""
    o = int(P[P_OFF_CTRL])
    dy = P[P_YREF] - P[P_Y0]
    k = o + T_K
    return P[P_UCLOSED] - (P[k] * (x[X_CI] - dy) + P[k + 1] * x[X_CF] + P[k + 2] * (x[X_C2] - P[o + T_REF] * dy)
                           + P[k + 3] * x[X_C3])


@kernel
def lqr_observer_rates(x, y_m, p_m, u, P, dx):
    """dx_hat/dt = A x_hat + B (u - u_closed) + L (m - C x_hat) into dx, with m = (y - y0, p - p_eq) measured."""
    o = int(P[P_OFF_CTRL])
    xh0, xh1, xh2, xh3 = x[X_CI], x[X_CF], x[X_C2], x[X_C3]
    r0 = y_m - xh0
    r1 = (p_m - P[P_PEQ]) - xh2
    du = u - P[P_UCLOSED]
    for i in range(4):
        a = o + T_A + 4 * i
        dx[_OBS[i]] = (P[a] * xh0 + P[a + 1] * xh1 + P[a + 2] * xh2 + P[a + 3] * xh3 + P[o + T_B + i] * du
                       + P[o + T_L + 2 * i] * r0 + P[o + T_L + 2 * i + 1] * r1)


@dataclass(frozen=True)
class LQRDesign:
    """The design: plant (A, Bu, Ba: floor-acceleration input, Ca: seat acceleration), weights, gains, poles.

    States (deviations from the equilibrium): y - y0 [m], dy/dt [m/s], p - p_eq [Pa] (the chamber temperature is
    left out of the design model: at rest it has no restoring term, an uncontrollable zero pole; the observer's
    fourth state stays 0). The cost is J = integral(w_a a^2 + w_y y^2 + w_u du^2) dt with a the seat
    acceleration; K minimises it (u = u_closed - K x); L is the Kalman gain for floor-acceleration process noise
    and the two sensors' noise.
    """

    A: np.ndarray
    Bu: np.ndarray
    Ba: np.ndarray
    Ca: np.ndarray
    Q: np.ndarray
    R: float
    K: np.ndarray
    L: np.ndarray
    Cm: np.ndarray

    @property
    def closed_loop_poles(self) -> np.ndarray:
        """Poles of A - Bu K (state feedback), 1/s."""
        return np.linalg.eigvals(self.A - np.outer(self.Bu, self.K))

    @property
    def observer_poles(self) -> np.ndarray:
        """Poles of A - L Cm (the observer error), 1/s."""
        return np.linalg.eigvals(self.A - self.L @ self.Cm)

    def cost(self, K: np.ndarray, x0: np.ndarray) -> float:
        """Quadratic cost integral(x'Qx + R u^2) dt from x0 under u = -K x (inf if unstable): x0' X x0 with the
        Lyapunov solution X of (A - BK)' X + X (A - BK) + Q + K' R K = 0."""
        from scipy.linalg import solve_continuous_lyapunov

        Acl = self.A - np.outer(self.Bu, K)
        if np.max(np.linalg.eigvals(Acl).real) >= 0.0:
            return float("inf")
        X = solve_continuous_lyapunov(Acl.T, -(self.Q + self.R * np.outer(K, K)))
        return float(x0 @ X @ x0)

    def table(self) -> np.ndarray:
        """The kernel's LQR table (4-state observer; the temperature row and column zero)."""
        t = np.zeros(N_CTRL_TABLE)
        A4 = np.zeros((4, 4))
        A4[:3, :3] = self.A
        t[T_A:T_A + 16] = A4.ravel()
        t[T_B:T_B + 3] = self.Bu
        L4 = np.zeros((4, 2))
        L4[:3] = self.L
        t[T_L:T_L + 8] = L4.ravel()
        t[T_K:T_K + 3] = self.K
        t[T_REF] = self.pressure_per_height
        return t

    @property
    def pressure_per_height(self) -> float:
        """Pressure deviation that holds the linearised seat at rest 1 m above the equilibrium, Pa/m (dv/dt = 0)."""
        return float(-self.A[1, 0] / self.A[1, 2])


_CACHE: dict[str, LQRDesign] = {}


def design_lqr(params) -> LQRDesign:
    """LQR gain and Kalman observer for ``params`` (``lqr.*`` weights), on the seat linearised as
    :func:`pneuseat.linearize.linearize` does (friction removed, the valve's kink weighted), with the paper's rigid
    operator and an ideal valve whatever ``params`` say (the rest is unmodelled dynamics for the design)."""
    key = params.tree.model_dump_json()
    if key not in _CACHE:  # one design per parameter set (a batch builds a record per run)
        if len(_CACHE) > 64:
            _CACHE.clear()
        _CACHE[key] = _design(params)
    return _CACHE[key]


def _design(params) -> LQRDesign:
    from scipy.linalg import solve_continuous_are

    from ..linearize import design_plant
    from ..layout import X_P, X_V, X_Y

    s, plant = design_plant(params)
    idx = [s.plant.index(i) for i in (X_Y, X_V, X_P)]
    A = plant.A[np.ix_(idx, idx)]
    Bu = plant.Bu[idx]
    Ba = plant.B[idx]
    Ca = plant.C[idx]
    w = params.lqr
    sc = np.array([1e-3, 1e-2, 1e3])  # small weights on every state (1 mm, 10 mm/s, 10 mbar ~ cost 1e-6 each)
    Q = w.acceleration_weight * np.outer(Ca, Ca) + np.diag([w.stroke_weight, 0.0, 0.0]) + 1e-6 * np.diag(1 / sc ** 2)
    R = float(w.command_weight)
    Cm = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    dt = 1e-3  # the noise levels are r.m.s. over a 1 kHz sample rate: intensity sigma^2 dt
    # process noise: the floor, and an error of the model's dp/dt (valve, air-flow and heat-flow errors): without
    # it the air mass the observer thinks the chamber holds is never corrected (a zero observer pole) and drifts
    W = w.floor_noise * np.outer(Ba, Ba) + np.diag([0.0, 0.0, PRESSURE_RATE_NOISE])
    sigma = np.array([w.stroke_noise, w.pressure_noise])
    # the measurements in units of their noise (V = dt I): the Riccati equation stays well conditioned for any
    # noise levels, 1 um or 1 m alike
    Cs = Cm / sigma[:, None]
    why = "a gain or observer gain that is not finite"
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            X = solve_continuous_are(A, Bu.reshape(-1, 1), Q, np.array([[R]]))
            Y = solve_continuous_are(A.T, Cs.T, W, dt * np.eye(2))
            K = (Bu @ X) / R
            L = Y @ Cs.T / dt / sigma[None, :]
        ok = bool(np.all(np.isfinite(K)) and np.all(np.isfinite(L)))
    except (ValueError, np.linalg.LinAlgError) as exc:
        ok, why = False, str(exc)
    if not ok:
        from ..errors import InputError

        raise InputError(f"the LQR design has no solution for lqr = {w.model_dump()} ({why}); keep the weights "
                         "and noise levels within a few decades of the shipped ones")
    return LQRDesign(A, Bu, Ba, Ca, Q, R, K, L, Cm)
