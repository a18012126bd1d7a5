"""The seat with its controller linearised about the static equilibrium: a state-space system for the frequency
domain, and the loop opened at the valve command.

The plant comes from :mod:`pneuseat.linear_plant` (friction removed, the valve's kink weighted, the command an
input). The controller's command and states are linearised here, separately (they have no kink), from the
record of the controller with its designed block (:func:`pneuseat.design.controller_block`), and the loop is
closed with the plant's weighted valve gain. A sampled controller is linearised as its continuous counterpart;
the self-tuning regulator is frozen at its nominal model (the gains of its first sample). A recorded command
(controller ``command``) is an input, not a function of the state: linearised about rest it stays at its
equilibrium value u_closed, so the seat is open loop, as the passive seat (no controller state, no loop).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .control import controller_code
from .control.selftuning import selftuning_init
from .design import controller_block
from .equilibrium import Equilibrium
from .excitation import Rest
from .layout import A_URAW, EXC_CONST, N_AUX, P_EXC_KIND, P_EXC_Z, P_TS, X_C0, X_C1, X_C2, X_C3, X_LEVF, X_LEVI
from .linear_plant import LinearPlant, central_jacobian, linearize_plant, state_names
from .model import rhs
from .params import ParameterSet
from .solve.record import build_record

#: Name and unit of the controller states, per controller (the levelling loop's are the same for all).
CONTROLLER_STATE_NAMES = {
    "pid": {X_C0: "PID integral [Pa s]", X_C1: "PID pressure filter - p_eq [Pa]"},
    "skyhook": {X_C0: "velocity filter w1 [m]", X_C1: "absolute velocity estimate [m/s]"},
    "selftuning": {X_C0: "velocity filter w1 [m]", X_C1: "absolute velocity estimate [m/s]"},
    "lqr": {
        X_C0: "observer y - y0 [m]",
        X_C1: "observer dy/dt [m/s]",
        X_C2: "observer p - p_eq [Pa]",
        X_C3: "observer T - T_eq [K]",
    },
}
LEVELLING_STATE_NAMES = {X_LEVF: "levelling filter y_f - y0 [m]", X_LEVI: "levelling integral [m s]"}


def controller_states(params, controller: str) -> list[int]:
    """The state indices of ``controller`` (and of the levelling loop when it is on) in the kernel's x."""
    own = {"pid": [X_C0, X_C1], "skyhook": [X_C0, X_C1], "selftuning": [X_C0, X_C1], "lqr": [X_C0, X_C1, X_C2]}.get(
        controller, []
    )
    if controller not in ("passive", "command") and params.levelling.mode == "on":
        own = own + [X_LEVF] + ([X_LEVI] if controller != "pdd2" else [])  # PDD2's loop has no integral
    return own


@dataclass(frozen=True)
class LinearController:
    """dx_c/dt = A x + B a_floor, du = K x + Ka a_floor: the controller linearised (x: the plant's and the
    controller's states, in that order; du the command deviation from the closed position, V)."""

    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    Ka: float


class LoopSetup:
    """The plant linearised once (:attr:`plant`) and the controller's record at the same operating point, so that
    the controller can be linearised again with other gains (:meth:`linear_controller`) at the cost of its own
    states only."""

    def __init__(self, params, controller: str, kink: str = "zero-net-flow", rel_step: float = 1e-6):
        controller_code(controller)
        self.plant: LinearPlant = linearize_plant(params, kink, rel_step)
        point = self.plant.point
        self.params: ParameterSet = point.params  # as linearised (friction removed, continuous)
        self.controller = controller
        self.control_states = controller_states(self.params, controller)
        self.states: list[int] = list(self.plant.states) + self.control_states
        self.steps = point.steps(controller)
        self._dx = np.empty(point.x0.size)
        self._aux = np.empty(N_AUX)

    @property
    def equilibrium(self) -> Equilibrium:
        return self.plant.equilibrium

    @property
    def names(self) -> tuple[str, ...]:
        names = {**state_names(self.params), **CONTROLLER_STATE_NAMES.get(self.controller, {}), **LEVELLING_STATE_NAMES}
        return tuple(names[i] for i in self.states)

    def controller_record(self, params: ParameterSet | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The record and discrete state of the controller with the gains of ``params`` (default: the set's own;
        ``params`` must be :attr:`params` with other controller parameters: the equilibrium must be the same). The
        self-tuning regulator is frozen at its nominal model and continuous."""
        params = self.params if params is None else params
        rec, eq = build_record(
            params, self.controller, Rest(), 1.0, 0.0, design=controller_block(params, self.controller)
        )
        if eq != self.equilibrium:
            raise ValueError("the parameters change the equilibrium: the plant cannot be reused")
        rec[P_EXC_KIND] = EXC_CONST
        d = self.plant.point.d0.copy()
        if self.controller == "selftuning":
            selftuning_init(d, rec)  # the gains of its first sample
            rec[P_TS] = 0.0  # continuous: it reads the live signals
        return rec, d

    def linear_controller(self, params: ParameterSet | None = None) -> LinearController:
        """The controller's command and states linearised (they have no kink): du = K x + Ka a."""
        n = len(self.states)
        if self.controller in ("passive", "command"):  # the valve held at u_closed: no loop
            return LinearController(np.zeros((0, n)), np.zeros(0), np.zeros(n), 0.0)
        rec, d = self.controller_record(params)

        def f(x, a):
            rec[P_EXC_Z] = a
            rhs(0.0, x, d, rec, self._dx, self._aux)
            return self._dx[self.control_states].copy(), self._aux[A_URAW]

        x0 = self.plant.point.x0
        A, K = central_jacobian(f, x0, self.states, self.steps, (0.0,))
        ha = 1e-3
        (fpc, upc), (fmc, umc) = f(x0, ha), f(x0, -ha)
        return LinearController(A, (fpc - fmc) / (2 * ha), K, (upc - umc) / (2 * ha))


def assemble(plant: LinearPlant, ctl: LinearController) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The closed loop's A, B, C, D from the plant and the controller."""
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
        """Complex ratio operator / floor acceleration at the given frequencies, vectorised."""
        f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
        n = self.A.shape[0]
        lap = 2j * np.pi * f
        M = lap[:, None, None] * np.eye(n)[None] - self.A[None]
        X = np.linalg.solve(M, np.broadcast_to(self.B.astype(complex), (f.size, n, 1)))[..., 0]
        return X @ self.C.reshape(-1) + self.D.item()

    def transmissibility(self, freqs_hz) -> np.ndarray:
        """``|operator / floor acceleration|``."""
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


def linearize(params, controller: str = "passive", kink: str = "zero-net-flow", rel_step: float = 1e-6) -> LinearModel:
    """Linearise the seat with ``controller`` (switched on) about its static equilibrium.

    The plant is linearised with the valve command as an input, one-sidedly on each side of the closed position;
    the controller's command and states are linearised separately (they have no kink) and the loop is closed with
    the valve gain of the ``kink`` rule (:func:`pneuseat.linear_plant.kink_gain_weight`).

    Examples
    --------
    >>> import numpy as np
    >>> import pneuseat as ps
    >>> lin = ps.linearize("paper", "passive")
    >>> lin.states  # the state vector x of dx/dt = A x + B a_floor, deviations from the equilibrium
    ('y - y0 [m]', 'dy/dt [m/s]', 'p [Pa]', 'T [K]')

    The seat's mode: a pair of poles whose modulus is the undamped natural frequency sqrt(k/m), with k the passive
    stiffness of the equilibrium (the two other poles are zero: conserved quantities of the shut chamber).

    >>> mode = lin.poles[-1]
    >>> eq = ps.equilibrium(ps.load_params("paper"))
    >>> print(f"{abs(mode) / (2 * np.pi):.3f} Hz, sqrt(k/m): {np.sqrt(eq.k_passive / eq.mass) / (2 * np.pi):.3f} Hz")
    2.023 Hz, sqrt(k/m): 2.023 Hz
    """
    setup = LoopSetup(params, controller, kink, rel_step)
    A, B, C, D = assemble(setup.plant, setup.linear_controller())
    return LinearModel(A, B, C, D, setup.names, controller, setup.equilibrium)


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


def loop_of(setup: LoopSetup, ctl: LinearController) -> OpenLoop:
    """The open loop of ``setup``'s plant with the linearised controller ``ctl``."""
    plant = setup.plant
    np_, nc = plant.A.shape[0], ctl.A.shape[0]
    A = np.zeros((np_ + nc, np_ + nc))
    A[:np_, :np_] = plant.A
    if nc:
        A[np_:, :] = ctl.A
    B = np.concatenate([plant.Bu, np.zeros(nc)]).reshape(-1, 1)
    C = -np.asarray(ctl.K, dtype=float).reshape(1, -1)
    return OpenLoop(A, B, C, np.zeros((1, 1)), setup.names, setup.controller, plant.kink_weight, setup.equilibrium)


def open_loop(params, controller: str = "pid", kink: str = "zero-net-flow", rel_step: float = 1e-6) -> OpenLoop:
    """The loop transfer function opened at the valve command (:class:`OpenLoop`), linearised as :func:`linearize`.

    Plant from the command to the measured signals and controller from them back to the command, with the
    valve-kink gain of the ``kink`` rule; ``open_loop(p, c).closed_loop()`` is ``linearize(p, c).A``.
    """
    setup = LoopSetup(params, controller, kink, rel_step)
    return loop_of(setup, setup.linear_controller())
