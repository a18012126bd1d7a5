"""Transmissibility of acceleration over frequency (paper Fig 7): nonlinear sine dwells and the linear model."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .analysis.curves import agree_above, isolation_above, resonance
from .control import controller_code
from .errors import InputError
from .linearize import linearize
from .params import as_params
from .run.dwell import DwellOptions, sine_dwells
from .solve.dopri import I_HITS, I_NRHS, I_SEP, R_AC, R_AS, R_CONVERGED, R_RMS, R_TSTOP
from .solve.options import SolverOptions

METHODS = ("nonlinear", "linear", "both")


@dataclass
class Transmissibility:
    """Transmissibility curves at one excitation level. ``curves[c][i]`` is alpha of controller c at freqs_hz[i]:
    first-harmonic operator acceleration amplitude over floor acceleration amplitude. ``rms_curves`` the r.m.s.
    ratio; ``periodic`` whether the dwell reached periodic steady state; ``end_stop_hits``/``separations`` per
    point; ``simulated_s`` and ``rhs_evaluations`` what each dwell cost; ``linear_curves`` the linearised model's
    ``|H|`` (method "linear" or "both")."""

    freqs_hz: np.ndarray
    accel_amp: float | None
    method: str
    curves: dict[str, np.ndarray]
    rms_curves: dict[str, np.ndarray] = field(default_factory=dict)
    phase_deg: dict[str, np.ndarray] = field(default_factory=dict)
    periodic: dict[str, np.ndarray] = field(default_factory=dict)
    end_stop_hits: dict[str, np.ndarray] = field(default_factory=dict)
    separations: dict[str, np.ndarray] = field(default_factory=dict)
    simulated_s: dict[str, np.ndarray] = field(default_factory=dict)
    rhs_evaluations: dict[str, np.ndarray] = field(default_factory=dict)
    linear_curves: dict[str, np.ndarray] | None = None
    poles: dict[str, list[complex]] = field(default_factory=dict)
    levels: list[Transmissibility] = field(default_factory=list)
    disp_amp: float | None = None

    @property
    def controllers(self) -> list[str]:
        """The controllers of the curves, in order."""
        return list(self.curves)

    @property
    def resonance_hz(self) -> dict[str, float]:
        """Controller -> frequency of the curve's maximum, Hz (refined by a parabola through three points)."""
        return {c: resonance(self.freqs_hz, a)[0] for c, a in self.curves.items()}

    @property
    def peak(self) -> dict[str, float]:
        """Controller -> the curve's maximum (refined as ``resonance_hz``)."""
        return {c: resonance(self.freqs_hz, a)[1] for c, a in self.curves.items()}

    @property
    def isolation_above_hz(self) -> dict[str, float | None]:
        """Controller -> frequency above which the curve stays below 1, Hz; None when it ends at or above 1."""
        return {c: isolation_above(self.freqs_hz, a) for c, a in self.curves.items()}

    def peak_reduction(self, active: str = "pid", passive: str = "passive") -> float:
        """Ratio of the passive to the active curve's peak (paper: "nearly twice as effective")."""
        return self.peak[passive] / self.peak[active]

    def agree_above_hz(self, active: str = "pid", passive: str = "passive", rel: float = 0.10) -> float | None:
        """Frequency above which the two curves agree within ``rel`` (paper: "above 6 Hz nearly identical")."""
        return agree_above(self.freqs_hz, self.curves[active], self.curves[passive], rel)

    @property
    def flagged_hz(self) -> dict[str, list[float]]:
        """Per controller, the frequencies whose dwell hit an end stop, let the operator leave the seat or never
        became periodic (``summary()["flagged_hz"]``)."""
        out = {}
        for c in self.curves:
            bad = np.zeros(self.freqs_hz.size, bool)
            for arr, test in (
                (self.end_stop_hits, lambda v: v > 0),
                (self.separations, lambda v: v > 0),
                (self.periodic, lambda v: ~v),
            ):
                if c in arr:
                    bad |= test(arr[c])
            out[c] = [float(f) for f in self.freqs_hz[bad]]
        return out

    def summary(self) -> dict:
        """The derived figures and curves as plain JSON-ready data (metric keys: the registry's names)."""
        d = {
            "accel_amp": self.accel_amp,
            "disp_amp": self.disp_amp,
            "method": self.method,
            "freqs_hz": self.freqs_hz.tolist(),
            "curves": {c: a.tolist() for c, a in self.curves.items()},
            "resonance_hz": self.resonance_hz,
            "peak_transmissibility": self.peak,
            "isolation_above_hz": self.isolation_above_hz,
        }
        if self.linear_curves is not None and self.method == "both":
            d["linear_curves"] = {c: a.tolist() for c, a in self.linear_curves.items()}
        if self.periodic:
            d["flagged_hz"] = self.flagged_hz
        if self.poles:
            d["linear_poles"] = {c: [[p.real, p.imag] for p in ps] for c, ps in self.poles.items()}
        return d

    def to_dataframe(self):
        """Long table: one row per level, controller and frequency."""
        import pandas as pd

        rows = []
        for lev in self.levels or [self]:
            for c, a in lev.curves.items():
                for i, f in enumerate(lev.freqs_hz):
                    row = {
                        "accel_amp": lev.accel_amp,
                        "disp_amp": lev.disp_amp,
                        "controller": c,
                        "freq_hz": f,
                        "alpha": a[i],
                    }
                    for name, arr in (
                        ("alpha_rms", lev.rms_curves),
                        ("phase_deg", lev.phase_deg),
                        ("periodic", lev.periodic),
                        ("end_stop_hits", lev.end_stop_hits),
                        ("separation_events", lev.separations),
                        ("simulated_s", lev.simulated_s),
                        ("alpha_linear", lev.linear_curves or {}),
                    ):
                        if c in arr:
                            row[name] = arr[c][i]
                    rows.append(row)
        return pd.DataFrame(rows)

    def plot(self, path=None, show: bool = False):
        """A Fig 7-style plot (thick: active, thin: passive); saved to ``path`` when given."""
        from .plots.transmissibility import plot_transmissibility

        return plot_transmissibility(self, path=path, show=show)


def _check(controllers, freqs, levels, method):
    if method not in METHODS:
        raise InputError(f"method = {method!r}; choose one of: {', '.join(METHODS)}")
    if isinstance(controllers, str):
        controllers = [c.strip() for c in controllers.split(",") if c.strip()]
    if not controllers:
        raise InputError("controllers: give at least one controller")
    for c in controllers:
        controller_code(c)
    f = np.asarray(freqs, dtype=float).ravel()
    if f.size < 3:
        raise InputError(f"freqs_hz: give at least 3 frequencies; got {f.size}")
    if not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise InputError("freqs_hz must be positive, finite frequencies in Hz")
    if np.any(np.diff(f) <= 0):
        raise InputError("freqs_hz must increase strictly")
    lv = [float(a) for a in np.atleast_1d(levels)]
    for a in lv:
        if not (math.isfinite(a) and a > 0):
            raise InputError(f"accel_amp = {a!r} must be a positive floor acceleration amplitude in m/s^2")
    return list(controllers), f, lv


def _nonlinear(params, controllers, f, level, opts, dwell, progress, chunk, by_displacement=False):
    cases = [(c, fi) for c in controllers for fi in f]
    info, res = sine_dwells(params, cases, level, opts, dwell, progress, chunk, by_displacement)
    out = {k: {} for k in ("alpha", "rms", "phase", "periodic", "hits", "sep", "time", "nrhs")}
    for j, c in enumerate(controllers):
        sl = slice(j * f.size, (j + 1) * f.size)
        ac, as_ = res[sl, R_AC], res[sl, R_AS]
        X = ac - 1j * as_  # phasor of the operator acceleration
        a_floor = level * (2 * np.pi * f) ** 2 if by_displacement else level
        H = X / (1j * a_floor)  # floor acceleration -a sin(wt) has the phasor i a
        out["alpha"][c] = np.abs(H)
        out["phase"][c] = np.degrees(np.angle(H))
        out["rms"][c] = res[sl, R_RMS] / (a_floor / math.sqrt(2))
        out["periodic"][c] = res[sl, R_CONVERGED] > 0
        out["hits"][c] = info[sl, I_HITS].astype(int)
        out["sep"][c] = info[sl, I_SEP].astype(int)
        out["time"][c] = res[sl, R_TSTOP]
        out["nrhs"][c] = info[sl, I_NRHS]
    return out


def transmissibility(
    params="paper",
    controllers: Sequence[str] = ("passive", "pid"),
    freqs_hz=None,
    accel_amp=None,
    method: str = "nonlinear",
    options: SolverOptions | None = None,
    dwell: DwellOptions | None = None,
    progress: Callable[[int, int], None] | None = None,
    chunk: int = 16,
    disp_amp=None,
) -> Transmissibility:
    """Transmissibility of acceleration, operator over floor, for each controller across ``freqs_hz``.

    ``method``: ``"nonlinear"`` (a sine dwell per frequency until periodic, first harmonic over whole periods,
    run as a parallel batch), ``"linear"`` (the linearised model, see :mod:`pneuseat.linearize`) or ``"both"``.
    ``accel_amp`` (m/s^2, default the set's ``excitation.accel_amp``) may be a list: the result is then the first
    level's, with every level in ``.levels``. ``disp_amp`` (m, or a list) instead gives every frequency the same
    floor displacement amplitude (a seat test's constant-stroke sweep; the floor acceleration then grows as
    disp_amp (2 pi f)^2). ``progress(done, total)`` is called between batches.

    Examples
    --------
    The linearised passive seat (``method="nonlinear"`` runs a sine dwell per frequency instead, seconds each):

    >>> import numpy as np
    >>> import pneuseat as ps
    >>> tr = ps.transmissibility("paper", ["passive"], np.linspace(0.1, 10.0, 100), method="linear")
    >>> print(f"{tr.curves['passive'][0]:.2f}")  # far below resonance the seat moves with the floor
    1.00

    A spring and damper between floor and seat transmit exactly 1 at sqrt(2) times the natural frequency, whatever
    the damping:

    >>> f_n = ps.equilibrium(ps.load_params("paper")).f_passive  # Hz
    >>> print(f"{tr.isolation_above_hz['passive']:.2f} Hz, sqrt(2) f_n = {np.sqrt(2) * f_n:.2f} Hz")
    2.86 Hz, sqrt(2) f_n = 2.86 Hz
    """
    params = as_params(params)
    freqs = np.linspace(0.5, 10.0, 40) if freqs_hz is None else freqs_hz
    if disp_amp is not None and accel_amp is not None:
        raise InputError("give accel_amp (m/s^2) or disp_amp (m), not both")
    by_disp = disp_amp is not None
    if by_disp and method != "nonlinear":
        raise InputError("disp_amp sweeps are nonlinear sine dwells: use method='nonlinear'")
    levels = disp_amp if by_disp else (params.excitation.accel_amp if accel_amp is None else accel_amp)
    controllers, f, lv = _check(controllers, freqs, levels, method)
    opts = options or SolverOptions()
    dwell = dwell or DwellOptions()
    lin, poles = None, {}
    if method in ("linear", "both"):
        lin = {}
        for c in controllers:
            lm = linearize(params, c)
            lin[c] = lm.transmissibility(f)
            poles[c] = list(lm.poles)
    results = []
    total = len(controllers) * f.size * (len(lv) if method != "linear" else 0)
    done_before = 0
    for level in lv:
        if method == "linear":
            results.append(Transmissibility(f, level, method, dict(lin), linear_curves=dict(lin), poles=poles))
            continue

        def prog(done, n, base=done_before):
            if progress is not None:
                progress(base + done, total)

        nl = _nonlinear(params, controllers, f, level, opts, dwell, prog, chunk, by_disp)
        done_before += len(controllers) * f.size
        results.append(
            Transmissibility(
                f,
                None if by_disp else level,
                method,
                nl["alpha"],
                nl["rms"],
                nl["phase"],
                nl["periodic"],
                nl["hits"],
                nl["sep"],
                nl["time"],
                nl["nrhs"],
                dict(lin) if lin is not None else None,
                poles,
                disp_amp=level if by_disp else None,
            )
        )
    first = results[0]
    if len(results) > 1:
        first.levels = results
    return first
