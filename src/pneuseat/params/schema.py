"""The parameter schema: one pydantic model per component, SI units, allowed ranges.

The schema owns *types, units and ranges*; the shipped set ``sets/paper.toml`` owns the *values and their
provenance* (a trailing comment ``# unit | source`` on every line). A test checks that the two agree on units.
Cross-field checks (the geometry must be buildable, the supply must exceed the atmosphere, ...) live in
:func:`check_consistency` so that their messages can name every input involved.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, model_validator

from .actuator import Actuator, check_actuator
from .damper import Damper
from .fields import (
    COMMAND_SPAN_V,
    MAX_PRESSURE_PA,
    MIN_SAMPLE_PERIOD,
    q,
    temperature,
)
from .fields import Section as _Section
from .line import Line
from .reservoir import Reservoir, check_connection
from .supply import Supply, check_supply
from .valve import Valve, check_valve


class Seat(_Section):
    mass: float = q("kg", "operator + seat mass m = G/g", gt=0.0, le=500.0)
    mass_step_time: float = q(
        "s", "time at which the mass steps to mass_after_step (inf: never)", ge=0.0, allow_inf_nan=True
    )
    mass_after_step: float = q("kg", "mass after the step", gt=0.0, le=500.0)


class Mechanism(_Section):
    kind: Literal["oblique", "vertical", "direct"] = q(
        "-", "scissor with oblique cylinder (eqs 2-3), vertical cylinder (eq 4) or direct-acting cylinder (Fig 1a)"
    )
    half_link: float = q("m", "L, half the scissor link length 2L", gt=0.0, le=2.0)
    mu: float = q("-", "friction coefficient of the sliding pairs", ge=0.0, le=0.5)
    friction_sign: Literal["dissipative", "literal"] = q("-", "sign of the sliding-pair friction factor")


class Cylinder(_Section):
    area: float = q("m^2", "piston area A", gt=0.0, le=0.1)
    # at most 5 m: with mechanism.half_link <= 2 m an oblique cylinder is shorter than sqrt(5) 2 m = 4.5 m
    min_length: float = q("m", "cylinder length s at full retraction", gt=0.0, le=5.0)
    stroke: float = q("m", "cylinder stroke s_max - s_min", gt=0.0)
    dead_volume: float = q(
        "m^3", "chamber volume at full retraction, any volume rigidly joined to it included", gt=0.0, le=0.1
    )
    # at most 1e6 N s/m: 5 mm/s of piston speed would then take 5 kN, the weight of the heaviest load allowed
    viscous: float = q("N s/m", "viscous friction coefficient k (eq 5)", ge=0.0, le=1.0e6)
    ride_position: float = q("-", "ride height as a fraction of the stroke", gt=0.0, lt=1.0)
    bumper_length: float = q("m", "thickness of the end-stop bumpers inside each end of the stroke", gt=0.0)
    # at most 1e10 N/m: a steel pad 20 mm thick of 10 cm^2 (E A / l); an elastomer bumper is 1e5-1e6 N/m
    bumper_stiffness: float = q("N/m", "initial stiffness of a bumper", gt=0.0, le=1.0e10)
    # at most 1e9 N s/m^2: 1 mm into the bumper at 1 m/s it would push with 1 MN, 200 times the heaviest load
    bumper_damping: float = q(
        "N s/m^2", "Hunt-Crossley damping of a bumper (force = k d + b d dd/dt)", ge=0.0, le=1.0e9
    )


class Spring(_Section):
    # at most 1e7 N/m: 0.5 mm of compression would carry the heaviest load allowed (500 kg, 4.9 kN)
    stiffness: float = q("N/m", "relief spring rate c, free at s = s_max (eq 5)", ge=0.0, le=1.0e7)


class Air(_Section):
    kappa: float = q("-", "isentropic exponent", gt=1.0, le=1.67)
    # at most 5000 J/(kg K): hydrogen, the lightest gas, has 4124 (air 287)
    gas_constant: float = q("J/(kg K)", "specific gas constant R", gt=0.0, le=5000.0)
    # 10-200 kPa: the air pressure on the earth's surface runs from 34 kPa (the top of Everest) to 107 kPa (the
    # Dead Sea); a pressurised cab adds a few kPa
    p_atm: float = q("Pa", "atmospheric pressure p_A", ge=1.0e4, le=2.0e5)
    T_atm: float = temperature("atmospheric temperature")


class Chamber(_Section):
    # at most 1e4 W/(m^2 K): forced convection of a gas gives 10-500; 1e4 is boiling water's range
    heat_transfer: float = q("W/(m^2 K)", "wall heat-transfer coefficient h (0: adiabatic)", ge=0.0, le=1.0e4)
    wall_temperature: float = temperature("cylinder wall temperature")


class Friction(_Section):
    model: Literal["stick", "literal"] = q("-", "seal friction: true stick mode, or eq 10 as printed")
    # forces per metre of seal at most 1e5 N/m: the 0.31 m of seal of a 0.1 m bore would hold 31 kN, six times the
    # heaviest load's weight; lengths k_p at most 0.1 m: at 5 bar gauge that seal would hold 15 kN
    f_static: float = q("N/m", "f_FS of eq 11", ge=0.0, le=1.0e5)
    k_static: float = q("m", "k_pS of eq 11", ge=0.0, le=0.1)
    f_kinetic: float = q("N/m", "f_C of eq 12", ge=0.0, le=1.0e5)
    k_kinetic: float = q("m", "k_pC of eq 12", ge=0.0, le=0.1)
    stick_band: float = q("m/s", "stick-slip velocity band dv_s", gt=0.0, le=0.1)
    stick_time_constant: float = q(
        "s", "time constant that brings the relative velocity to zero in stick", gt=0.0, le=0.1
    )


class PID(_Section):
    # |kp| at most 30 V/Pa: 1 Pa of pressure error, far below any transducer's noise (10-100 Pa), would already
    # drive the command across the widest valve range allowed (COMMAND_SPAN_V); the same for ki over 1 ms and for
    # kd at a pressure change of 1 Pa/s
    kp: float = q("V/Pa", "proportional gain on the gauge-pressure error", ge=-30.0, le=30.0)
    ki: float = q("V/(Pa s)", "integral gain", ge=-3.0e4, le=3.0e4)
    kd: float = q("V s/Pa", "derivative gain", ge=-30.0, le=30.0)
    derivative_filter: float = q("s", "time constant of the derivative's low-pass", ge=MIN_SAMPLE_PERIOD)
    anti_windup: float = q("s", "tracking time constant of the back-calculation anti-windup", ge=MIN_SAMPLE_PERIOD)
    # within +-100 bar: no set-point beyond the highest supply allowed
    setpoint_offset: float = q(
        "Pa", "set-point minus the equilibrium gauge pressure", ge=-MAX_PRESSURE_PA, le=MAX_PRESSURE_PA
    )


class PDD2(_Section):
    # each gain at most what drives the command across the widest valve range (30 V) from a signal far below any
    # sensor's resolution: 1 mm/s^2 of acceleration (an accelerometer's noise is about 0.01 m/s^2), 0.1 mm/s of
    # velocity, 1 um of stroke (a stroke sensor resolves about 10 um); the constant term within +-30 V
    k1: float = q("V s^2/m", "K1, gain on the relative acceleration (eq 13)", ge=-3.0e4, le=3.0e4)
    k2: float = q("V s/m", "K2, gain on the relative velocity (eq 13)", ge=-3.0e5, le=3.0e5)
    k3: float = q("V", "K3, constant term (eq 13)", ge=-COMMAND_SPAN_V, le=COMMAND_SPAN_V)
    k_level: float = q(
        "V/m", "eq 13's position term: the gain on y_ref - y (the meant K3 = -k_level)", ge=-3.0e7, le=3.0e7
    )


class Control(_Section):
    """Options of every active controller: sampling, sensor noise, the valve's dynamics, the reference height."""

    sample_period: float = q("s", "controller sample period with zero-order hold (0: continuous)", ge=0.0, le=0.1)
    noise_stroke: float = q(
        "m", "standard deviation of the stroke sensor's noise (needs a sampled controller)", ge=0.0, le=0.01
    )
    noise_velocity: float = q(
        "m/s", "standard deviation of the noise on the measured relative velocity", ge=0.0, le=1.0
    )
    noise_acceleration: float = q("m/s^2", "standard deviation of the accelerometers' noise", ge=0.0, le=10.0)
    noise_pressure: float = q("Pa", "standard deviation of the pressure transducer's noise", ge=0.0, le=1.0e4)
    noise_seed: int = q("-", "seed of the pre-sampled sensor noise", ge=0)
    valve_dynamics: Literal["none", "first-order", "second-order"] = q(
        "-", "dynamics of the valve spool between command and flow areas (none: the areas follow at once)"
    )
    valve_bandwidth: float = q("Hz", "corner frequency of the valve's dynamics", gt=0.0, le=2000.0)
    valve_damping: float = q("-", "damping ratio of a second-order valve", gt=0.0, le=5.0)
    ride_height_offset: float = q(
        "m",
        "reference ride height minus the equilibrium height (levelling, PDD2, skyhook, LQR and self-tuning references)",
        ge=-0.1,
        le=0.1,
    )


class Levelling(_Section):
    """A slow ride-height loop, available to every active controller: it re-centres the seat after the operator's
    mass changes. The other controllers add gain_command (y_ref - y_f) + gain_integral * integral(y_ref - y_f) dt
    to the valve command; the pressure PID has its set-point moved by gain_pressure * integral(y_ref - y_f) dt; y_f
    is the stroke sensor low-passed."""

    mode: Literal["off", "on"] = q("-", "levelling loop off (the paper) or on")
    time_constant: float = q("s", "time constant of the low-pass on the measured ride height", gt=0.0, le=100.0)
    # at most what makes 1 um of ride-height error (below a stroke sensor's resolution) drive the command across
    # 30 V (gain_command), ramp it by 30 V a second (gain_integral), or move the set-point 10 kPa a second
    gain_command: float = q(
        "V/m", "gain on the filtered ride-height error, added to the valve command", ge=0.0, le=3.0e7
    )
    gain_pressure: float = q(
        "Pa/(m s)", "rate of the PID's set-point per metre of filtered ride-height error", ge=0.0, le=1.0e10
    )
    gain_integral: float = q(
        "V/(m s)",
        "gain on the integral of the filtered ride-height error, added to the valve command (non-PID controllers)",
        ge=0.0,
        le=3.0e7,
    )


class Skyhook(_Section):
    """Skyhook damping from the accelerometer under the cushion: a seat force -damping v_abs + k_ride (y_ref - y),
    v_abs the accelerometer's signal integrated to absolute velocity through a drift-free second-order high-pass,
    made by an inner proportional loop on the chamber pressure (the pressure transducer)."""

    # at most 1e6 N s/m: 5 mm/s of absolute velocity would ask the heaviest load's weight (4.9 kN)
    damping: float = q(
        "N s/m", "skyhook damping coefficient c_sky: seat force per absolute seat velocity", ge=0.0, le=1.0e6
    )
    # at most 1e7 N/m, as spring.stiffness
    k_ride: float = q(
        "N/m", "ride-height stiffness on y_ref - y (the pressure loop removes the air spring's)", ge=0.0, le=1.0e7
    )
    # at most 30 V/Pa, as pid.kp
    pressure_gain: float = q("V/Pa", "gain of the inner pressure loop that makes the force", gt=0.0, le=30.0)
    highpass: float = q(
        "Hz", "corner of the high-pass that keeps the integrated velocity free of drift", gt=0.0, le=10.0
    )


class LQR(_Section):
    """State feedback designed on the linearised seat (states y, dy/dt, p, T) with a Kalman observer from the
    stroke sensor and the pressure transducer."""

    acceleration_weight: float = q("s^4/m^2", "weight of the seat acceleration squared in the quadratic cost", ge=0.0)
    stroke_weight: float = q("1/m^2", "weight of the ride-height deviation squared", ge=0.0)
    command_weight: float = q("1/V^2", "weight of the valve command squared", gt=0.0)
    floor_noise: float = q("m^2/s^3", "intensity of the floor acceleration the observer expects (white)", gt=0.0)
    stroke_noise: float = q("m", "stroke sensor noise the observer is designed for (r.m.s. over 1 kHz)", gt=0.0)
    pressure_noise: float = q("Pa", "pressure noise the observer is designed for (r.m.s. over 1 kHz)", gt=0.0)


class Selftuning(_Section):
    """Self-tuning regulator: recursive least squares identifies the suspended mass (from the pressure force and
    the accelerometer) and the chamber's pressure dynamics (valve gain, air-spring coefficient) on line; the
    gains on ride height, absolute velocity and pressure are recomputed every sample to place the closed-loop
    poles (certainty equivalence)."""

    sample_period: float = q(
        "s", "sample period when control.sample_period is 0 (the regulator is digital)", gt=0.0, le=0.1
    )
    natural_frequency: float = q("Hz", "natural frequency of the placed complex pole pair", gt=0.0, le=20.0)
    damping_ratio: float = q("-", "damping ratio of the placed complex pole pair", gt=0.0, le=5.0)
    real_pole: float = q("Hz", "the placed real pole, -2 pi real_pole", gt=0.0, le=100.0)
    forgetting_mass: float = q("-", "forgetting factor of the mass identification, per sample", gt=0.5, le=1.0)
    forgetting_pressure: float = q(
        "-", "forgetting factor of the pressure-model identification, per sample", gt=0.5, le=1.0
    )
    adapt: Literal["on", "off"] = q(
        "-",
        "identification on, or frozen at the nominal model (a fixed-gain pole-placement controller, for comparison)",
    )
    velocity_highpass: float = q(
        "Hz", "high-pass corner of the accelerometer's integration to absolute velocity", gt=0.0, le=10.0
    )


class Excitation(_Section):
    # at most 1000 m/s^2 (100 g): a crash, not a vibration (machine floors see 0.1-10 m/s^2)
    accel_amp: float = q("m/s^2", "default floor acceleration amplitude of sine tests", gt=0.0, le=1.0e3)
    ramp_time: float = q("s", "duration of the smooth ramp-in of sine excitations", ge=0.0)


class Operator(_Section):
    """How the operator sits: a rigid mass with the seat (the paper), on a seat cushion, or on a seat cushion as a
    biodynamic body (Fairley and Griffin's apparent-mass model; test-bench options)."""

    model: Literal["rigid", "cushion", "biodynamic"] = q(
        "-",
        "rigid: the operator moves with the seat frame (paper); cushion: the operator's mass rests on the "
        "cushion's stiffness and damping; biodynamic: as cushion, with part of the operator's mass moving on a "
        "spring-damper relative to the seat-contact mass",
    )
    frame_mass: float = q(
        "kg",
        "part of seat.mass that is the seat frame moving with the mechanism (cushion and biodynamic models)",
        gt=0.0,
    )
    # at most 1e9 N/m: the cushion would sink 1 um under a 100 kg operator (a steel plate; foam: 2e4-1e5 N/m)
    cushion_stiffness: float = q("N/m", "vertical stiffness of the seat cushion under the operator", gt=0.0, le=1.0e9)
    cushion_damping: float = q("N s/m", "vertical damping of the seat cushion", ge=0.0)
    body_moving_fraction: float = q(
        "-",
        "m1/(m0 + m1): share of the operator's mass moving on the body's spring-damper (biodynamic model)",
        ge=0.0,
        lt=1.0,
    )
    body_frequency: float = q(
        "Hz",
        "natural frequency f0 of the moving body mass on the seat-contact mass (biodynamic model)",
        gt=0.0,
        le=100.0,
    )
    body_damping_ratio: float = q("-", "damping ratio of the moving body mass (biodynamic model)", ge=0.0, le=10.0)


class Machine(_Section):
    """The rigid machine on its tyres that turns an ISO 8608 road into a cab-floor acceleration (excitation/road.py).

    One degree of freedom: the body (cab floor) heaves on the tyres' total vertical stiffness and damping; with a
    wheelbase the road input is the mean of the front and rear wheel tracks (pitch is not modelled).
    """

    mass: float = q("kg", "machine body mass carried by the tyres (rigid body, cab floor = body)", gt=0.0, le=1.0e6)
    tyre_stiffness: float = q("N/m", "total vertical stiffness of all tyres (their sum)", gt=0.0)
    tyre_damping: float = q("N s/m", "total vertical viscous damping of all tyres (their sum)", ge=0.0)
    wheelbase: float = q(
        "m", "front to rear axle distance for wheelbase filtering (0: one contact point)", ge=0.0, le=20.0
    )


class ParamTree(_Section):
    """The whole parameter set; its dotted paths (``cylinder.dead_volume``) are the parameters' names."""

    seat: Seat
    mechanism: Mechanism
    cylinder: Cylinder
    spring: Spring
    air: Air
    supply: Supply
    chamber: Chamber
    valve: Valve
    friction: Friction
    pid: PID
    pdd2: PDD2
    skyhook: Skyhook
    lqr: LQR
    selftuning: Selftuning
    control: Control
    levelling: Levelling
    excitation: Excitation
    operator: Operator
    machine: Machine
    actuator: Actuator
    line: Line
    reservoir: Reservoir
    damper: Damper

    @model_validator(mode="after")
    def _consistent(self):
        check_consistency(self)
        return self


def seat_height(kind: str, L: float, s: float) -> float:
    """Seat height y for a cylinder length s (eq 2 for the oblique scissor; y = s otherwise)."""
    return math.sqrt(s * s - L * L) if kind == "oblique" else s


def check_consistency(t: ParamTree) -> None:
    """Cross-field checks; raise ``ValueError`` naming every input involved."""
    c, m = t.cylinder, t.mechanism
    L, s_min = m.half_link, c.min_length
    s_max = s_min + c.stroke
    if c.stroke >= 2.0 * L:
        raise ValueError(
            f"cylinder.stroke = {c.stroke:g} m must be below the scissor link length "
            f"2*mechanism.half_link = {2 * L:g} m"
        )
    if 2.0 * c.bumper_length >= 0.5 * c.stroke:
        raise ValueError(
            f"cylinder.bumper_length = {c.bumper_length:g} m: the two bumpers must leave at least half "
            f"of cylinder.stroke = {c.stroke:g} m free"
        )
    if m.kind == "oblique":
        if s_min <= L:
            raise ValueError(
                f"cylinder.min_length = {s_min:g} m must exceed mechanism.half_link = {L:g} m for the "
                "oblique cylinder (eq 2: y = sqrt(s^2 - L^2))"
            )
        if s_max >= math.sqrt(5.0) * L:
            raise ValueError(
                f"cylinder.min_length + cylinder.stroke = {s_max:g} m must stay below sqrt(5)*L = "
                f"{math.sqrt(5.0) * L:g} m (the scissor is fully upright at y = 2L)"
            )
    else:
        if s_max >= 2.0 * L and m.kind == "vertical":
            raise ValueError(
                f"cylinder.min_length + cylinder.stroke = {s_max:g} m must stay below the link length "
                f"2*mechanism.half_link = {2 * L:g} m"
            )
    s_ride = s_min + c.ride_position * c.stroke
    if not (s_min + c.bumper_length < s_ride < s_max - c.bumper_length):
        raise ValueError(
            f"cylinder.ride_position = {c.ride_position:g} puts the seat into an end-stop bumper; "
            f"allowed: {c.bumper_length / c.stroke:.3g} < ride_position < "
            f"{1 - c.bumper_length / c.stroke:.3g}"
        )
    if t.operator.model in ("cushion", "biodynamic"):
        light = min(t.seat.mass, t.seat.mass_after_step)
        if t.operator.frame_mass >= light:
            raise ValueError(
                f"operator.frame_mass = {t.operator.frame_mass:g} kg must be below the moving mass "
                f"seat.mass / seat.mass_after_step = {light:g} kg (the operator is the rest)"
            )
    ts = t.control.sample_period
    if 0.0 < ts < MIN_SAMPLE_PERIOD:
        raise ValueError(
            f"control.sample_period = {ts:g} s must be 0 (a continuous controller) or at least "
            f"{MIN_SAMPLE_PERIOD:g} s (a 1 MHz controller)"
        )
    if t.supply.pressure <= t.air.p_atm:
        raise ValueError(f"supply.pressure = {t.supply.pressure:g} Pa must exceed air.p_atm = {t.air.p_atm:g} Pa")
    check_supply(t.supply, t.air.p_atm)
    check_valve(t.valve)
    check_connection(
        t.reservoir, c.dead_volume, t.air.kappa, t.air.gas_constant, t.supply.temperature, t.valve.laminar_ratio
    )
    check_actuator(t.actuator, c.min_length, c.stroke)


def within_schema(name: str, lo: float, hi: float) -> tuple[float, float]:
    """The interval [lo, hi] narrowed to the allowed range of the float parameter ``name`` (dotted path), for
    default search and map ranges (a natural frequency of at most 20 Hz, ...)."""
    sec, key = name.split(".", 1)
    section = ParamTree.model_fields[sec].annotation
    assert isinstance(section, type) and issubclass(section, BaseModel), name
    field = section.model_fields[key]
    for m in field.metadata:
        for attr, is_upper in (("le", True), ("lt", True), ("ge", False), ("gt", False)):
            bound = getattr(m, attr, None)
            if bound is None:
                continue
            if is_upper and hi > bound > 0:
                hi = bound * (1.0 - 1e-9) if attr == "lt" else bound
            if not is_upper and 0 < lo < bound:
                lo = bound * (1.0 + 1e-9) if attr == "gt" else bound
    return lo, hi
