"""PDD^2 regulator on the relative motion (paper eq 13) with the ride-height term eq 13 lacks."""

from .._jit import kernel
from ..layout import P_K1, P_K2, P_K3, P_KLEVEL, P_YREF


@kernel
def pdd2_command(y, dy, ddy, P):
    """u = K1 d2y/dt2 + K2 dy/dt + K3 (eq 13) + K_level (y_ref - y), V.

    Through a flow-controlled valve the pressure integrates the command, so K1 (acceleration) acts as damping and
    K2 (velocity) as a stiffness change. Eq 13 has no position term: on its own the seat drifts to an end stop, so
    pneuseat adds a slow ride-height term K_level (y_ref - y) (``pdd2.k_level``; 0 gives eq 13 as printed).
    """
    return P[P_K1] * ddy + P[P_K2] * dy + P[P_K3] + P[P_KLEVEL] * (P[P_YREF] - y)
