"""PID regulator on the chamber's gauge pressure (paper section 4: the regulator finally chosen)."""

from .._jit import kernel
from ..layout import P_KD, P_KI, P_KP, P_PEQ, P_TAUD, P_TAW, P_UCLOSED


@kernel
def pid_command(p, ci, cf, pset, P):
    """Unsaturated command u = u_closed + Kp e + Ki I + Kd de/dt, V, with e = (p_set - p_A) - (p - p_A).

    The error is on the gauge pressure p - p_A against its set-point (the equilibrium gauge pressure plus
    ``pid.setpoint_offset``); de/dt = -dp/dt is taken from a first-order low-pass of p (state ``cf``: the low-passed p
    minus the equilibrium pressure, so that every controller state starts at 0), so the
    command never needs dp/dt, which would close an algebraic loop through the valve. ``pset`` is the set-point,
    Pa: ``P[P_PSET]``, moved by the levelling loop when it is on.
    """
    e = pset - p
    de = -(p - P[P_PEQ] - cf) / P[P_TAUD]
    return P[P_UCLOSED] + P[P_KP] * e + P[P_KI] * ci + P[P_KD] * de


@kernel
def pid_rates(p, cf, u_raw, u_sat, pset, P):
    """(dI/dt, d(filter)/dt): integral of the error with back-calculation anti-windup, and the low-pass of p.

    dI/dt = e + (u_sat - u_raw)/(Ki T_aw): while the valve command is saturated the integrator is pulled back
    with the tracking time T_aw instead of winding up.
    """
    e = pset - p
    dci = 0.0
    if P[P_KI] != 0.0:
        dci = e + (u_sat - u_raw) / (P[P_KI] * P[P_TAW])
    # the filter feeds only the derivative term: without one (Kd = 0) it is held, which keeps its fast pole
    # (-1/tau_d) out of the dynamics; an explicit integrator would otherwise have to step within its stability
    dcf = (p - P[P_PEQ] - cf) / P[P_TAUD] if P[P_KD] != 0.0 else 0.0
    return dci, dcf
