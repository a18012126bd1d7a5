"""Solver options, passed explicitly (there are no global defaults that change results)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError


@dataclass(frozen=True)
class SolverOptions:
    """Tolerances and limits of the compiled integrator.

    rtol, atol: relative tolerance and absolute tolerance *relative to each state's typical magnitude* (travel,
    1 m/s, supply pressure, supply temperature). output_rate: samples per second kept in the result. h_max: the
    largest step, s. probe_dt: the largest spacing of the guard probes inside a step that the bounds of its dense
    output do not clear of mode switches, s (a stick or valve excursion shorter than that between two probes can
    be missed). max_steps: step budget; a run that exhausts it stops with a clear error.

    Examples
    --------
    >>> import pneuseat as ps
    >>> opts = ps.SolverOptions(output_rate=200.0)  # samples/s kept in the result
    >>> res = ps.simulate("paper", "pid", ps.Sine(freq_hz=2.0), duration=2.0, options=opts)
    >>> res.t.size, float(res.t[1])  # 2 s at 200 samples/s and both ends; spacing in s
    (401, 0.005)
    >>> opts.tighter().rtol  # both tolerances times 0.01, for a convergence check
    1e-08
    """

    rtol: float = 1e-6
    atol: float = 1e-6
    output_rate: float = 1000.0
    h_max: float = 0.02
    probe_dt: float = 1e-3
    max_steps: int = 20_000_000

    def __post_init__(self):
        for name, lo, hi in (
            ("rtol", 1e-13, 0.1),
            ("atol", 1e-14, 0.1),
            ("output_rate", 1.0, 1e6),
            ("h_max", 1e-7, 1.0),
            ("probe_dt", 1e-7, 1.0),
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
                raise InputError(f"SolverOptions: {name} = {v!r} must be within [{lo:g}, {hi:g}]")
        if not (isinstance(self.max_steps, int) and self.max_steps > 0):
            raise InputError(f"SolverOptions: max_steps = {self.max_steps!r} must be a positive integer")

    def tighter(self, factor: float = 0.01) -> SolverOptions:
        """The same options with both tolerances multiplied by ``factor``."""
        return SolverOptions(
            self.rtol * factor, self.atol * factor, self.output_rate, self.h_max, self.probe_dt, self.max_steps
        )
