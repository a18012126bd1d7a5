"""One simulation: parameters + controller + excitation -> :class:`~pneuseat.solve.result.Result`."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..excitation import Tabulated, as_excitation
from ..layout import D_MODE, N_AUX, N_D_OUT
from ..params import as_params
from ..solve.dopri import I_INVALID, I_NOUT, I_STATUS, N_INFO, N_STEADY, N_STEADY_OUT, integrate, sampler_arg
from ..solve.options import SolverOptions
from ..solve.output import scan_samples
from ..solve.record import initial_state, state_scale
from ..solve.result import Result
from .common import check_times, check_tolerance, run_record, solver_error, with_amplitude

#: the largest time series simulate() keeps, GiB (state, discrete state and signals at every sample)
MAX_KEPT_GIB = 8.0


def simulate(
    params="paper",
    controller: str = "pid",
    excitation=None,
    duration: float = 20.0,
    on_at: float = 0.0,
    mass_step: tuple[float, float] | None = None,
    options: SolverOptions | None = None,
    command: Tabulated | None = None,
) -> Result:
    """Simulate the seat for ``duration`` seconds and return the sampled signals.

    Parameters
    ----------
    params : ParameterSet, name or path
        Parameter set (``"paper"`` by default), or a TOML file overriding any subset of it.
    controller : str
        One of :data:`pneuseat.CONTROLLERS`: ``"passive"`` (valve shut), ``"pid"`` (pressure PID, paper sec. 4),
        ``"pdd2"`` (eq 13), ``"skyhook"``, ``"lqr"``, ``"selftuning"`` (docs/controllers.md), or ``"command"``: the
        valve follows ``command``.
    excitation : Sine, Tabulated, FloorFunction, callable or None
        Floor motion; ``None`` keeps the floor at rest.
    duration : float
        Simulated time, s.
    on_at : float
        Time at which the controller switches on, s (the paper's Fig 4 uses 5 s); before it the valve is shut.
    mass_step : (time, mass) or None
        Step the operator's mass to ``mass`` kg at ``time`` s (overrides ``seat.mass_step_time`` and
        ``seat.mass_after_step``).
    options : SolverOptions
        Tolerances, output rate and step budget.
    command : Tabulated or None
        The recorded valve command u(t), V (``Tabulated(t, u)``, linear between samples, covering on_at to the
        end of the run), for ``controller="command"`` only: from ``on_at`` it drives the valve, saturated to the
        valve's range (docs/controllers.md, "command").

    Examples
    --------
    The paper's Fig 4 run, shortened: a 2 Hz sine floor, the PID switched on at 2 s.

    >>> import numpy as np
    >>> import pneuseat as ps
    >>> res = ps.simulate("paper", "pid", ps.Sine(freq_hz=2.0, accel_amp=1.0), duration=4.0, on_at=2.0)
    >>> z = res["z"][res.t > 1.0]  # floor displacement after the 1 s ramp-in, m
    >>> print(f"{(z.max() - z.min()) / 2 * 1e3:.2f} mm")  # its amplitude: 1 m/s^2 / (4 pi rad/s)^2 = 6.33 mm
    6.33 mm
    >>> res["q_acc"].shape == res.t.shape  # the operator's acceleration, m/s^2, one value per sample
    True
    """
    params = as_params(params)
    exc = as_excitation(excitation)
    opts = options or SolverOptions()
    duration, on_at = check_times(duration, on_at, controller)
    exc = with_amplitude(exc, params)
    if mass_step is not None:
        try:
            t_step, m_step = (float(v) for v in mass_step)
        except (TypeError, ValueError):
            raise InputError(f"mass_step = {mass_step!r} must be a pair (time in s, mass in kg)") from None
        params = params.replace(
            {"seat.mass_step_time": t_step, "seat.mass_after_step": m_step}, source="simulate(mass_step=...)"
        )
    check_tolerance(params, opts)
    rec, eq = run_record(params, controller, exc, duration, on_at, command)
    x0, d0 = initial_state(params, eq)
    dt_out = 1.0 / opts.output_rate
    n_out = int(math.floor(duration / dt_out + 1e-9)) + 1
    gib = n_out * (x0.size + N_D_OUT + N_AUX) * 8 / 2**30
    if gib > MAX_KEPT_GIB:
        raise InputError(
            f"duration = {duration:g} s at output_rate = {opts.output_rate:g} /s keeps {n_out:,} samples "
            f"({gib:.1f} GiB, more than {MAX_KEPT_GIB:g} GiB): lower SolverOptions.output_rate, or use "
            "simulate_streamed, which keeps running metrics only"
        )
    out_x = np.empty((n_out, x0.size))
    out_d = np.empty((n_out, N_D_OUT))
    info = np.zeros(N_INFO)
    x_fail = np.zeros(x0.size)
    integrate(
        x0,
        d0,
        rec,
        0.0,
        float(duration),
        dt_out,
        opts.rtol,
        opts.atol,
        state_scale(params, eq, controller),
        opts.h_max,
        opts.probe_dt,
        opts.max_steps,
        out_x,
        out_d,
        info,
        x_fail,
        np.zeros(N_STEADY),
        np.zeros(N_STEADY_OUT),
        sampler_arg(rec),
    )
    if info[I_STATUS] != 0:
        raise solver_error(info, x_fail, params)
    n = int(info[I_NOUT])
    q_acc = np.empty(n)
    scan_samples(0.0, dt_out, out_x, out_d, rec, n, np.full(2, np.nan), info, q_acc, np.empty(N_AUX))
    return Result(
        t=dt_out * np.arange(n),
        x=out_x[:n],
        q_acc=q_acc,
        mode=out_d[:n, D_MODE],
        info=info.copy(),
        samples=(0.0, dt_out, out_x[:n], out_d[:n], rec),
        params=params,
        controller=controller,
        excitation=exc,
        on_at=float(on_at),
        equilibrium=eq,
        invalid_from=float(info[I_INVALID]) if info[I_INVALID] >= 0 else None,
    )
