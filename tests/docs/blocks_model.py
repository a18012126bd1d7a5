"""Measured blocks of docs/model.md: the shipped values it quotes, pinned to ``params/sets/paper.toml`` (the
parameter tables), and the numbers it derives from them (the equilibrium, the seal friction at the ride height, the
orifice's critical ratio and choked flow, the cushion mode, the calibration record re-run on the current model).
"""

from __future__ import annotations

import math

import measured
import numpy as np
import runs_b as rb
from runs_b import require, wrap

PAGE = "docs/model.md"

#: Sections of the table "More controllers and realism options".
OPTION_SECTIONS = ("skyhook", "lqr", "selftuning", "control", "levelling")


def toml_value(v) -> str:
    """A value as paper.toml writes it: 1500.0, 3.0e-5, "on", 0."""
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, int):
        return str(v)
    if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
        mantissa, exp = f"{v:.6e}".split("e")
        mantissa = mantissa.rstrip("0")
        mantissa = mantissa + "0" if mantissa.endswith(".") else mantissa
        return f"{mantissa}e{int(exp)}"
    return repr(float(v))


def _pressure_noise_reason(p) -> str:
    """paper.toml says 0.1 % of a 10 bar transducer; 100 Pa is 0.01 % of 10 bar."""
    pct = 100 * p.lqr.pressure_noise / 1e6
    return f"chosen: {p.lqr.pressure_noise / 100:g} mbar, {pct:g} % of a 10 bar transducer"


#: Reasons of paper.toml whose numbers the runs do not bear out, as this page states them instead (the
#: measurement is in docs/controllers.md, held to runs by tests/docs/blocks_controllers.py).
CORRECTED = {
    "lqr.pressure_noise": _pressure_noise_reason,
    "levelling.gain_integral": lambda p: (
        "chosen, calibrated: re-centres skyhook, LQR and self-tuning after a 10 kg step (the times are in "
        "docs/controllers.md); integral action for the controllers that feed back pressure (skyhook, LQR, "
        "self-tuning), where the proportional term only adds stiffness"
    ),
}


@measured.block("model-option-parameters", PAGE)
def option_parameters() -> str:
    """The parameters of the controllers and options beyond the paper, as paper.toml ships them."""
    p = rb.paper()
    rows = [(n, v, u, prov) for n, v, u, prov in p.rows() if n.split(".")[0] in OPTION_SECTIONS]
    paper_rows = [(n, prov.split(":")[0]) for n, v, u, prov in rows if not prov.startswith("chosen")]
    followed = " and ".join(f"`{n}` ({src})" for n, src in paper_rows)
    count = {1: "one", 2: "two", 3: "three"}.get(len(paper_rows), str(len(paper_rows)))
    lead = (
        "Three more controllers (`skyhook`, `lqr`, `selftuning`), a levelling loop for every active controller, "
        "sampling with pre-sampled sensor noise, valve dynamics and a ride-height reference. None of them is in the "
        "paper; the laws, their sensors and what they measure are in [controllers.md](controllers.md). Their "
        f"parameters, with the provenance of `paper.toml` (every value **chosen** but {count}, which follow the "
        f'paper: {followed}; "calibrated" says against what; controllers.md measures each claim'
        + (
            f", and where a line of `paper.toml` says a number the runs do not bear out ({', '.join(CORRECTED)}) "
            "the table says what they do"
            if CORRECTED
            else ""
        )
        + "):"
    )
    table = ["| parameter | value | unit | provenance (`paper.toml`) |", "|---|---|---|---|"]
    for n, v, u, prov in rows:
        reason = CORRECTED[n](p) if n in CORRECTED else prov
        require(n not in CORRECTED or reason != prov, f"{n}: the correction is paper.toml's own text")
        table.append(f"| `{n}` | {toml_value(v)} | {u} | {reason} |")
    return wrap(lead) + "\n\n" + "\n".join(table)


def _heights():
    from pneuseat.params.schema import seat_height

    p = rb.paper()
    c, m = p.cylinder, p.mechanism
    lo = seat_height(m.kind, m.half_link, c.min_length)
    hi = seat_height(m.kind, m.half_link, c.min_length + c.stroke)
    return lo, hi


def stability_limit() -> float:
    """The seat height above which the pressure-held stiffness c(y/s)^2 - G L^2/(y s^2) is positive: c y^3 > G L^2."""
    p = rb.paper()
    G = p.seat.mass * 9.81  # the paper's weight G = m g with g = 9.81 m/s^2 (paper sec 1)
    return (G * p.mechanism.half_link**2 / p.spring.stiffness) ** (1 / 3)


def _pdd2_damping() -> float:
    """K1's damping through the valve, N s/m: the valve's (kink-weighted) gain b = dp/du integrates K1 d2y/dt2
    into a pressure b K1 dy/dt, which pushes the seat with A (y/s) per pascal."""
    from pneuseat.layout import X_P
    from pneuseat.linear_plant import linearize_plant

    p = rb.paper()
    plant = linearize_plant(p)
    eq = plant.equilibrium
    b = float(plant.Bu[plant.index(X_P)])
    return p.cylinder.area * (eq.y / eq.s) * b * abs(p.pdd2.k1)


@measured.block("model-values-not-given", PAGE)
def values_not_given() -> str:
    """The values the paper does not give, from paper.toml, with the numbers that justify them."""
    p = rb.paper()
    c, f, pid, pd = p.cylinder, p.friction, p.pid, p.pdd2
    lo, hi = _heights()
    limit = stability_limit()
    eq = rb.margins("passive").open_loop.equilibrium
    require(eq.y > limit, "the ride height is not above the stability limit")
    passive = rb.calibration_curve("passive", c.viscous)
    active = rb.calibration_curve("pid", c.viscous, pid.kp, pid.ki)
    cut = rb.calibration_cut(c.viscous, pid.kp, pid.ki)
    require(int(np.sum(passive.end_stop_hits["passive"])) == 0, "the calibrated passive seat hits its stops")
    iso = active.isolation_above_hz["pid"]
    full = max(max(p.valve.supply_area), max(p.valve.exhaust_area))
    require(pid.kd == 0, "the PID has a derivative gain")
    rows = [
        "| parameter | value | why |",
        "|---|---|---|",
        f"| `cylinder.min_length`, `cylinder.stroke` | {c.min_length:g} m, {c.stroke:g} m | a standard "
        f"{1e3 * c.stroke:.0f} mm stroke; seat heights {lo:.3f}–{hi:.3f} m, {1e3 * (hi - lo):.0f} mm of travel as "
        f"in suspension seats; ride height above the {limit:.3f} m stability limit |",
        f"| `cylinder.dead_volume` | {1e3 * c.dead_volume:.2f} L | calibrated: passive resonance "
        f"{eq.f_passive:.1f} Hz (k_v above; the nonlinear sine sweep peaks at "
        f"{passive.resonance_hz['passive']:.1f} Hz) |",
        f"| `cylinder.viscous` | {c.viscous:g} N s/m | calibrated: passive peak α ≈ {passive.peak['passive']:.1f} at "
        f"1 m/s² without end-stop hits, and the Fig 4 cut of {cut:.1f} with the PID |",
        f'| `valve.*` tables | {1e6 * full:g} mm², linear | a 1/8" proportional valve; see above |',
        f"| `valve.laminar_ratio` | {p.valve.laminar_ratio:g} | numerics only (flows within "
        f"{100 * (1 - p.valve.laminar_ratio):.1f} % of pressure balance) |",
        f"| `friction.stick_band`, `stick_time_constant` | {1e3 * f.stick_band:g} mm/s, "
        f"{1e3 * f.stick_time_constant:g} ms | inside the paper's range; negligible creep |",
        f"| `pid.kp`, `pid.ki`, `pid.kd` | {1e5 * pid.kp:g} V/bar, Ti = {pid.kp / pid.ki:g} s, 0 | calibrated: "
        f"r.m.s. cut {cut:.1f}-fold at 2 Hz (Fig 4), isolation from {iso:.2f} Hz |",
        f"| `pdd2.*` | K1 = {rb.minus(f'{pd.k1:g}')} V s²/m, K2 = {pd.k2:g} V s/m, K3 = {pd.k3:g} V, K_level = "
        f"{pd.k_level:g} V/m | stable, about {_pdd2_damping() / 1e3:.1f} kN s/m of damping (K1 through the "
        "valve's gain) |",
        f"| `excitation.accel_amp` | {p.excitation.accel_amp:g} m/s² | the paper gives no level |",
        f"| end-stop bumpers | {1e3 * c.bumper_length:g} mm, {c.bumper_stiffness / 1e3:g} kN/m | elastomer bumpers |",
    ]
    require(rb.linear("pdd2").stable, "the PDD2 is not stable")
    return "\n".join(rows)


#: The calibration scan of docs/model.md: (viscous k, K_p, K_i); K_i = 0 was the set's value before the
#: calibration gave the PID an integral time of 2 s (row 4 is the shipped set).
CALIBRATION_ROWS = (
    (250.0, 2e-5, 0.0),
    (500.0, 2e-5, 0.0),
    (700.0, 2e-5, 0.0),
    (700.0, 3e-5, 1.5e-5),
    (900.0, 4e-5, 0.0),
)


@measured.block("model-calibration", PAGE)
def calibration() -> str:
    """The calibration scan over the viscous term and the PID gains, re-run: sine dwells and the Fig 4 run."""
    p = rb.paper()
    lo, hi, n = rb.CALIBRATION_FREQS
    require((p.cylinder.viscous, p.pid.kp, p.pid.ki) in CALIBRATION_ROWS, "the shipped set is not a row of the scan")
    lines = [
        wrap(
            f"Calibration record, re-run on the current model (nonlinear sine dwells at 1 m/s², first-harmonic "
            f"transmissibility at {n} frequencies {lo:g}–{hi:g} Hz; the Fig 4 run: 2 Hz, 20 s, the PID on at 5 s; "
            "K_i = 0 was the set's value before the calibration gave the PID its 2 s integral time):"
        ),
        "",
        "| viscous k | K_p | K_i | passive peak | PID peak | 2 Hz cut (r.m.s., Fig 4) | active α = 1 at | "
        "passive α = 1 at |",
        "|---|---|---|---|---|---|---|---|",
    ]
    passive_iso, res = [], []
    for k, kp, ki in CALIBRATION_ROWS:
        pas = rb.calibration_curve("passive", k)
        act = rb.calibration_curve("pid", k, kp, ki)
        cut = rb.calibration_cut(k, kp, ki)
        hits = int(np.sum(pas.end_stop_hits["passive"]))
        a_hits = int(np.sum(act.end_stop_hits["pid"]))
        peak = f"{pas.peak['passive']:.1f}" + (f" ({hits} end-stop hits)" if hits else "")
        apeak = f"{act.peak['pid']:.2f}" + (f" ({a_hits} end-stop hits)" if a_hits else "")
        ki_text = "0" if ki == 0 else f"{rb.sci(ki)} (Ti {kp / ki:g} s)"
        f_a, f_p = act.isolation_above_hz["pid"], pas.isolation_above_hz["passive"]
        passive_iso.append(f_p)
        res.append(pas.resonance_hz["passive"])
        lines.append(
            f"| {k:g} | {rb.sci(kp)} | {ki_text} | {peak} | {apeak} | {cut:.2f} | {f_a:.2f} Hz | {f_p:.2f} Hz |"
        )
    spread = max(passive_iso) - min(passive_iso)
    require(spread < 0.05, "the passive isolation frequency depends on the damping")
    near = [fi / (math.sqrt(2) * fr) - 1 for fi, fr in zip(passive_iso, res)]
    require(max(abs(x) for x in near) < 0.05, "the passive seat does not cross alpha = 1 near sqrt(2) f_n")
    pas, act = (
        rb.calibration_curve("passive", p.cylinder.viscous),
        rb.calibration_curve("pid", p.cylinder.viscous, p.pid.kp, p.pid.ki),
    )
    above = pas.freqs_hz > 6.0
    a_p, a_a = pas.curves["passive"][above], act.curves["pid"][above]
    diff = float(np.max(np.abs(a_a / a_p - 1)))
    text = (
        f"The passive seat isolates from {min(passive_iso):.1f} Hz whatever the damping (a near-linear resonance at "
        "f_n crosses α = 1 at √2 f_n), not from 3.5 Hz as the paper states; the study report (issue 3) ranks and "
        "reports the claims. Above 6 Hz the Coulomb friction of the seal and the sliding pairs sets a floor: α falls "
        f"only from {max(a_p.max(), a_a.max()):.2f} to {min(a_p.min(), a_a.min()):.2f} up to "
        f"{pas.freqs_hz[-1]:g} Hz at 1 m/s², the two seats within {100 * diff:.0f} % of each other (shipped set)."
    )
    return "\n".join(lines) + "\n\n" + wrap(text)


@measured.block("model-equilibrium", PAGE)
def equilibrium_paragraph() -> str:
    """The static equilibrium and the passive stiffness of the paper set (ps.equilibrium)."""
    import pneuseat as ps

    p = rb.paper()
    eq = ps.equilibrium(p)
    limit = stability_limit()
    require(eq.k_pressure_held > 0 and eq.y > limit, "the ride height is not above the stability limit")
    text_a = (
        f"At rest at the ride height (`cylinder.ride_position`, mid-stroke: s0 = {eq.s:.2f} m, y0 = {eq.y:.3f} m), "
        f"friction free: `A(p − p_A) = G n − c(s_max − s0)` gives p = {eq.p / 1e5:.3f} bar absolute "
        f"({eq.gauge / 1e5:.3f} bar gauge). It is the initial state and the PID set-point; a supply that cannot "
        "reach it is an error that gives the numbers. Linearised, the vertical stiffness with the valve shut is"
    )
    text_b = (
        f"(air spring and relief spring through the lever ratio, minus the geometric softening): "
        f"{eq.k_passive / 1e3:.2f} kN/m, so f_n = √(k_v/m)/2π = {eq.f_passive:.2f} Hz, the paper's resonance near "
        f"2 Hz. With the pressure held constant only `c(y/s)² − GL²/(ys²)` remains ({eq.k_pressure_held / 1e3:.2f} "
        f"kN/m, {eq.f_pressure_held:.2f} Hz); it is positive only for `c y³ > G L²`, y > {limit:.3f} m, which is "
        "why the ride height sits above it."
    )
    formula = "    k_v = (κ p A²/V + c)(y/s)² − G L²/(y s²)"
    return wrap(text_a) + "\n\n" + formula + "\n\n" + wrap(text_b)


@measured.block("model-seal-friction", PAGE)
def seal_friction() -> str:
    """Eqs 11-12's coefficients from the set and the seal forces at the ride height."""
    import pneuseat as ps

    p = rb.paper()
    fr = p.friction
    eq = ps.equilibrium(p)
    circ = 2 * math.sqrt(math.pi * p.cylinder.area)
    require(math.isclose(circ, math.pi * 0.1, rel_tol=1e-3), "2 sqrt(pi A) is not a 0.1 m bore's circumference")
    f_s = circ * (fr.f_static + fr.k_static * eq.gauge)
    f_c = circ * (fr.f_kinetic + fr.k_kinetic * eq.gauge)

    def dot(x: float) -> str:  # 7.65·10⁻⁴ as the page writes the paper's coefficients
        mantissa, exp = f"{x:.2e}".split("e")
        sup = str(int(exp)).replace("-", "⁻").translate(str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹"))
        return f"{float(mantissa):g}·10{sup}"

    text = (
        f"with the paper's f_FS = {fr.f_static:g} N/m, k_pS = {dot(fr.k_static)} m, f_C = {fr.f_kinetic:g} N/m, "
        f"k_pC = {dot(fr.k_kinetic)} m (2√(πA) is the bore's circumference). At the ride height F_FS = {f_s:.0f} N "
        f"and F_C = {f_c:.0f} N."
    )
    return wrap(text)


@measured.block("model-orifice", PAGE)
def orifice_paragraph() -> str:
    """The orifice's critical pressure ratio (pneuseat.physics.orifice) for the set's kappa."""
    from pneuseat.physics.orifice import critical_ratio

    p = rb.paper()
    beta = float(critical_ratio(p.air.kappa))
    require(round(beta, 2) == 0.53, "the critical ratio does not round to the paper's 0.53")
    text = (
        "This is eq 8 (the paper's `v` already contains the density ratio β^(1/κ)) times eq 9 with "
        f"`ρ = p_up/(R T_up)`, λ = {p.valve.contraction:g}, φ = {p.valve.velocity_coeff:g}. The critical ratio is "
        f"computed, `β_c = (2/(κ+1))^(κ/(κ−1)) = {beta:.4f}` for κ = {p.air.kappa:g} (the paper rounds it to "
        "0.53); the flow is continuous there by construction."
    )
    return wrap(text)


@measured.block("model-valve-table", PAGE)
def valve_bullet() -> str:
    """The valve characteristic and the choked flow of its full opening (pneuseat.physics.orifice)."""
    from pneuseat.physics.orifice import critical_ratio, orifice_mass_flow

    p = rb.paper()
    v, a = p.valve, p.air
    full = max(v.supply_area)
    require(full == max(v.exhaust_area) and list(v.supply_area) == list(reversed(v.exhaust_area)), "not mirrored")
    require(v.u_closed == 5.0 and v.u_min == 0.0 and v.u_max == 10.0, "the valve is not 0-10 V, shut at 5 V")
    i = list(v.voltage).index(v.u_closed)
    require(bool(v.supply_area[i] == 0 == v.exhaust_area[i] and v.supply_area[i + 1] > 0), "the valve has a dead band")
    ps0 = p.supply.pressure
    choked = orifice_mass_flow(
        full, ps0, p.supply.temperature, 0.5 * critical_ratio(a.kappa) * ps0, a.kappa, a.gas_constant,
        v.contraction, v.velocity_coeff, v.laminar_ratio,
    )  # fmt: skip
    flat = v.voltage[-1] - v.voltage[-2]
    text = (
        "* *The valve characteristic A_f(u)* (Fig 2 is missing). A 3/3 proportional valve, "
        f"{v.u_min:g}–{v.u_max:g} V, both ports shut at {v.u_closed:g} V, given as a table (`valve.voltage`, "
        "`valve.supply_area`, `valve.exhaust_area`, linear between points, so a user can enter their own valve). "
        "Chosen: critically lapped (no dead band, as the paper's linear design assumes), near-linear, "
        f"{1e6 * full:g} mm² full opening at {v.u_max:g} V / {v.u_min:g} V, flattening over the last {flat:g} V as a "
        f"spool reaching its stop; the exhaust port mirrors the supply port. {1e6 * full:g} mm² passes "
        f'{1e3 * float(choked):.1f} g/s choked from {ps0 / 1e5:g} bar absolute, the size of a 1/8" proportional valve '
        "(350–700 NL/min nominal)."
    )
    return wrap(text)


@measured.block("model-cushion", PAGE)
def cushion_paragraph() -> str:
    """The cushion's chosen values and the mode of the operator on it."""
    p = rb.paper()
    op = p.operator
    m_o = p.seat.mass - op.frame_mass
    f = math.sqrt(op.cushion_stiffness / m_o) / (2 * math.pi)
    zeta = op.cushion_damping / (2 * math.sqrt(op.cushion_stiffness * m_o))
    text = (
        "(F_c is the cushion force above the static weight). The friction modes, the holding force and the "
        "linearisation use the frame's mass and the cushion load; `q_acc` is then the operator's acceleration and "
        "`frame_acc` the frame's. A test checks the two modes of the linear model against the closed-form "
        "eigenvalues of M = diag(m_f, m_o), K = [[k_v + k_c, −k_c], [−k_c, k_c]]. Values chosen: "
        f"m_f = {op.frame_mass:g} kg, k_c = {op.cushion_stiffness / 1e3:g} kN/m, c_c = {op.cushion_damping:g} N s/m "
        f"(the {m_o:g} kg operator on the cushion alone: a {f:.1f} Hz mode with a damping ratio of {zeta:.2f}, "
        "typical of foam cushions)."
    )
    return wrap(text)


def apparent_mass(f, a: float, f0: float, zeta: float) -> np.ndarray:
    """The normalised apparent mass of the biodynamic operator, M(f)/(m0 + m1) = (1 - a) + a (1 + 2i zeta r) /
    (1 - r^2 + 2i zeta r), r = f/f0 (the page's closed form, Fairley and Griffin's single-degree-of-freedom model)."""
    r = np.asarray(f, float) / f0
    return (1 - a) + a * (1 + 2j * zeta * r) / (1 - r**2 + 2j * zeta * r)


@measured.block("model-apparent-mass", PAGE)
def apparent_mass_paragraph() -> str:
    """The biodynamic operator's apparent-mass peak for the chosen split a and its neighbours."""
    op = rb.paper().operator
    f0, zeta, a = op.body_frequency, op.body_damping_ratio, op.body_moving_fraction
    f = np.linspace(0.5, 10.0, 95001)

    def peak(split):
        m = np.abs(apparent_mass(f, split, f0, zeta))
        i = int(np.argmax(m))
        return float(m[i]), float(f[i])

    at_half = float(abs(apparent_mass(0.5, a, f0, zeta)))
    require(abs(at_half - 1) < 0.01, "the model's apparent mass at 0.5 Hz is not 1 within 1 %")
    (m0, p0), (m7, p7), (m9, p9) = peak(a), peak(a - 0.1), peak(a + 0.1)
    text = (
        f"and with a = {a:g} its magnitude peaks at **{m0:.2f} at {p0:.2f} Hz** (closed form; 1.0 at 0.5 Hz within "
        "1 %), near the peak of about 1.4 at 4–5 Hz of the measured mean; "
        f"a = {a - 0.1:g} gives {m7:.2f} at {p7:.2f} Hz, a = {a + 0.1:g} {m9:.2f} at {p9:.2f} Hz."
    )
    return wrap(text)
