"""Static equilibrium of the seat at its ride height: the initial state and the pressure set-point."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .constants import G_ACC
from .errors import ParameterError
from .params import ParameterSet
from .params.schema import seat_height
from .physics.air_spring import evaluate
from .physics.kinematics import KIND_CODES


@dataclass(frozen=True)
class Equilibrium:
    """The seat at rest at its ride height (friction free, so the friction force is zero).

    Stiffnesses are vertical, N/m: ``k_passive`` with the valve shut (adiabatic air spring, relief spring and
    geometry through the lever ratio), ``k_pressure_held`` with the pressure held constant by a regulator.
    """

    y: float
    s: float
    lever: float
    p: float
    T: float
    V: float
    air_mass: float
    force: float
    k_passive: float
    k_pressure_held: float
    mass: float
    #: the actuator's (effective) area at the ride height, m^2: cylinder.area, or the air spring's A_e(s)
    area: float = 0.0

    @property
    def gauge(self) -> float:
        """Chamber gauge pressure at the ride height, Pa: ``p`` less the atmosphere."""
        return self.p - self._p_atm

    @property
    def f_passive(self) -> float:
        """Natural frequency of the linear passive seat, Hz: sqrt(k_passive/m)/(2 pi), the chamber's air alone (an
        auxiliary reservoir or a hose is not in it: the linearised plant has them, ``study.damping.
        natural_frequency``)."""
        return math.sqrt(max(self.k_passive, 0.0) / self.mass) / (2 * math.pi)

    @property
    def f_pressure_held(self) -> float:
        """Natural frequency of the linear seat with the pressure held constant, Hz: sqrt(k_pressure_held/m)/(2 pi)."""
        return math.sqrt(max(self.k_pressure_held, 0.0) / self.mass) / (2 * math.pi)

    _p_atm: float = 1.01325e5


def equilibrium(params: ParameterSet, mass: float | None = None) -> Equilibrium:
    """Chamber pressure that holds the operator at the ride height ``cylinder.ride_position``.

    Force balance with the mechanism at rest (phi = 1, F_T = 0): F = G n, with F = A (p - p_A) + c (s_max - s)
    (an air spring: A = A_e(s), its effective area at the ride height).
    The vertical stiffness, F/n the vertical force and 1/n = y/s: k = -d(F/n)/dy = -(dF/ds)/n^2 - F d(1/n)/dy
    with d(1/n)/dy = L^2/s^3 (oblique; 0 otherwise), F = G n: k = -(dF/ds)/n^2 - G L^2/(y s^2); -dF/ds =
    kappa p A_e V'/V - (p - p_A) A_e' + c with the air adiabatic (valve shut), (p - p_A) held: - (p - p_A) A_e'
    + c (a cylinder: A_e' = 0, V' = A).
    The whole weight G acts for every operator model: the cushion and the biodynamic body's spring carry their
    static loads, and their states are measured from those static positions (they start at 0).
    Raises a :class:`ParameterError` with the numbers when the supply cannot hold the seat or the relief spring
    alone would lift it.

    Examples
    --------
    >>> import pneuseat as ps
    >>> params = ps.load_params("paper")
    >>> eq = ps.equilibrium(params)
    >>> print(f"{eq.p / 1e3:.2f} kPa")  # absolute chamber pressure at the ride height
    257.52 kPa

    The same pressure by hand, from the force balance A (p - p_atm) + c (s_max - s) = G n, with the operator's
    weight G = m g, the lever ratio n, the relief spring c and s_max = min_length + stroke:

    >>> G = params.get("seat.mass") * 9.81  # N
    >>> s_max = params.get("cylinder.min_length") + params.get("cylinder.stroke")  # m
    >>> spring = params.get("spring.stiffness") * (s_max - eq.s)  # N
    >>> p = params.get("air.p_atm") + (G * eq.lever - spring) / params.get("cylinder.area")
    >>> print(f"{p / 1e3:.2f} kPa")
    257.52 kPa
    """
    c, mech = params.cylinder, params.mechanism
    m = params.seat.mass if mass is None else mass
    G = m * G_ACC
    L = mech.half_link
    s_max = c.min_length + c.stroke
    s = c.min_length + c.ride_position * c.stroke
    y = seat_height(mech.kind, L, s)
    n = s / y if KIND_CODES[mech.kind] == 0 else 1.0
    F = G * n
    spring = params.spring.stiffness * (s_max - s)
    p_atm = params.air.p_atm
    if params.actuator.kind == "air_spring":  # its tables at the ride height (physics/air_spring.py)
        area, d_area, V, dV = evaluate(params.actuator, s)
    else:  # the cylinder: A constant, V = V_dead + A (s - s_min)
        area, d_area, V, dV = c.area, 0.0, c.dead_volume + c.area * (s - c.min_length), c.area
    p = p_atm + (F - spring) / area
    sup = params.supply  # the valve sees the tank's charge, or the regulator's pressure below it
    if p >= sup.start_pressure:
        name = "supply.pressure" if sup.pressure <= sup.regulator_pressure else "supply.regulator_pressure"
        raise ParameterError(
            f"{name} = {sup.start_pressure:g} Pa cannot hold seat.mass = {m:g} kg at "
            f"cylinder.ride_position = {c.ride_position:g}: the chamber needs p = {p:.4g} Pa absolute "
            f"(force {F:.4g} N along the cylinder, {spring:.4g} N of it from the relief spring)"
        )
    if p <= p_atm:
        raise ParameterError(
            f"spring.stiffness = {params.spring.stiffness:g} N/m alone lifts seat.mass = {m:g} kg above "
            f"cylinder.ride_position = {c.ride_position:g} (spring {spring:.4g} N > load {F:.4g} N along the "
            "cylinder): the chamber would need a vacuum"
        )
    T = params.chamber.wall_temperature if params.chamber.heat_transfer > 0 else params.supply.temperature
    kappa = params.air.kappa
    geo = G * L * L / (y * s * s) if KIND_CODES[mech.kind] == 0 else 0.0
    if params.actuator.kind == "air_spring":
        # -dF/ds at rest, F = (p - p_A) A_e(s), p V^kappa held (valve shut): kappa p A_e V'/V - (p - p_A) A_e'
        k_air = kappa * p * area * dV / V
        k_area = -(p - p_atm) * d_area
    else:
        k_air = kappa * p * c.area**2 / V
        k_area = 0.0
    k_pass = (k_air + k_area + params.spring.stiffness) / n**2 - geo
    k_held = (k_area + params.spring.stiffness) / n**2 - geo
    return Equilibrium(
        y=y,
        s=s,
        lever=n,
        p=p,
        T=T,
        V=V,
        air_mass=p * V / (params.air.gas_constant * T),
        force=F,
        k_passive=k_pass,
        k_pressure_held=k_held,
        mass=m,
        area=area,
        _p_atm=p_atm,
    )


@dataclass(frozen=True)
class StaticStability:
    """The seat's static stability at its ride height, for each mass it carries (``seat.mass`` and, when the set
    steps it, ``seat.mass_after_step``): the vertical stiffnesses with the pressure held and with the valve shut
    (:class:`Equilibrium`), negative where the equilibrium is unstable, and for the oblique scissor the lowest
    stable ride height with the pressure held, y* = (G L^2 / c)^(1/3) (k_pressure_held = (c y^3 - G L^2)/(y s^2)
    changes sign there; no such height without a relief spring)."""

    masses: tuple[float, ...]
    y: float
    k_pressure_held: tuple[float, ...]
    k_passive: tuple[float, ...]
    y_min_pressure_held: tuple[float | None, ...]

    @property
    def unstable(self) -> bool:
        """True when, for some mass, the equilibrium is unstable with the pressure held or the valve shut."""
        return any(k < 0.0 for k in self.k_pressure_held + self.k_passive)

    def warning(self) -> str | None:
        """A one-line warning with the numbers, or None when the equilibrium is stable."""
        for m, kh, kp, ymin in zip(self.masses, self.k_pressure_held, self.k_passive, self.y_min_pressure_held):
            if kp < 0.0:
                return (
                    f"warning: the seat is statically unstable at its ride height y = {self.y:.4g} m with "
                    f"seat.mass = {m:g} kg even with the valve shut (vertical stiffness {kp:.4g} N/m < 0)"
                )
            if kh < 0.0:
                where = f"; stable above y = {ymin:.4g} m" if ymin is not None else ""
                return (
                    f"warning: the seat is statically unstable with the pressure held at its ride height y = "
                    f"{self.y:.4g} m with seat.mass = {m:g} kg (vertical stiffness {kh:.4g} N/m < 0{where}): a "
                    "controller that holds the pressure (pid) cannot hold the seat there"
                )
        return None


def static_stability(params: ParameterSet) -> StaticStability:
    """:class:`StaticStability` of ``params`` at its ride height."""
    masses = [params.seat.mass]
    if math.isfinite(params.seat.mass_step_time) and params.seat.mass_after_step != params.seat.mass:
        masses.append(params.seat.mass_after_step)
    eqs = [equilibrium(params, m) for m in masses]
    c, L = params.spring.stiffness, params.mechanism.half_link
    oblique = KIND_CODES[params.mechanism.kind] == 0
    ymin = [(m * G_ACC * L * L / c) ** (1.0 / 3.0) if oblique and c > 0.0 else None for m in masses]
    return StaticStability(
        masses=tuple(masses),
        y=eqs[0].y,
        k_pressure_held=tuple(e.k_pressure_held for e in eqs),
        k_passive=tuple(e.k_passive for e in eqs),
        y_min_pressure_held=tuple(ymin),
    )
