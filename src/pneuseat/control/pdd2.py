"""PDD^2 regulator on the relative motion (paper eq 13) with its position term, which the printed eq 13 lacks."""

from .._jit import kernel
from ..layout import P_K1, P_K2, P_K3, P_KLEVEL, P_YREF


@kernel
def pdd2_command(y, dy, ddy, P):
    """u = K1 d2y/dt2 + K2 dy/dt + K3 (eq 13) + K_level (y_ref - y), V.

    Through a flow-controlled valve the pressure integrates the command, so K1 (acceleration) acts as damping and
    K2 (velocity) as a stiffness change. Eq 13 as printed has no position term, but a PDD^2 regulator is P + D + D^2
    and the paper says eq 13 becomes a PID with the relative velocity as input, which needs one: the meant law is
    most likely u = K1 d2y/dt2 + K2 dy/dt + K3 y beside the closed position. K_level (y_ref - y) is that term
    (``pdd2.k_level``, the meant K3 = -K_level about the ride height); 0 gives eq 13 as printed, on which the seat
    drifts away from its ride height (docs/model.md).
    """
    return P[P_K1] * ddy + P[P_K2] * dy + P[P_K3] + P[P_KLEVEL] * (P[P_YREF] - y)
