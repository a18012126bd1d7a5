"""Skyhook damping from the accelerometer under the cushion (Fig 3): a force against the seat's absolute velocity."""

from .._jit import kernel
from ..layout import P_PEQ, P_SKY_C, P_SKY_FP, P_SKY_KPI, P_SKY_KY, P_UCLOSED, P_Y0, P_YREF


@kernel
def velocity_filter_rates(a, w1, w2, wh):
    """(dw1/dt, dw2/dt) of the absolute-velocity estimate v = w2 from the measured acceleration a, 1/s.

    V(s) = s / (s + wh)^2 A(s): the integral 1/s of the acceleration through a second-order high-pass
    s^2 / (s + wh)^2, so a constant offset of the accelerometer (or of gravity on a tilted machine) leaves no
    drift in the velocity. Realised as w1' = w2, w2' = a - wh^2 w1 - 2 wh w2.
    """
    return w2, a - wh * wh * w1 - 2.0 * wh * w2


@kernel
def skyhook_command(v_abs, y_m, p_m, P):
    """u = u_closed + k_p (p_d - p), V, with the pressure p_d that makes the seat force F = -c_sky v_abs +
    k_ride (y_ref - y) above the weight: p_d = p_eq + (n/A) F.

    The flow valve integrates its command into pressure, so the skyhook force (Karnopp's damper to a fixed
    "sky") is made by an inner proportional pressure loop: a command proportional to the absolute velocity
    itself would make a spring to the sky instead, and the seat would ride with the floor near that spring's
    frequency. The ride-height stiffness k_ride keeps the seat centred (the pressure loop removes the air
    spring's own stiffness).
    """
    force = -P[P_SKY_C] * v_abs + P[P_SKY_KY] * ((P[P_YREF] - P[P_Y0]) - y_m)
    return P[P_UCLOSED] + P[P_SKY_KPI] * (P[P_PEQ] + P[P_SKY_FP] * force - p_m)
