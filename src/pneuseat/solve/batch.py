"""Many independent runs in one compiled call, spread over the cores with numba's prange.

The same kernel serves the transmissibility sweep (sine dwells to periodic steady state) and any batch of runs
that needs only their final figures: no time series is kept.
"""

import numpy as np
from numba import njit, prange

from ..layout import N_D_OUT
from .dopri import N_INFO, N_STEADY_OUT, integrate


@njit(cache=True, parallel=True)
def dwell_batch(records, x0, d0, t_end, rtol, atol, scale, h_max, probe_dt, max_steps, steady, info_out, steady_out,
                x_out, sampler):
    """Integrate run i from x0[i], d0[i] with record records[i] until t_end[i] or periodic steady state.

    Each run writes its counters to info_out[i], its last-period figures to steady_out[i] and its final state to
    x_out[i]. Runs are independent, so they go to the cores in parallel. ``sampler``:
    :func:`.dopri.sampler_arg` of the records.
    """
    n = records.shape[0]
    nx = x0.shape[1]
    for i in prange(n):
        x = x0[i].copy()
        d = d0[i].copy()
        out_x = np.empty((0, nx))
        out_d = np.empty((0, N_D_OUT))
        info = np.empty(N_INFO)
        x_fail = np.empty(nx)
        res = np.empty(N_STEADY_OUT)
        integrate(x, d, records[i], 0.0, t_end[i], 1.0, rtol, atol, scale[i], h_max, probe_dt, max_steps, out_x, out_d,
                  info, x_fail, steady[i], res, sampler)
        for j in range(N_INFO):
            info_out[i, j] = info[j]
        for j in range(N_STEADY_OUT):
            steady_out[i, j] = res[j]
        for j in range(nx):
            x_out[i, j] = x[j]
