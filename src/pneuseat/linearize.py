"""The model linearised about its static equilibrium: a state-space system for the frequency domain.

What the paper did in Mathcad. The Jacobian of the compiled right-hand side is taken by central differences at
the equilibrium, with the controller's states included. Two choices are needed and stated:

* **Friction removed.** Coulomb friction (seal, eqs 10-12, and sliding pairs, eq 3) has no derivative at rest;
  it is set to zero (``friction.*`` and ``mechanism.mu``). The viscous term k of eq 5 stays.
* **The valve's closed position is a kink.** At 5 V the supply side sees p_0 against p and the exhaust side p
  against p_A, so dM/du differs on the two sides (2.3 : 1 here) and the Jacobian of an active seat is not defined
  there. The plant is linearised one-sidedly with the command as input, and the loop is closed with a weighted
  gain (:func:`kink_gain_weight`): by default the first-harmonic gain of the kink for the biased sine that keeps
  the net air flow over a period zero, as a periodic steady state must; ``kink="mean"`` takes the plain mean.
A sampled controller is linearised as its continuous counterpart.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .equilibrium import Equilibrium
from .excitation import Rest
from .layout import (X_C2, X_C3, X_LEVF, X_LEVI, X_UV, X_UVD, X_BODY, X_BODYV, X_CUSH, X_CUSHV, A_QACC, A_URAW, D_MODE, D_ON, D_UHELD, EXC_CONST, N_AUX, N_X, P_EXC_KIND, P_EXC_Z, P_TS, X_CF,
                     X_CI, X_P, X_T, X_V, X_Y)
from .model import rhs
from .params import ParameterSet
from .solve.record import build_record, initial_state, state_scale

_STATE_NAMES = {X_Y: "y - y0 [m]", X_V: "dy/dt [m/s]", X_P: "p [Pa]", X_T: "T [K]", X_CI: "PID integral [Pa s]",
                X_CF: "PID pressure filter - p_eq [Pa]",
                X_CUSH: "cushion compression [m]", X_CUSHV: "cushion compression rate [m/s]",
                X_BODY: "body mass relative to the seat contact [m]",
                X_BODYV: "body mass relative velocity [m/s]", X_C2: "observer p - p_eq [Pa]",
                X_C3: "observer T - T_eq [K]", X_LEVF: "levelling filter y_f - y0 [m]",
                X_LEVI: "levelling integral [m s]", X_UV: "valve spool [V]", X_UVD: "valve spool rate [V/s]"}
_CTRL_NAMES = {"skyhook": ("velocity filter w1 [m]", "absolute velocity estimate [m/s]"),
               "selftuning": ("velocity filter w1 [m]", "absolute velocity estimate [m/s]"),
               "lqr": ("observer y - y0 [m]", "observer dy/dt [m/s]")}


def controller_states(params, controller: str) -> list[int]:
    """The state indices of ``controller`` (and of the levelling loop when it is on) in the kernel's x."""
    own = {"pid": [X_CI, X_CF], "skyhook": [X_CI, X_CF], "selftuning": [X_CI, X_CF],
           "lqr": [X_CI, X_CF, X_C2]}.get(controller, [])
    if controller != "passive" and params.levelling.mode == "on":
        own = own + [X_LEVF] + ([X_LEVI] if controller != "pdd2" else [])  # PDD2's loop has no integral
    return own


@dataclass(frozen=True)
class LinearModel:
    """dx/dt = A x + B a_floor, a_operator = C x + D a_floor, about the equilibrium (x: deviations)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    controller: str
    equilibrium: Equilibrium

    @property
    def poles(self) -> np.ndarray:
        """Closed-loop poles, 1/s, sorted by frequency."""
        ev = np.linalg.eigvals(self.A)
        return ev[np.argsort(np.abs(ev))]

    @property
    def zero_poles(self) -> int:
        """Poles at the origin: conserved quantities of the linearisation, not instabilities.

        With the valve shut the air mass and entropy in the chamber are conserved (two zero poles); with a
        controller the chamber temperature at rest has no restoring term (no flow at equilibrium: one).
        """
        p = self.poles
        return int(np.sum(np.abs(p) <= 1e-8 * max(1.0, np.abs(p).max())))

    @property
    def stable(self) -> bool:
        """All poles other than the conserved-quantity zeros in the open left half-plane."""
        p = self.poles
        tol = 1e-8 * max(1.0, np.abs(p).max())
        return bool(np.all((p.real < 0) | (np.abs(p) <= tol)))

    def frequency_response(self, freqs_hz) -> np.ndarray:
        """Complex ratio operator / floor acceleration at the given frequencies."""
        f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
        n = self.A.shape[0]
        out = np.empty(f.size, dtype=complex)
        for i, fi in enumerate(f):
            s = 2j * np.pi * fi
            out[i] = (self.C @ np.linalg.solve(s * np.eye(n) - self.A, self.B)).item() + self.D.item()
        return out

    def transmissibility(self, freqs_hz) -> np.ndarray:
        """|operator / floor acceleration|."""
        return np.abs(self.frequency_response(freqs_hz))

    def to_scipy(self):
        """The system as ``scipy.signal.StateSpace``."""
        from scipy.signal import StateSpace

        return StateSpace(self.A, self.B, self.C, self.D)

    def to_control(self):
        """The system as a python-control ``StateSpace`` (needs the ``control`` package)."""
        try:
            import control
        except ImportError:
            raise ImportError("python-control is not installed: pip install control") from None
        return control.ss(self.A, self.B, self.C, self.D)


def linear_params(params: ParameterSet) -> ParameterSet:
    """The parameter set as linearised: Coulomb friction removed, controller continuous."""
    return params.replace({"friction.f_static": 0.0, "friction.k_static": 0.0, "friction.f_kinetic": 0.0,
                           "friction.k_kinetic": 0.0, "mechanism.mu": 0.0, "control.sample_period": 0.0},
                          source="linearisation")


def kink_gain_weight(ratio: float, rule: str = "zero-net-flow") -> float:
    """Weight w of the supply side in the valve gain k = w k_supply + (1 - w) k_exhaust at the closed position.

    ``"mean"``: w = 1/2, the first-harmonic gain of the kink for a zero-mean sine of the command.
    ``"zero-net-flow"``: in periodic steady state the net air flow over a period is zero, so the command settles
    with a bias toward the weaker side; w is the first-harmonic gain of the kink for the sine whose bias makes the
    mean flow zero (ratio = k_supply/k_exhaust). Equal gains give 1/2 in both rules.
    """
    if rule == "mean" or abs(ratio - 1.0) < 1e-12:
        return 0.5
    if rule != "zero-net-flow":
        raise ValueError(f"kink rule {rule!r}; choose 'mean' or 'zero-net-flow'")
    from scipy.optimize import brentq

    th = np.linspace(0.0, 2 * np.pi, 20001)[:-1]
    s = np.sin(th)

    def g(b):
        u = b + s
        return np.where(u > 0, ratio * u, u)

    b = brentq(lambda b: g(b).mean(), -0.999, 0.999, xtol=1e-12)
    n = 2.0 * np.mean(g(b) * s)  # first-harmonic gain in units of k_exhaust
    return float((n - 1.0) / (ratio - 1.0))


def _freeze_selftuning(controller: str, d: np.ndarray, rec: np.ndarray) -> None:
    """The self-tuning regulator as the linearisation sees it: frozen at the nominal model (the gains of its
    first sample, into ``d``) and continuous, reading the live signals (``rec``'s sample period set to 0)."""
    if controller == "selftuning":
        from .control.selftuning import selftuning_init

        selftuning_init(d, rec)
        rec[P_TS] = 0.0


class _Setup:
    """The record at the equilibrium and the two kernel calls the linearisation differentiates.

    ``plant_f`` evaluates the plant with the valve command held as an input (the controller's gains do not enter
    it); ``ctrl_f`` evaluates the controller's state rates and raw command from a record, so a record with other
    gains (:meth:`with_gains`) reuses everything else.
    """

    def __init__(self, params, controller: str, rel_step: float):
        from .solve.simulate import _as_params

        params = linear_params(_as_params(params))
        rec, eq = build_record(params, controller, Rest(), 1.0, 0.0)
        rec[P_EXC_KIND] = EXC_CONST
        x0, d0 = initial_state(params, eq)
        d0[D_ON] = 1.0
        d0[D_MODE] = 1.0  # slip with zero friction: no stick mode
        op = params.operator
        plant = [X_Y, X_V, X_P, X_T] + ([X_CUSH, X_CUSHV] if op.model in ("cushion", "biodynamic") else [])
        if op.model == "biodynamic" and op.body_moving_fraction > 0.0:
            plant += [X_BODY, X_BODYV]
        vd = params.control.valve_dynamics
        plant += [X_UV] if vd == "first-order" else [X_UV, X_UVD] if vd == "second-order" else []
        self.params, self.controller, self.eq, self.rel_step = params, controller, eq, rel_step
        self.rec, self.x0, self.d0, self.u0 = rec, x0, d0, params.valve.u_closed
        self.plant = plant
        self.ctrl = controller_states(params, controller)
        _freeze_selftuning(controller, d0, rec)
        self.idx = plant + self.ctrl
        self.scale = np.concatenate([state_scale(params, eq, controller), np.ones(N_X)])
        self.scale[self.scale == 0.0] = 1.0  # (step sizes of the Jacobian only)
        self.dx = np.empty(N_X)
        self.aux = np.empty(N_AUX)
        self.held = rec.copy()
        self.held[P_TS] = 1.0  # "sampled" controller: the plant sees the held command d[D_UHELD] as an input

    @property
    def states(self) -> tuple[str, ...]:
        names = dict(_STATE_NAMES)
        if self.controller in _CTRL_NAMES:
            names[X_CI], names[X_CF] = _CTRL_NAMES[self.controller]
        return tuple(names[i] for i in self.idx)

    def plant_f(self, x, a, u):
        self.held[P_EXC_Z] = a
        d = self.d0.copy()
        d[D_UHELD] = u
        rhs(0.0, x, d, self.held, self.dx, self.aux)
        return self.dx[self.plant].copy(), self.aux[A_QACC]

    def ctrl_f(self, x, a, rec=None, d=None):
        rec = self.rec if rec is None else rec
        rec[P_EXC_Z] = a
        rhs(0.0, x, self.d0 if d is None else d, rec, self.dx, self.aux)
        return self.dx[self.ctrl].copy(), self.aux[A_URAW]

    def jac(self, fun, xs_idx, extra):
        cols, outs = [], []
        for col in xs_idx:
            h = self.rel_step * self.scale[col]
            xp, xm = self.x0.copy(), self.x0.copy()
            xp[col] += h
            xm[col] -= h
            fp, qp = fun(xp, *extra)
            fm, qm = fun(xm, *extra)
            cols.append((fp - fm) / (2 * h))
            outs.append((qp - qm) / (2 * h))
        return np.array(cols).T.reshape(-1, len(xs_idx)), np.array(outs)

    def with_gains(self, params: ParameterSet) -> tuple[np.ndarray, np.ndarray]:
        """The record and discrete state of ``params`` for :meth:`ctrl_f`: ``self.params`` (already linearised)
        with other controller parameters, so the plant and the equilibrium are the same. The self-tuning
        regulator's gains are those of its first sample from this record's design parameters."""
        rec, eq = build_record(params, self.controller, Rest(), 1.0, 0.0)
        if eq != self.eq:
            raise ValueError("the parameters change the equilibrium: the plant cannot be reused")
        rec[P_EXC_KIND] = EXC_CONST
        d = self.d0.copy()
        _freeze_selftuning(self.controller, d, rec)
        return rec, d


@dataclass(frozen=True)
class _PlantPart:
    """dx_p/dt = A x_p + B a_floor + Bu du, a_operator = C x_p + D a_floor (the valve command du as an input)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: float
    Bu: np.ndarray
    kink_weight: float
    kink_ratio: float


@dataclass(frozen=True)
class _ControllerPart:
    """dx_c/dt = A x + B a_floor, du = K x + Ka a_floor (x: plant and controller states)."""

    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    Ka: float


def _plant_part(s: _Setup, kink: str) -> _PlantPart:
    x0, u0 = s.x0, s.u0
    App, Cp = s.jac(s.plant_f, s.plant, (0.0, u0))
    ha = 1e-3
    fpa, qpa = s.plant_f(x0, ha, u0)
    fma, qma = s.plant_f(x0, -ha, u0)
    Bpa, Da = (fpa - fma) / (2 * ha), (qpa - qma) / (2 * ha)
    hu = 1e-4
    f0, _ = s.plant_f(x0, 0.0, u0)
    bu_sup = (s.plant_f(x0, 0.0, u0 + hu)[0] - f0) / hu
    bu_exh = (f0 - s.plant_f(x0, 0.0, u0 - hu)[0]) / hu
    ip = s.plant.index(X_P)
    if X_UV in s.plant:
        # with valve dynamics the kink sits at the spool's closed position: that column one-sidedly, weighted
        j = s.plant.index(X_UV)
        h = 1e-4
        xp, xm = x0.copy(), x0.copy()
        xp[X_UV] += h
        xm[X_UV] -= h
        f0, q0 = s.plant_f(x0, 0.0, u0)
        (fp, qp), (fm, qm) = s.plant_f(xp, 0.0, u0), s.plant_f(xm, 0.0, u0)
        col_sup, col_exh = (fp - f0) / h, (f0 - fm) / h
        ratio = col_sup[ip] / col_exh[ip] if col_exh[ip] != 0 else 1.0
        w = kink_gain_weight(ratio, kink)
        App[:, j] = w * col_sup + (1 - w) * col_exh
        Cp[j] = w * (qp - q0) / h + (1 - w) * (q0 - qm) / h
        Bu = bu_sup  # the command drives the spool's dynamics, which have no kink
        return _PlantPart(App, Bpa, Cp, Da, Bu, w, float(ratio))
    ratio = bu_sup[ip] / bu_exh[ip] if bu_exh[ip] != 0 else 1.0
    w = kink_gain_weight(ratio, kink)
    Bu = w * bu_sup + (1 - w) * bu_exh
    return _PlantPart(App, Bpa, Cp, Da, Bu, w, float(ratio))


def _controller_part(s: _Setup, rec=None) -> _ControllerPart:
    """The controller's command and states, linearised (they have no kink): du = K x + Ka a. ``rec``: None (the
    set's own gains) or a (record, discrete state) pair from :meth:`_Setup.with_gains`."""
    n = len(s.idx)
    if s.controller == "passive":
        return _ControllerPart(np.zeros((0, n)), np.zeros(0), np.zeros(n), 0.0)
    f = s.ctrl_f if rec is None else (lambda x, a: s.ctrl_f(x, a, *rec))
    Acx, Kx = s.jac(f, s.idx, (0.0,))
    ha = 1e-3
    fpc, upc = f(s.x0, ha)
    fmc, umc = f(s.x0, -ha)
    Bca, Ka = (fpc - fmc) / (2 * ha), (upc - umc) / (2 * ha)
    return _ControllerPart(Acx, Bca, Kx, Ka)


def _assemble(plant: _PlantPart, ctl: _ControllerPart) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The closed loop's A, B, C, D from the two parts."""
    np_, nc = plant.A.shape[0], ctl.A.shape[0]
    A = np.zeros((np_ + nc, np_ + nc))
    A[:np_, :np_] = plant.A
    A[:np_, :] += np.outer(plant.Bu, ctl.K)
    if nc:
        A[np_:, :] = ctl.A
    B = np.concatenate([plant.B + plant.Bu * ctl.Ka, ctl.B]).reshape(-1, 1)
    C = np.concatenate([plant.C, np.zeros(nc)]).reshape(1, -1)
    D = np.array([[plant.D]])
    return A, B, C, D


def linearize(params: ParameterSet, controller: str = "passive", kink: str = "zero-net-flow",
              rel_step: float = 1e-6) -> LinearModel:
    """Linearise the seat with ``controller`` (switched on) about its static equilibrium.

    The plant is linearised with the valve command as an input, one-sidedly on each side of the closed position;
    the controller's command and states are linearised separately (they have no kink) and the loop is closed with
    the valve gain of the ``kink`` rule (:func:`kink_gain_weight`).
    """
    s = _Setup(params, controller, rel_step)
    A, B, C, D = _assemble(_plant_part(s, kink), _controller_part(s))
    return LinearModel(A, B, C, D, s.states, controller, s.eq)


def design_plant(params: ParameterSet) -> tuple[_Setup, _PlantPart]:
    """The plant a model-based controller (LQR, self-tuning) is designed on: ``params`` linearised as
    :func:`linearize` does (friction removed, the valve's kink weighted), with the paper's rigid operator, an
    ideal valve and no levelling, whatever ``params`` say (the rest is unmodelled dynamics for the design)."""
    base = params.replace({"operator.model": "rigid", "control.valve_dynamics": "none", "levelling.mode": "off"},
                          source="controller design model")
    s = _Setup(base, "passive", 1e-6)
    return s, _plant_part(s, "zero-net-flow")


@dataclass(frozen=True)
class OpenLoop:
    """The loop opened at the valve command: L(s) = C (sI - A)^-1 B + D, in the negative-feedback convention.

    The input is the valve command deviation du entering the plant (V, the valve-kink gain included in B), the
    output minus the command deviation the controller makes of the measurements (V): the loop closes with
    du = -L du, so 1 + L(s) = 0 at the closed-loop poles and the closed loop's state matrix is A - B C
    (:meth:`closed_loop`, equal to :func:`linearize`'s A). States: the plant's, then the controller's.
    Scaling every gain of the controller (the PID's kp, ki, kd; the PDD2's k1, k2, k_level; skyhook's
    pressure_gain: :func:`pneuseat.stability.scale_gains`) by k scales L by k; LQR and self-tuning have no such
    gains (a factor on L is then a valve k times stronger than their design assumed).
    A passive seat has no loop: L = 0 (``has_loop`` False).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    controller: str
    kink_weight: float
    equilibrium: Equilibrium

    @property
    def has_loop(self) -> bool:
        return bool(np.any(self.C != 0.0))

    def __call__(self, s) -> np.ndarray:
        """L(s) at complex s (1/s), vectorised."""
        s = np.asarray(s, dtype=complex)
        flat = s.reshape(-1)
        n = self.A.shape[0]
        M = flat[:, None, None] * np.eye(n) - self.A
        x = np.linalg.solve(M, np.broadcast_to(self.B, (flat.size, n, 1)))
        out = (self.C @ x)[:, 0, 0] + self.D[0, 0]
        return out.reshape(s.shape)

    def frequency_response(self, freqs_hz) -> np.ndarray:
        """L(j 2 pi f) at the given frequencies, Hz."""
        return self(2j * np.pi * np.atleast_1d(np.asarray(freqs_hz, dtype=float)))

    def zeros(self) -> np.ndarray:
        """Finite zeros of L, 1/s (the generalised eigenvalues of the Rosenbrock pencil), sorted by |z|: the
        closed-loop poles approach them as the loop gain grows."""
        from scipy.linalg import eigvals

        if not self.has_loop:
            return np.zeros(0, dtype=complex)
        n = self.A.shape[0]
        M = np.block([[self.A, self.B], [self.C, self.D]])
        N = np.zeros_like(M)
        N[:n, :n] = np.eye(n)
        z = eigvals(M, N)
        z = z[np.isfinite(z) & (np.abs(z) < 1e12)]
        return z[np.argsort(np.abs(z), kind="stable")]

    def closed_loop(self, gain: float = 1.0) -> np.ndarray:
        """State matrix of the loop closed with k L: A - k B C (D = 0 here: the command does not feed through)."""
        return self.A - gain * (self.B @ self.C)

    def to_scipy(self):
        """L as ``scipy.signal.StateSpace``."""
        from scipy.signal import StateSpace

        return StateSpace(self.A, self.B, self.C, self.D)


def open_loop(params: ParameterSet, controller: str = "pid", kink: str = "zero-net-flow",
              rel_step: float = 1e-6) -> OpenLoop:
    """The loop transfer function opened at the valve command (:class:`OpenLoop`), linearised as :func:`linearize`.

    Plant from the command to the measured signals and controller from them back to the command, with the
    valve-kink gain of the ``kink`` rule; ``open_loop(p, c).closed_loop()`` is ``linearize(p, c).A``.
    """
    s = _Setup(params, controller, rel_step)
    return _open_loop(s, _plant_part(s, kink), _controller_part(s))


def _open_loop(s: _Setup, plant: _PlantPart, ctl: _ControllerPart) -> OpenLoop:
    np_, nc = plant.A.shape[0], ctl.A.shape[0]
    A = np.zeros((np_ + nc, np_ + nc))
    A[:np_, :np_] = plant.A
    if nc:
        A[np_:, :] = ctl.A
    B = np.concatenate([plant.Bu, np.zeros(nc)]).reshape(-1, 1)
    C = -np.asarray(ctl.K, dtype=float).reshape(1, -1)
    return OpenLoop(A, B, C, np.zeros((1, 1)), s.states, s.controller, plant.kink_weight, s.eq)
