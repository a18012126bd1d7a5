"""Long runs in chunks: memory stays bounded, metrics are accumulated as the samples come.

The integrator continues from chunk to chunk with its full state (continuous state, friction mode, controller
samples), so a chunked run is the same run as an unchunked one; only the kept samples differ.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .. import validate
from ..excitation import Tabulated, as_excitation
from ..layout import D_MODE, N_AUX, N_D_OUT, X_MIN, X_MOUT
from ..params import as_params
from ..solve.dopri import (
    I_HITS,
    I_INVALID,
    I_NACC,
    I_NEVENT,
    I_NOUT,
    I_NPROBE,
    I_NREJ,
    I_NRHS,
    I_SEP,
    I_STATUS,
    N_INFO,
    N_STEADY,
    N_STEADY_OUT,
    integrate,
    sampler_arg,
)
from ..solve.options import SolverOptions
from ..solve.output import count_flags, sample_signals
from ..solve.record import initial_state, state_scale
from ..solve.result import Result
from .common import check_times, check_tolerance, run_record, solver_error, with_amplitude


@dataclass
class RunningMetrics:
    """Accumulates, chunk by chunk, the unweighted metrics of the operator's (``q_acc``) and the floor's
    (``z_acc``) acceleration: r.m.s., VDV = (integral a^4 dt)^(1/4), peak, crest factor; the seat's height range
    and the valve's saturation time. Frequency-weighted comfort metrics plug in the same way (``update(chunk)``).
    ``accelerations=False`` keeps only the height range and the saturation (an evaluation row reads no more)."""

    n: int = 0
    dt: float = 0.0
    sums: dict = field(default_factory=lambda: {k: 0.0 for k in ("q2", "q4", "z2", "z4")})
    peak_q: float = 0.0
    peak_z: float = 0.0
    y_min: float = math.inf
    y_max: float = -math.inf
    saturated: int = 0
    accelerations: bool = True

    def update(self, chunk: Result):
        """Accumulate one chunk of a streamed run."""
        y, u = chunk["y"], chunk["u"]
        self.dt = float(chunk.t[1] - chunk.t[0]) if chunk.t.size > 1 else self.dt
        self.n += y.size
        if self.accelerations:
            q, z = chunk["q_acc"], chunk["z_acc"]
            self.sums["q2"] += float(np.dot(q, q))
            self.sums["q4"] += float(np.sum(q**4))
            self.sums["z2"] += float(np.dot(z, z))
            self.sums["z4"] += float(np.sum(z**4))
            self.peak_q = max(self.peak_q, float(np.abs(q).max()))
            self.peak_z = max(self.peak_z, float(np.abs(z).max()))
        self.y_min = min(self.y_min, float(y.min()))
        self.y_max = max(self.y_max, float(y.max()))
        v = chunk.params.valve
        self.saturated += int(np.count_nonzero((u <= v.u_min + 1e-9) | (u >= v.u_max - 1e-9)))

    def result(self) -> dict:
        """The metrics so far (``{}`` before any sample; without ``accelerations`` only ``y_min``, ``y_max`` and
        ``valve_saturation_fraction``)."""
        if self.n == 0:
            return {}
        if not self.accelerations:
            return {"y_min": self.y_min, "y_max": self.y_max, "valve_saturation_fraction": self.saturated / self.n}
        rq, rz = math.sqrt(self.sums["q2"] / self.n), math.sqrt(self.sums["z2"] / self.n)
        return {
            "q_rms": rq,
            "q_vdv": (self.sums["q4"] * self.dt) ** 0.25,
            "q_peak": self.peak_q,
            "q_crest": self.peak_q / rq if rq > 0 else None,
            "z_rms": rz,
            "z_vdv": (self.sums["z4"] * self.dt) ** 0.25,
            "z_peak": self.peak_z,
            "z_crest": self.peak_z / rz if rz > 0 else None,
            "rms_ratio": rq / rz if rz > 0 else None,
            "y_min": self.y_min,
            "y_max": self.y_max,
            "valve_saturation_fraction": self.saturated / self.n,
        }


@dataclass
class StreamedRun:
    """What a chunked run leaves: the metrics, the flags and counters, the final state; no time series."""

    metrics: dict
    end_stop_hits: int
    separation_events: int
    invalid_from: float | None
    air_in: float
    air_out: float
    stats: dict
    duration: float

    def summary(self) -> dict:
        """The metrics with the flags, the air used (kg, kg/s) and the solver's counters, as one dict."""
        d = dict(self.metrics)
        d.update(
            {
                "end_stop_hits": self.end_stop_hits,
                "separation_events": self.separation_events,
                "invalid_from": self.invalid_from,
                "air_in_kg": self.air_in,
                "air_out_kg": self.air_out,
                "air_in_kg_per_s": self.air_in / self.duration,
                "solver": self.stats,
            }
        )
        return d


def simulate_streamed(
    params,
    controller: str = "pid",
    excitation=None,
    duration: float = 180.0,
    on_at: float = 0.0,
    chunk: float = 10.0,
    options: SolverOptions | None = None,
    consumers: list | None = None,
    progress: Callable[[float, float], None] | None = None,
    command: Tabulated | None = None,
    accelerations: bool = True,
) -> StreamedRun:
    """Simulate ``duration`` seconds in chunks of ``chunk`` seconds, keeping only running metrics.

    Each chunk is handed as a :class:`~pneuseat.solve.result.Result` to every consumer's ``update(chunk)`` (a
    :class:`RunningMetrics` is always one); memory is that of one chunk whatever the duration. The arguments are
    checked as :func:`~pneuseat.run.simulate.simulate` checks them; ``command`` is the recorded valve command of
    ``controller="command"``, as there. ``accelerations=False``: the metrics are only the seat's height range
    and the valve's saturation (:class:`RunningMetrics`), for a caller that weights the accelerations itself.

    Examples
    --------
    A 2 Hz sine floor started without a ramp, 4 s in chunks of 1 s; the floor's r.m.s. and crest factor are a
    sine's, amplitude / sqrt(2) and sqrt(2):

    >>> import pneuseat as ps
    >>> run = ps.simulate_streamed("paper", "pid", ps.Sine(2.0, accel_amp=1.0, ramp_time=0.0), duration=4.0, chunk=1.0)
    >>> print(f"floor r.m.s. {run.metrics['z_rms']:.3f} m/s^2, crest {run.metrics['z_crest']:.3f}")
    floor r.m.s. 0.707 m/s^2, crest 1.414
    >>> run.end_stop_hits, run.invalid_from
    (0, None)
    """
    params = as_params(params)
    exc = as_excitation(excitation)
    opts = options or SolverOptions()
    duration, on_at = check_times(duration, on_at, controller)
    chunk = validate.positive("chunk", chunk, "s")
    exc = with_amplitude(exc, params)
    check_tolerance(params, opts)
    rec, eq = run_record(params, controller, exc, duration, on_at, command)
    x, d = initial_state(params, eq)
    dt_out = 1.0 / opts.output_rate
    per_chunk = max(1, int(round(chunk / dt_out)))
    chunk = per_chunk * dt_out
    running = RunningMetrics(accelerations=accelerations)
    consumers = [running] + list(consumers or [])
    scale = state_scale(params, eq, controller)
    totals = np.zeros(N_INFO)
    invalid = None
    n_total = int(math.floor(duration / dt_out + 1e-9))
    k, i0 = 0, 0
    out_x = np.empty((per_chunk + 1, x.size))
    out_d = np.empty((per_chunk + 1, N_D_OUT))
    out_aux = np.empty((per_chunk + 1, N_AUX))
    flag_state = np.full(2, np.nan)
    info = np.zeros(N_INFO)
    x_fail = np.zeros(x.size)
    steady, steady_out = np.zeros(N_STEADY), np.zeros(N_STEADY_OUT)
    sampler = sampler_arg(rec)
    while i0 < n_total:
        i1 = min(n_total, i0 + per_chunk)
        t0, t1 = i0 * dt_out, i1 * dt_out
        n = i1 - i0 + 1
        integrate(
            x,
            d,
            rec,
            t0,
            t1,
            dt_out,
            opts.rtol,
            opts.atol,
            scale,
            opts.h_max,
            opts.probe_dt,
            opts.max_steps,
            out_x[:n],
            out_d[:n],
            info,
            x_fail,
            steady,
            steady_out,
            sampler,
        )
        if info[I_STATUS] != 0:
            raise solver_error(info, x_fail, params)
        first = 0 if k == 0 else 1  # the chunk's first sample is the previous chunk's last
        m = int(info[I_NOUT])
        sample_signals(t0, dt_out, out_x, out_d, rec, out_aux, m)
        count_flags(t0, dt_out, out_aux, m, first, rec, flag_state, info)
        for j in (I_NRHS, I_NACC, I_NREJ, I_NEVENT, I_HITS, I_SEP, I_NPROBE):
            totals[j] += info[j]
        if invalid is None and info[I_INVALID] >= 0:
            invalid = float(info[I_INVALID])
        part = Result(
            t=t0 + dt_out * np.arange(first, m),
            x=out_x[first:m],
            _aux=out_aux[first:m],
            mode=out_d[first:m, D_MODE],
            info=info.copy(),
            params=params,
            controller=controller,
            samples=(t0 + first * dt_out, dt_out, out_x[first:m], out_d[first:m], rec),
            excitation=exc,
            on_at=float(on_at),
            equilibrium=eq,
        )
        for c in consumers:
            c.update(part)
        if progress is not None:
            progress(t1, duration)
        i0 = i1
        k += 1
    stats = {
        "rhs_evaluations": int(totals[I_NRHS]),
        "accepted_steps": int(totals[I_NACC]),
        "rejected_steps": int(totals[I_NREJ]),
        "mode_switches": int(totals[I_NEVENT]),
        "guard_probes": int(totals[I_NPROBE]),
    }
    return StreamedRun(
        running.result(),
        int(totals[I_HITS]),
        int(totals[I_SEP]),
        invalid,
        float(x[X_MIN]),
        float(x[X_MOUT]),
        stats,
        n_total * dt_out,
    )
