"""Measured blocks of docs/controllers.md: the six controllers' transmissibility and their parameter tables
(values from the shipped set, the reasons' numbers from the model); the self-tuning regulator's parameters,
calibration scan and mass step and the levelling loop's tables are in blocks_controllers_dynamics.py.

As in blocks_frequency.py, a sentence around the numbers that says something about them is checked against the
runs (``require``): a drift that contradicts it fails instead of rewriting the numbers under it.
"""

from __future__ import annotations

import math
import re

import measured
import numpy as np
import runs
from blocks_frequency import found, para, require, sci

import pneuseat as ps

PAGE = "docs/controllers.md"


def num(x: float, fmt: str = "g") -> str:
    """A number as the page writes it: a true minus sign, "0" for zero."""
    s = format(x, fmt)
    return "0" if x == 0 and fmt == "g" else s.replace("-", "−", 1) if s.startswith("-") else s


def signed(x: float, fmt: str = ".1f") -> str:
    """+0.3, −39.3, 0.0 (no sign when it rounds to zero)."""
    s = format(x, fmt)
    if float(s) == 0.0:
        return format(0.0, fmt)
    return ("+" + s if x > 0 else s.replace("-", "−", 1)) if s[0] != "+" else s


def value(key: str):
    section, name = key.split(".")
    return getattr(getattr(runs.paper(), section), name)


def setting(key: str, fmt: str = "") -> str:
    """A parameter's value in the paper set as the tables write it (3e-5, −0.5, 1500, on)."""
    v = value(key)
    if isinstance(v, str):
        return v
    if fmt:
        return num(v, fmt)
    if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
        return ("−" if v < 0 else "") + sci(abs(v))
    return num(v)


def count_word(n: int) -> str:
    return {0: "no", 1: "one", 2: "two", 3: "three"}.get(n, str(n))


# ------------------------------------------------------------------------------------ the loop's numbers ----


def plant():
    """dp/dt = b (u - u_c) + gamma dy/dt and the force (A/n)(p - p_eq) of the linearised seat (design_lqr)."""
    from pneuseat.design.lqr import design_lqr
    from pneuseat.equilibrium import equilibrium

    d = design_lqr(runs.paper())
    eq = equilibrium(runs.paper())
    return {"b": float(d.Bu[2]), "gamma": float(d.A[2, 1]), "An": float(d.A[1, 2] * runs.paper().seat.mass), "eq": eq}


# ------------------------------------------------------------------------ transmissibility of the six -----

F = np.asarray(runs.STRATEGY_FREQS)
DENSE = np.arange(0.5, 10.0 + 5e-4, 0.001)


def _at(curve, f: float) -> float:
    return float(curve[int(np.flatnonzero(np.isclose(F, f))[0])])


def _falls(curve) -> bool:
    return bool(np.all(np.diff(curve) <= 0))


def _hits(h) -> str:
    total = int(h.sum())
    if total == 0:
        return "0"
    where = F[h > 0]
    if where.size == 1:
        return f"{total} ({'all ' if total > 1 else ''}at {where[0]:g} Hz)"
    return f"{total} (at {', '.join(f'{f:g}' for f in where)} Hz)"


def _iso(curve) -> str:
    from pneuseat.analysis.curves import isolation_above

    f = isolation_above(F, curve)
    return "none" if f is None else "everywhere on the grid" if curve[0] < 1.0 else f"{f:.2f} Hz"


def _linear(tr, c: str, params) -> str:
    """The linear model's peak (refined on the grid where the seat resonates, else the 0.001 Hz maximum), its
    value at 2 Hz and where it isolates."""
    from pneuseat.analysis.curves import isolation_above, resonance

    lin = tr.linear_curves[c]
    if c in ("passive", "pid", "pdd2"):
        f, peak = resonance(F, lin)
    else:
        h = ps.linearize(params, c).transmissibility(DENSE)
        i = int(np.argmax(h))
        f, peak = float(DENSE[i]), float(h[i])
    at = f"{f:g}" if f == F[0] else f"{f:.2f}"
    iso = isolation_above(F, lin)
    return f"{peak:.2f} at {at} Hz, {_at(lin, 2.0):.2f}, " + ("none" if iso is None else f"{iso:.2f} Hz")


def _row(name: str, tr, c: str, params, linear: str | None = None) -> str:
    a = tr.curves[c]
    if tr.resonance_hz[c] > F[0]:
        res = f"{tr.resonance_hz[c]:.2f} Hz"
    else:
        res = f"none ({'falls' if _falls(a) else 'largest at'} {'from ' if _falls(a) else ''}{F[0]:g} Hz)"
    lin = linear or _linear(tr, c, params)
    return (
        f"| {name} | {res} | {tr.peak[c]:.2f} | {_at(a, 2.0):.2f} | {_at(a, 5.0):.2f} | {_iso(a)} | "
        f"{_hits(tr.end_stop_hits[c])} | {lin} |"
    )


@measured.block("controllers-transmissibility", PAGE)
def controllers_transmissibility() -> str:
    """The six controllers' sine dwells at 1 m/s^2 on 19 frequencies, nonlinear and linearised."""
    tr, frozen = runs.strategy_dwells(), runs.selftuning_frozen_dwells()
    p = runs.paper()
    out = [
        "| controller | resonance (largest α) | peak α | α at 2 Hz | α at 5 Hz | α < 1 above | end-stop hits | "
        "linear model: peak α at, α(2 Hz), α < 1 above |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c in runs.STRATEGIES:
        out.append(_row(c, tr, c, p))
    out[-1] = out[-1][:-2] + " (frozen at the nominal model) |"
    require(np.allclose(tr.linear_curves["selftuning"], frozen.linear_curves["selftuning"]), "linear: adapt matters")
    out.append(_row("selftuning, adapt off", frozen, "selftuning", p, linear="as above"))
    return "\n".join(out)


@measured.block("controllers-transmissibility-linear", PAGE)
def controllers_transmissibility_linear() -> str:
    """How the linear column was read, and the LQR's and self-tuning regulator's linear curves off the grid."""
    p = runs.paper()
    lqr = ps.linearize(p, "lqr").transmissibility(DENSE)
    i = int(np.argmax(lqr))
    below = np.arange(0.01, 0.5, 0.001)
    st = ps.linearize(p, "selftuning").transmissibility(below)
    j = int(np.argmax(st))
    require(DENSE[i] > F[0] and below[j] < F[0], "the LQR's linear peak is not inside the grid, or the self-tuning's "
            "not below it")  # fmt: skip
    require(st[j] > ps.linearize(p, "selftuning").transmissibility([0.5])[0], "the self-tuning curve falls below 0.5")
    return para(
        "In the passive, PID and PDD² rows the linear model's peak is refined by a parabola through its neighbours "
        "on the 19 frequencies, as the nonlinear one; in the skyhook, LQR and self-tuning rows it is the largest |H| "
        'over 0.5-10 Hz in 0.001 Hz steps (`ps.linearize(p, c).transmissibility(f)`). Its "α < 1 above" '
        "interpolates the 19 frequencies as the nonlinear column does. The LQR's linear curve is largest at "
        f"{DENSE[i]:.2f} Hz ({lqr[i]:.3f}), between the grid's first two frequencies ({lqr[0]:.3f} at 0.5 Hz). The "
        f"self-tuning regulator's linear curve rises further below the grid ({st[j]:.2f} at {below[j]:.2f} Hz)."
    )


@measured.block("controllers-selftuning-2hz", PAGE)
def controllers_selftuning_2hz() -> str:
    """The self-tuning regulator's 2 Hz dwell at three time limits."""
    tr = runs.strategy_dwells()
    i2 = int(np.flatnonzero(F == 2.0)[0])
    require(bool(tr.periodic["selftuning"][i2]), "the self-tuning 2 Hz dwell is not periodic")
    limits = (20.0, 60.0, 120.0)
    alphas = [runs.selftuning_dwell_limit(t) for t in limits]
    require(len({f"{a:.3f}" for a in alphas}) == 1, "the 2 Hz value depends on the dwell's time limit")
    loose = [f for f, ok in zip(F, tr.periodic["selftuning"]) if not ok and f >= 9.0]
    require(loose == [9.0, 10.0], "the self-tuning 9 and 10 Hz dwells are not the unsettled ones")
    return para(
        f"The self-tuning regulator's 2 Hz dwell is a steady state: it became periodic after "
        f"{tr.simulated_s['selftuning'][i2]:.0f} s, and α(2 Hz) is {alphas[0]:.3f} with the dwell's time limit at "
        f"{limits[0]:g}, {limits[1]:g} or {limits[2]:g} s (`dwell=DwellOptions(max_time=...)`). Its 9 and 10 Hz "
        'values are not settled (below, "Non-periodic dwells").'
    )


def _hz_list(fs) -> str:
    fs = [f"{f:g}" for f in fs]
    return fs[0] if len(fs) == 1 else ", ".join(fs[:-1]) + " and " + fs[-1]


@measured.block("controllers-nonperiodic", PAGE)
def controllers_nonperiodic() -> str:
    """Which dwells of the table did not become periodic."""
    tr, frozen = runs.strategy_dwells(), runs.selftuning_frozen_dwells()
    loose = {c: list(F[~tr.periodic[c]]) for c in runs.STRATEGIES}
    off_ok = list(F[frozen.periodic["selftuning"]])
    require(all(not loose[c] for c in ("passive", "pid", "pdd2", "lqr")), "a dwell of passive/PID/PDD2/LQR is loose")
    require(0 < len(off_ok) < F.size / 2, "with adaptation off most dwells are periodic")
    return para(
        f"Non-periodic dwells: the self-tuning regulator's dwells at {_hz_list(loose['selftuning'])} Hz ran to the "
        f"{runs.dwell_limit():g} s limit without becoming periodic (`tr.periodic`); with adaptation off all but those "
        f"at {_hz_list(off_ok)} Hz; skyhook's at {_hz_list(loose['skyhook'])} Hz."
    )


def travel() -> float:
    """The seat's travel between its end stops, m (as ``evaluate`` computes it)."""
    from pneuseat.params.schema import seat_height

    c, m = runs.paper().cylinder, runs.paper().mechanism
    return seat_height(m.kind, m.half_link, c.min_length + c.stroke) - seat_height(m.kind, m.half_link, c.min_length)


def _span(values, fmt: str = ".2f") -> str:
    return f"{min(values):{fmt}}-{max(values):{fmt}}"


def _falls_to(curve) -> float:
    """The last frequency up to which the curve falls without a rise."""
    rises = np.flatnonzero(np.diff(curve) > 0)
    return float(F[-1] if rises.size == 0 else F[rises[0]])


def _commands(c: str) -> tuple[float, float]:
    r = runs.sine_2hz(c)
    u = r["u"][r.t >= 10.0]
    return float(u.min()), float(u.max())


@measured.block("controllers-table-says", PAGE)
def controllers_table_says() -> str:
    """What the table says: low frequencies and the end stops, the friction floor, the resonance removed, commands."""
    tr, frozen = runs.strategy_dwells(), runs.selftuning_frozen_dwells()
    a = tr.curves
    st, off = a["selftuning"], frozen.curves["selftuning"]
    hits = {c: int(tr.end_stop_hits[c][0]) for c in runs.STRATEGIES}
    off_hits = int(frozen.end_stop_hits["selftuning"][0])
    followers = ("passive", "pid", "pdd2")
    require(all(hits[c] == 0 for c in followers) and hits["skyhook"] > 0 and hits["selftuning"] > 0, "0.5 Hz hits")
    require(int(tr.end_stop_hits["skyhook"][1:].sum() + tr.end_stop_hits["selftuning"][1:].sum()) == 0, "hits > 0.5")
    at10 = {c: a[c][-1] for c in runs.STRATEGIES if c != "pdd2"}
    require(a["pdd2"][-1] > max(at10.values()) + 0.05, "the PDD2 is not above the friction floor at 10 Hz")
    require(tr.linear_curves["lqr"][F == 2.0][0] < _at(a["lqr"], 2.0), "LQR: the linear model is not lower")
    require(_falls(a["lqr"]) and _falls_to(off) == F[-1], "the LQR or the frozen self-tuning curve does not fall")
    sky = a["skyhook"][(F >= 0.75) & (F <= 3.0)]
    fs = (F >= 1.5) & (F <= 5.0)
    iso = tr.isolation_above_hz
    require(max(iso["lqr"], iso["selftuning"]) < iso["pid"], "the LQR / self-tuning do not isolate lower")
    cmd = {c: _commands(c) for c in ("pid", "pdd2", "skyhook", "lqr", "selftuning")}
    lo, hi = min(v[0] for v in cmd.values()), max(v[1] for v in cmd.values())
    v = runs.paper().valve
    require(v.u_min + 1.0 < lo and hi < v.u_max - 1.0, "a command comes near the valve's limits")
    floor_mm = 1e3 * 1.0 / (2 * math.pi * F[0]) ** 2
    bullets = [
        f"**Below 1 Hz a seat must follow the floor.** At {F[0]:g} Hz the floor moves ±{floor_mm:.0f} mm at 1 m/s², "
        f"the seat has ±{1e3 * travel() / 2:.1f} mm of travel. Skyhook and the self-tuning regulator hold the seat "
        f"still in space and so run into the end stops there ({hits['skyhook']} and {hits['selftuning']} bumper "
        f"contacts in the {F[0]:g} Hz dwell, {off_hits} with the self-tuning regulator's adaptation off): their α "
        f"there ({a['skyhook'][0]:.2f} and {st[0]:.2f}) includes the impacts. The passive seat, the PID and the PDD² "
        f"follow the floor (α {_span([a[c][0] for c in followers])}) without a hit.",
        "**Above about 5 Hz every controller meets the friction floor**: α "
        f"{_span(list(at10.values()))} at 10 Hz for all but the PDD² ({a['pdd2'][-1]:.2f}), the Coulomb friction of "
        "the seal and the sliding pairs that the valve cannot take away "
        "([model.md](model.md#values-the-paper-does-not-give-and-how-they-were-chosen)). The linear model, friction "
        f"removed, falls far lower there (e.g. LQR {tr.linear_curves['lqr'][F == 2.0][0]:.2f} linear against "
        f"{_at(a['lqr'], 2.0):.2f} nonlinear already at 2 Hz). The self-tuning regulator's {st[-1]:.2f} (adaptation "
        f"on) and {off[-1]:.2f} (off) at 10 Hz are single readings of a response that wanders from period to period "
        "(below).",
        "Skyhook, LQR and the self-tuning regulator remove the resonance: α falls monotonically (LQR, and the "
        f"self-tuning regulator with adaptation off, over the whole grid; with it on up to {_falls_to(st):g} Hz, "
        f"{st[fs][0]:.2f}-{st[fs][-1]:.2f} from 1.5 to 5 Hz) or stays near {_span(sky)} (skyhook, 0.75-3 Hz). They "
        f"isolate much lower than the PID (α < 1 from {iso['lqr']:.2f} Hz, LQR; from {iso['selftuning']:.2f} Hz, "
        "self-tuning).",
        f"Every command stays well inside the valve's {v.u_min:g}-{v.u_max:g} V: at 2 Hz, 1 m/s², the commands span "
        f"{lo:.1f}-{hi:.1f} V (LQR {_span(cmd['lqr'])} V, self-tuning {_span(cmd['selftuning'])} V; "
        "`ps.simulate(p, c, ps.Sine(2.0, accel_amp=1.0), duration=20)`, last 10 s).",
    ]
    return "\n".join(para("* " + b, "  ") for b in bullets)


# ------------------------------------------------------------------------------------- parameter tables ----


def study_default(name: str):
    """A default of ``run_study`` (what ``pneuseat study`` runs)."""
    import inspect

    from pneuseat.study import run_study

    return inspect.signature(run_study).parameters[name].default


#: The parameter tables: parameter(s), unit and how it was chosen, the reason's numbers as ``{name}`` fields that
#: the table's generator computes (the value column is the shipped set's).
PARAMETERS: dict[str, list[tuple[str | tuple[str, ...], str, str]]] = {
    "pid": [
        ("pid.kp", "V/Pa", "calibrated: the Fig 4 cut of {cut:.1f} at {f:g} Hz, isolation from {iso:.2f} Hz"),
        ("pid.ki", "V/(Pa s)", "chosen: integral time {ti:g} s, a slow trim (the valve integrates already)"),
        ("pid.kd", "V s/Pa", "chosen: the derivative adds nothing on this first-order loop"),
        (("pid.derivative_filter", "pid.anti_windup"), "s", "chosen"),
        ("pid.setpoint_offset", "Pa", "paper sec 4: the equilibrium gauge pressure"),
    ],
    "pdd2": [
        ("pdd2.k1", "V s²/m", "chosen: about {c:.1f} kN s/m of damping ({c:.2f} kN s/m with the kink gain above)"),
        ("pdd2.k2", "V s/m", "chosen: softens the air spring by {k:.1f} kN/m"),
        ("pdd2.k3", "V", "chosen: the valve's closed position"),
        ("pdd2.k_level", "V/m", "chosen: eq 13's position term (the meant K3 = −k_level), integral action through "
         "the valve"),
    ],
    "skyhook": [
        ("skyhook.damping", "N s/m", "chosen, calibrated: SEAT {seat:.2f} on EM3 (60 s, seed 1) with {hits}, {alt:g} "
         "gave {seat_alt:.2f} with {hits_alt}. As a damping ratio: on k_ride alone with the {m:g} kg seat "
         "c/(2√(k m)) = {z_ride:.2f}; with the mechanism's {k_mech:.2f} kN/m added {z_mech:.2f}"),
        ("skyhook.k_ride", "N/m", "chosen: a quarter of the passive air spring; the {m:g} kg seat on it alone at "
         "{f_ride:.1f} Hz"),
        ("skyhook.pressure_gain", "V/Pa", "chosen: the PID's K_p, so the inner loop is as fast as the paper's "
         "regulator (pole {pole:.1f} 1/s)"),
        ("skyhook.highpass", "Hz", "chosen: a decade below the {res:.0f} Hz resonance"),
    ],
    "lqr": [
        ("lqr.acceleration_weight", "s⁴/m²", "chosen: the paper's criterion"),
        ("lqr.stroke_weight", "1/m²", "chosen: 1 m/s² costs as much as {mm:.0f} mm of ride-height deviation"),
        ("lqr.command_weight", "1/V²", "chosen: the command within the valve's ±{half:g} V at 1 m/s², 2 Hz "
         "(measured {lo:.2f}-{hi:.2f} V: far inside)"),
        ("lqr.floor_noise", "m²/s³", "chosen: white floor acceleration of about {rms:.0f} m/s² r.m.s. over 0-10 Hz"),
        ("lqr.stroke_noise", "m", "chosen: {stroke_mm:g} mm, a potentiometric stroke sensor"),
        ("lqr.pressure_noise", "Pa", "chosen: {mbar:g} mbar, {share:g} % of a {bar:g} bar transducer"),
    ],
    "selftuning": [
        ("selftuning.sample_period", "s", "chosen: a {fs:.0f} Hz digital regulator (`control.sample_period`, when > "
         "0, replaces it)"),
        ("selftuning.natural_frequency", "Hz", "chosen, calibrated (`paper.toml`): SEAT {d:.3f} on EM3 (60 s, seed 1) "
         "without an end-stop hit, with the real pole at {fa:g} Hz; 1.2 Hz gave {w12:.3f}, 1.5 Hz {w15:.3f}, 0.8 Hz "
         "{w08:.3f} with {h08} (scan below)"),
        ("selftuning.damping_ratio", "–", "chosen, calibrated (`paper.toml`): critically damped; 0.7 gave SEAT "
         "{z07:.3f} and {h07}, 1.4 gave {z14:.3f} (both with the real pole at {fa:g} Hz); kept at 1: at ζ = 1.4 with "
         "the real pole at 20 Hz the seat overshoots by {over:.1f} mm after the 30 kg step below (none at ζ = 1)"),
        ("selftuning.real_pole", "Hz", "chosen, calibrated (`paper.toml`): the pressure loop's pole, {times:.0f} "
         "times the passive resonance: SEAT {r2:.3f} ({h2}) at 2 Hz, {r5:.3f} ({n5}) at 5 Hz, {d:.3f} ({nd}) at "
         "{fa:g} Hz; 20 Hz gave {r20:.3f} ({n20}) but puts the pole at ω T_s = {wt20:.2f}, near the limit of a "
         "continuous design sampled at {fs:.0f} Hz ({fa:g} Hz: {wt:.2f})"),
        ("selftuning.forgetting_mass", "–", "chosen: memory {mem_m:.2g} s at {fs:.0f} Hz"),
        ("selftuning.forgetting_pressure", "–", "chosen: memory {mem_p:.2g} s at {fs:.0f} Hz (θ1 only; θ2 follows "
         "the measured pressure)"),
        ("selftuning.adapt", "–", "`off` freezes the nominal model: a fixed-gain pole-placement controller, for "
         "comparison"),
        ("selftuning.velocity_highpass", "Hz", "chosen: as `skyhook.highpass`"),
    ],
    "levelling": [
        ("levelling.mode", "–", "paper sec 4: no levelling (the mass is fixed)"),
        ("levelling.time_constant", "s", "chosen: a {corner:.2f} Hz low-pass, so it ignores the vibration above "
         "1 Hz; follows a mass change within seconds"),
        ("levelling.gain_command", "V/m", "chosen: the proportional term"),
        ("levelling.gain_integral", "V/(m s)", "chosen, calibrated: re-centres skyhook, LQR and self-tuning within "
         "{within:.0f} s after a 10 kg step on a 2 Hz, 0.5 m/s² floor (below); {alt:g} re-centred them more slowly "
         "({slow} s against {now} s)"),
        ("levelling.gain_pressure", "Pa/(m s)", "chosen, calibrated: the linearised PID loop is stable up to about "
         "{limit} (2e6, an earlier value, gave poles {pole} 1/s)"),
    ],
}  # fmt: skip

#: Values written otherwise than :func:`setting` does.
SHOWN = {"selftuning.natural_frequency": ".1f", "selftuning.damping_ratio": ".1f"}


def parameters(section: str, **numbers) -> str:
    """The parameter table of ``section`` with its reasons' numbers filled in."""
    out = ["| parameter | value | unit | how chosen |", "|---|---|---|---|"]
    for keys, unit, how in PARAMETERS[section]:
        keys = (keys,) if isinstance(keys, str) else keys
        shown = ", ".join(setting(k, SHOWN.get(k, "")) for k in keys)
        if section == "pid" and len(keys) == 2:  # the two time constants, in ms
            shown = ", ".join(f"{1e3 * value(k):g} ms" for k in keys)
        out.append(f"| {', '.join(f'`{k}`' for k in keys)} | {shown} | {unit} | {how.format(**numbers)} |")
    return "\n".join(out)


@measured.block("controllers-pid-parameters", PAGE)
def pid_parameters() -> str:
    """The PID's parameters; the calibration's numbers from the default study."""
    study, pid = runs.study(), runs.paper().pid
    require(pid.kd == 0 and pid.setpoint_offset == 0, "the PID has a derivative or a set-point offset")
    iso = study.transmissibility.isolation_above_hz["pid"]
    return parameters("pid", cut=study.summary["reduction"], f=study_default("freq_hz"), iso=iso, ti=pid.kp / pid.ki)


def _toml_comment(key: str) -> str:
    """The comment of ``key``'s line in the shipped paper.toml."""
    section, name = key.split(".")
    text = (measured.ROOT / "src/pneuseat/params/sets/paper.toml").read_text()
    body = text.split(f"[{section}]\n", 1)[1]
    line = next(ln for ln in body.splitlines() if ln.split("=")[0].strip() == name)
    return line.split("#", 1)[1]


@measured.block("controllers-pdd2-parameters", PAGE)
def pdd2_parameters() -> str:
    """The PDD2's parameters: the damping and the stiffness its gains make through the valve."""
    q, d = plant(), runs.paper().pdd2
    m = found(re.search(r"about (\d+(?:\.\d+)?) kN s/m", _toml_comment("pdd2.k1")), "paper.toml's pdd2.k1 damping")
    require(d.k3 == runs.paper().valve.u_closed, "k3 is not the valve's closed position")
    gain = q["An"] * q["b"] / 1e3
    require(m.group(1) == f"{-gain * d.k1:.1f}", "paper.toml's pdd2.k1 line does not state the damping K1 makes")
    return parameters("pdd2", c=-gain * d.k1, k=gain * d.k2)


def _damping_ratio(c: float, k: float, m: float) -> float:
    return c / (2.0 * math.sqrt(k * m))


@measured.block("controllers-skyhook-parameters", PAGE)
def skyhook_parameters() -> str:
    """Skyhook's parameters: the EM3 calibration runs, damping ratios, the inner loop's pole."""
    p, q = runs.paper(), plant()
    s, m, k_mech = p.skyhook, p.seat.mass, q["eq"].k_pressure_held
    alt = 2 * s.damping
    ours, other = runs.em3_60s("skyhook"), runs.em3_60s("skyhook", (("skyhook.damping", alt),))
    require(abs(s.k_ride / q["eq"].k_passive - 0.25) < 0.0125, "k_ride is no longer a quarter of the air spring")
    require(s.pressure_gain == p.pid.kp, "the inner loop's gain is not the PID's")
    res = runs.study().transmissibility.resonance_hz["passive"]
    require(round(math.log10(res / s.highpass)) == 1, "the high-pass is not a decade below the resonance")
    return parameters(
        "skyhook", seat=ours["seat_value"], hits=_hit_text(ours["end_stop_hits"]), alt=alt,
        seat_alt=other["seat_value"], hits_alt=other["end_stop_hits"], m=m,
        z_ride=_damping_ratio(s.damping, s.k_ride, m), k_mech=k_mech / 1e3,
        z_mech=_damping_ratio(s.damping, s.k_ride + k_mech, m), f_ride=math.sqrt(s.k_ride / m) / (2 * math.pi),
        pole=q["b"] * s.pressure_gain, res=res,
    )  # fmt: skip


#: The pressure transducer the LQR's noise level is compared with (our example), Pa.
TRANSDUCER_PA = 10e5


@measured.block("controllers-lqr-parameters", PAGE)
def lqr_parameters() -> str:
    """The LQR's weights and noise levels, with what each one means."""
    p = runs.paper()
    w, v = p.lqr, p.valve
    lo, hi = _commands("lqr")
    half = min(v.u_closed - v.u_min, v.u_max - v.u_closed)
    require(v.u_closed - lo < half / 2 and hi - v.u_closed < half / 2, "the LQR command is not far inside")
    return parameters(
        "lqr", mm=1e3 * math.sqrt(w.acceleration_weight / w.stroke_weight), half=half, lo=lo, hi=hi,
        rms=math.sqrt(w.floor_noise * 10.0), stroke_mm=1e3 * w.stroke_noise, mbar=w.pressure_noise / 100,
        share=100 * w.pressure_noise / TRANSDUCER_PA, bar=TRANSDUCER_PA / 1e5,
    )  # fmt: skip


def _hit_text(n: int) -> str:
    return f"{count_word(n)} end-stop hit{'' if n == 1 else 's'}"
