"""The signals at the output samples, computed after the integration, in parallel.

The integrator keeps, at each output sample, only the state and the discrete state (friction mode, controller
on, mass, held command, valve region): with those the right-hand side is a pure function of the sample, so all
samples are independent and go to the cores together, instead of one right-hand side per sample inside the
sequential step loop.

Two passes: :func:`sample_signals` fills every signal but the port mass flows (the mechanics, the valve command,
the chamber volume: about half the cost of a right-hand side); :func:`sample_flows` adds the four mass flows when
they are asked for. :func:`count_flags` then counts the end-stop contacts and operator separations
(d2q/dt2 < -g) over the samples in time order.
"""

import numpy as np
from numba import njit, prange

from ..layout import N_D, A_CONTACT, A_MDOT_EXH, A_MDOT_IN, A_MDOT_OUT, A_MDOT_SUP, A_QACC, N_AUX, P_GACC
from ..model import rhs, signals
from .dopri import I_HITS, I_INVALID, I_NRHS, I_SEP

#: aux columns :func:`sample_signals` leaves out (NaN) and :func:`sample_flows` fills
FLOW_COLUMNS = (A_MDOT_IN, A_MDOT_OUT, A_MDOT_SUP, A_MDOT_EXH)


@njit(cache=True)
def _full_d(kept):
    """A whole discrete state from its kept part (the controller memory, which no output signal reads, zero)."""
    d = np.zeros(N_D)
    for j in range(kept.size):
        d[j] = kept[j]
    return d


@njit(cache=True, parallel=True)
def sample_signals(t0, dt_out, out_x, out_d, P, out_aux, n):
    """Fill ``out_aux[:n]``, all but the mass-flow columns (NaN), from the samples ``out_x[:n]``, ``out_d[:n]``
    taken every ``dt_out`` from ``t0``: the same values :func:`~pneuseat.model.rhs` gives."""
    for i in prange(n):
        aux = np.empty(N_AUX)
        # the kept discrete state is enough: signals reads no controller memory (a sampled controller's held
        # command is kept; its held measurements are read by the controller's rates, in rhs, only)
        signals(t0 + i * dt_out, out_x[i], out_d[i], P, aux)
        for j in range(N_AUX):
            out_aux[i, j] = aux[j]
        out_aux[i, A_MDOT_IN] = np.nan
        out_aux[i, A_MDOT_OUT] = np.nan
        out_aux[i, A_MDOT_SUP] = np.nan
        out_aux[i, A_MDOT_EXH] = np.nan


@njit(cache=True, parallel=True)
def sample_flows(t0, dt_out, out_x, out_d, P, out_aux, n):
    """Fill the mass-flow columns of ``out_aux[:n]`` (a full right-hand side per sample)."""
    nx = out_x.shape[1]
    for i in prange(n):
        dx = np.empty(nx)
        aux = np.empty(N_AUX)
        rhs(t0 + i * dt_out, out_x[i], _full_d(out_d[i]), P, dx, aux)
        out_aux[i, A_MDOT_IN] = aux[A_MDOT_IN]
        out_aux[i, A_MDOT_OUT] = aux[A_MDOT_OUT]
        out_aux[i, A_MDOT_SUP] = aux[A_MDOT_SUP]
        out_aux[i, A_MDOT_EXH] = aux[A_MDOT_EXH]


@njit(cache=True)
def count_flags(t0, dt_out, out_aux, n, first, P, flag_state, info):
    """Count into ``info`` the end-stop hits and separations starting at samples ``first..n-1``.

    ``flag_state`` (contact, separated) carries what the previous sample showed from one call to the next (a
    chunked run); NaN there: the first counted sample only sets it. Also adds the n samples' evaluations to the
    right-hand-side count.
    """
    info[I_NRHS] += n
    g_acc = P[P_GACC]
    for i in range(first, n):
        contact = 1.0 if out_aux[i, A_CONTACT] != 0.0 else 0.0
        sep = 1.0 if out_aux[i, A_QACC] < -g_acc else 0.0
        if flag_state[0] == flag_state[0]:  # not NaN: a previous sample to compare with
            if contact == 1.0 and flag_state[0] == 0.0:
                info[I_HITS] += 1.0
            if sep == 1.0 and flag_state[1] == 0.0:
                info[I_SEP] += 1.0
                if info[I_INVALID] < 0.0:
                    info[I_INVALID] = t0 + i * dt_out
        flag_state[0] = contact
        flag_state[1] = sep
