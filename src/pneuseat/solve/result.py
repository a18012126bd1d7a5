"""The result of one simulation: named signals in SI units, the run's flags and counters."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..equilibrium import Equilibrium
from ..hardware import component_states, state_columns
from ..layout import (
    A_BODYACC,
    A_F,
    A_FCUSH,
    A_FDAMP,
    A_FRAMEACC,
    A_FSEAT,
    A_FSTOP,
    A_FT,
    A_MDOT_EXH,
    A_MDOT_IN,
    A_MDOT_OUT,
    A_MDOT_SUP,
    A_MHAT,
    A_PSUP,
    A_QACC,
    A_S,
    A_U,
    A_URAW,
    A_UV,
    A_VOL,
    A_YACC,
    A_Z,
    A_ZACC,
    A_ZVEL,
    X_CUSH,
    X_HIN,
    X_HOUT,
    X_MIN,
    X_MOUT,
    X_P,
    X_Q,
    X_T,
    X_V,
    X_W,
    X_Y,
)
from ..params import ParameterSet
from .dopri import I_HITS, I_NACC, I_NEVENT, I_NPROBE, I_NREJ, I_NRHS, I_SEP

#: Signal name -> (unit, meaning). The columns of :meth:`Result.to_dataframe`, in order.
SIGNALS = {
    "t": ("s", "time"),
    "z": ("m", "floor displacement"),
    "z_vel": ("m/s", "floor velocity"),
    "z_acc": ("m/s^2", "floor acceleration"),
    "y": ("m", "seat height above the floor (eq 2)"),
    "y_vel": ("m/s", "seat velocity relative to the floor"),
    "y_acc": ("m/s^2", "seat acceleration relative to the floor"),
    "s": ("m", "cylinder length"),
    "q_acc": (
        "m/s^2",
        "operator (absolute) acceleration d2q/dt2 (eq 1) at the seat surface (biodynamic model: "
        "of the seat-contact mass m0)",
    ),
    "frame_acc": ("m/s^2", "seat frame's absolute acceleration (equals q_acc when operator.model = rigid)"),
    "cushion_w": (
        "m",
        "operator's compression of the seat cushion from its static position (cushion and biodynamic models)",
    ),
    "F_cushion": ("N", "cushion force on the operator above the static weight (cushion and biodynamic models)"),
    "body_acc": (
        "m/s^2",
        "absolute acceleration of the operator's moving body mass m1 (biodynamic model; equals q_acc otherwise)",
    ),
    "p": ("Pa", "chamber pressure, absolute"),
    "T": ("K", "chamber temperature"),
    "V": ("m^3", "chamber volume"),
    "M": ("kg", "air mass in the chamber, p V/(R T)"),
    "mdot_in": ("kg/s", "air mass flow into the chamber"),
    "mdot_out": ("kg/s", "air mass flow out of the chamber"),
    "mdot_supply": ("kg/s", "signed flow into the chamber through the supply port"),
    "mdot_exhaust": ("kg/s", "signed flow into the chamber through the exhaust port"),
    "p_supply": ("Pa", "supply pressure at the valve's supply port, absolute (constant p_0 for an ideal supply)"),
    "F_damper": (
        "N",
        "hydraulic damper force, positive extends: along the cylinder, or on the seat when damper.mount = "
        "vertical (0 without a damper)",
    ),
    "u": ("V", "valve command voltage"),
    "u_raw": ("V", "controller output before saturation to the valve's range"),
    "u_spool": ("V", "valve spool position, as the command it follows (equals u without valve dynamics)"),
    "mass_estimate": (
        "kg",
        "the self-tuning regulator's estimate of the suspended mass (other controllers: the nominal seat.mass)",
    ),
    "F": ("N", "actuator force along the cylinder (eq 5)"),
    "F_friction": ("N", "seal friction F_T (eqs 10-12)"),
    "F_stop": ("N", "end-stop bumper force"),
    "F_seat": ("N", "vertical force of the mechanism on the seat"),
    "mode": ("-", "friction mode: 0 stick, +1/-1 slip extending/retracting, 2 literal eq 10"),
    "air_in": ("kg", "cumulative air mass into the chamber"),
    "air_out": ("kg", "cumulative air mass out of the chamber"),
    "enthalpy_in": ("J", "cumulative enthalpy carried in"),
    "enthalpy_out": ("J", "cumulative enthalpy carried out"),
    "work": ("J", "cumulative work of the air on the piston, integral p dV"),
    "heat": ("J", "cumulative heat into the air"),
}


@dataclass(eq=False)
class Result:
    """Signals sampled at a fixed rate, with flags.

    The auxiliary signals (forces, accelerations, valve command, ...) are computed from ``samples`` (t0, dt,
    states, discrete states, record) on the first request of one of them (:attr:`aux_partial`), the port mass
    flows on the first request of one of those (:attr:`aux`); the operator's acceleration ``q_acc`` comes with
    the run.

    ``invalid_from`` is the first time the operator's downward acceleration exceeded g (the paper's condition
    for leaving the seat): the model is not valid after it. ``end_stop_hits`` counts the bumper contacts,
    ``separation_events`` the times the operator would leave the seat.

    Examples
    --------
    >>> import pneuseat as ps
    >>> res = ps.simulate("paper", "passive", ps.Sine(freq_hz=2.0, accel_amp=1.0), duration=3.0)
    >>> res.t.size  # 3 s at the default output rate of 1000 samples/s, both ends included
    3001
    >>> print(f"{res['z_acc'][res.t > 1.0].max():.3f} m/s^2")  # the floor's amplitude as asked, after the 1 s ramp
    1.000 m/s^2
    >>> print(res.end_stop_hits, res.invalid_from)  # a gentle run: no bumper contact, valid throughout
    0 None
    """

    t: np.ndarray
    x: np.ndarray
    mode: np.ndarray
    info: np.ndarray
    params: ParameterSet
    controller: str
    excitation: object
    on_at: float
    equilibrium: Equilibrium
    invalid_from: float | None = None
    samples: tuple | None = field(default=None, repr=False)
    q_acc: np.ndarray | None = field(default=None, repr=False)
    _aux: np.ndarray | None = field(default=None, repr=False)
    _flows: bool = field(default=False, repr=False)
    _signals: dict = field(default_factory=dict, repr=False)

    @property
    def aux_partial(self) -> np.ndarray:
        """The auxiliary signals at the samples (columns: :mod:`pneuseat.layout`) without the port mass flows
        (NaN there), computed on the first request (half a right-hand side per sample)."""
        if self._aux is None:
            from ..layout import N_AUX
            from .output import sample_signals

            assert self.samples is not None, "a result without its samples has no signals but q_acc"
            t0, dt, xs, ds, rec = self.samples
            self._aux = np.empty((xs.shape[0], N_AUX))
            sample_signals(t0, dt, xs, ds, rec, self._aux, xs.shape[0])
        return self._aux

    @property
    def aux(self) -> np.ndarray:
        """Every auxiliary signal at the samples (columns: :mod:`pneuseat.layout`), the port mass flows
        included (computed on the first request: a right-hand side per sample)."""
        aux = self.aux_partial
        if not self._flows:
            from .output import sample_flows

            assert self.samples is not None
            t0, dt, xs, ds, rec = self.samples
            sample_flows(t0, dt, xs, ds, rec, aux, xs.shape[0])
            self._flows = True
        return aux

    @property
    def end_stop_hits(self) -> int:
        """Number of new end-stop contacts during the run."""
        return int(self.info[I_HITS])

    @property
    def separation_events(self) -> int:
        """Number of times the operator's downward acceleration crossed g (d2q/dt2 < -g)."""
        return int(self.info[I_SEP])

    @property
    def stats(self) -> dict:
        """Solver counters: right-hand-side evaluations (steps, event location and the output samples' signals),
        accepted/rejected steps, located mode switches, guard probes (the cheap partial evaluations at the output
        samples inside a step that look for a mode switch between step ends)."""
        return {
            "rhs_evaluations": int(self.info[I_NRHS]),
            "accepted_steps": int(self.info[I_NACC]),
            "rejected_steps": int(self.info[I_NREJ]),
            "mode_switches": int(self.info[I_NEVENT]),
            "guard_probes": int(self.info[I_NPROBE]),
        }

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signal(name)

    def component_signals(self) -> dict[str, tuple[str, str]]:
        """Signal name -> (unit, meaning) of the states the set's hardware components add (a hose's segment
        pressures, a reservoir's or a tank's pressure, ...); none for the paper's seat."""
        return {s.name: (s.unit, s.meaning) for s in component_states(self.params, self.equilibrium)}

    def signal(self, name: str) -> np.ndarray:
        """One signal by its name (see :data:`SIGNALS` and :meth:`component_signals`)."""
        if name not in SIGNALS:
            columns = state_columns(self.params, self.equilibrium)
            if name in columns:
                return self.x[:, columns[name]]
            valid = ", ".join([*SIGNALS, *columns])
            raise KeyError(f"unknown signal {name!r}; valid: {valid}")
        if name not in self._signals:
            self._signals[name] = self._compute(name)
        return self._signals[name]

    def _compute(self, name: str) -> np.ndarray:
        x = self.x
        a = None  # an auxiliary signal: computed on request (below)
        cols = {
            "z": (a, A_Z),
            "z_vel": (a, A_ZVEL),
            "z_acc": (a, A_ZACC),
            "y_vel": (x, X_V),
            "y_acc": (a, A_YACC),
            "s": (a, A_S),
            "q_acc": (a, A_QACC),
            "frame_acc": (a, A_FRAMEACC),
            "cushion_w": (x, X_CUSH),
            "F_cushion": (a, A_FCUSH),
            "body_acc": (a, A_BODYACC),
            "p": (x, X_P),
            "T": (x, X_T),
            "V": (a, A_VOL),
            "mdot_in": (a, A_MDOT_IN),
            "mdot_out": (a, A_MDOT_OUT),
            "mdot_supply": (a, A_MDOT_SUP),
            "mdot_exhaust": (a, A_MDOT_EXH),
            "p_supply": (a, A_PSUP),
            "F_damper": (a, A_FDAMP),
            "u": (a, A_U),
            "u_raw": (a, A_URAW),
            "F": (a, A_F),
            "u_spool": (a, A_UV),
            "mass_estimate": (a, A_MHAT),
            "F_friction": (a, A_FT),
            "F_stop": (a, A_FSTOP),
            "F_seat": (a, A_FSEAT),
            "air_in": (x, X_MIN),
            "air_out": (x, X_MOUT),
            "enthalpy_in": (x, X_HIN),
            "enthalpy_out": (x, X_HOUT),
            "work": (x, X_W),
            "heat": (x, X_Q),
        }
        if name == "t":
            return self.t
        if name == "y":
            return self.equilibrium.y + x[:, X_Y]
        if name == "mode":
            return self.mode
        if name == "q_acc" and self.q_acc is not None:
            return self.q_acc
        if name == "M":
            return x[:, X_P] * self.signal("V") / (self.params.air.gas_constant * x[:, X_T])
        arr, col = cols[name]
        if arr is None:
            arr = self.aux if name.startswith("mdot") else self.aux_partial
        return arr[:, col]

    def to_dataframe(self):
        """All signals as a pandas DataFrame, one column per signal (SI units, see :data:`SIGNALS`).

        Examples
        --------
        >>> import pneuseat as ps
        >>> df = ps.simulate("paper", "pid", ps.Sine(freq_hz=2.0), duration=2.0).to_dataframe()
        >>> list(df.columns[:4]), len(df)  # time (s), floor displacement (m), velocity (m/s), acceleration (m/s^2)
        (['t', 'z', 'z_vel', 'z_acc'], 2001)
        """
        import pandas as pd

        names = [*SIGNALS, *self.component_signals()]
        return pd.DataFrame({name: self.signal(name) for name in names})

    def summary(self) -> dict:
        """Window metrics before and after switch-on (see :func:`pneuseat.analysis.summary.summarize`)."""
        from ..analysis.summary import summarize

        return summarize(self)

    def plot(self, out_dir=None, show: bool = False):
        """Figures like the paper's Figs 4-6; written as PNG into ``out_dir`` when given."""
        from ..plots.timeseries import plot_result

        return plot_result(self, out_dir=out_dir, show=show)
