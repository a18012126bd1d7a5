"""Measured blocks of the paper's supply pressure read as absolute (the shipped set) or as gauge: docs/model.md's
"Supply" and the sentence under docs/controllers.md's PID parameters (issue 18, item 2).

Both readings run the study's Fig 4 run (``runs.fig4_supply``); the choked flow at the ride height comes from the
model's orifice law (``pneuseat.physics.orifice``), and tests/physics/test_supply_reading.py holds it to eqs 8-9's
closed form and the equilibrium to its force balance.
"""

from __future__ import annotations

import measured
import runs
import runs_b as rb
from runs_b import require, wrap

from pneuseat.study.claims import HOLDS, claim_spec


def readings() -> dict[str, float]:
    """The two readings of the paper's p_0 = 6.0e5 Pa, Pa: absolute (as shipped) and 6 bar gauge (+ p_A)."""
    p = rb.paper()
    require(p.supply.pressure == 6.0e5, "the shipped supply pressure is not the paper's 6.0e5 Pa")
    return {"absolute": p.supply.pressure, "gauge": p.supply.pressure + p.air.p_atm}


def full_opening_flow(pressure: float) -> float:
    """The supply port's flow at its full opening into the chamber at the ride height's pressure, kg/s."""
    import pneuseat as ps
    from pneuseat.physics.orifice import orifice_mass_flow

    p = rb.paper()
    v, a = p.valve, p.air
    eq = ps.equilibrium(p)
    args = (p.supply.temperature, eq.p, a.kappa, a.gas_constant, v.contraction, v.velocity_coeff, v.laminar_ratio)
    return float(orifice_mass_flow(max(v.supply_area), pressure, *args))


def figures() -> dict:
    """Per reading: the pressure ratio at the ride height, the full-opening flow and the Fig 4 run's summary."""
    import pneuseat as ps
    from pneuseat.physics.orifice import critical_ratio

    p = rb.paper()
    eq = ps.equilibrium(p)
    beta_c = float(critical_ratio(p.air.kappa))
    out = {}
    for name, p0 in readings().items():
        require(ps.equilibrium(p.replace({"supply.pressure": p0})).p == eq.p, "the equilibrium depends on p_0")
        require(eq.p / p0 < beta_c, f"the supply port is not choked at the ride height ({name} reading)")
        out[name] = {"p0": p0, "beta": eq.p / p0, "flow": full_opening_flow(p0), "run": runs.fig4_supply(p0)}
    ratio = out["gauge"]["flow"] / out["absolute"]["flow"]
    require(abs(ratio / (out["gauge"]["p0"] / out["absolute"]["p0"]) - 1) < 1e-9, "the choked flow is not ~ p_0")
    return out


def _rise(key: str, f: dict) -> float:
    return f["gauge"]["run"][key] / f["absolute"]["run"][key] - 1


@measured.block("model-supply-reading", "docs/model.md")
def supply_reading() -> str:
    """The paper's p_0 read as absolute or gauge: the Fig 4 run's cut and air use with each."""
    import pneuseat as ps
    from pneuseat.physics.orifice import critical_ratio

    p = rb.paper()
    f = figures()
    a, g = f["absolute"], f["gauge"]
    eq = ps.equilibrium(p)
    s = runs.fig4_settings()
    prov = p.provenance["supply.pressure"]
    require("absolute" in prov and rb.sci(g["p0"], 4) in prov, "paper.toml's supply.pressure lost the gauge note")
    cut, air = claim_spec("fig4_reduction").rule, claim_spec("air_demand").rule
    passes = all(
        cut.outcome(r["run"]["reduction"]) == HOLDS and air.outcome(r["run"]["air_nl_per_min_after"]) == HOLDS
        for r in (a, g)
    )
    require(passes, "a reading fails the claims of the Fig 4 cut or the air demand")
    lead = (
        "The paper's supply is ideal: the valve's supply port sees a constant p_0 = `supply.pressure` at T_0, "
        '"p_0 – pressure supplied from the bottle (p_0 = 6.0·10⁵ Pa)" (sec 2). The paper does not say whether '
        f"absolute or gauge. The `paper` set reads it as **{a['p0'] / 1e5:g} bar absolute** (our reading, as its "
        "`paper.toml` line and `pneuseat params show` say): the paper writes its pressures absolute and subtracts "
        "p_A where it means gauge (eq 5's A(p − p_A), the PID's error against p_A), and eq 8's β = p/p_0 is a ratio "
        "of absolute pressures. Read as gauge, as a bottle's manometer shows it, the same number is "
        f"{g['p0'] / 1e5:.3f} bar absolute. Both readings on the study's Fig 4 run (PID, {s['freq_hz']:g} Hz sine "
        f"at {p.excitation.accel_amp:g} m/s² for {s['duration']:g} s, on at {s['on_at']:g} s; the air over the "
        "switched-on part):"
    )
    table = [
        "| `supply.pressure` | reading | p/p_0 at the ride height | supply flow there at full opening | "
        "Fig 4 cut (r.m.s.) | air, g/s | air, NL/min | air power, W |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r, what in ((a, f"{a['p0'] / 1e5:g} bar absolute (shipped)"), (g, f"{a['p0'] / 1e5:g} bar gauge")):
        run = r["run"]
        table.append(
            f"| {rb.sci(r['p0'], 4)} Pa | {what} | {r['beta']:.2f} | {1e3 * r['flow']:.1f} g/s | "
            f"{run['reduction']:.2f}-fold | {run['air_g_per_s_after']:.3f} | {run['air_nl_per_min_after']:.2f} | "
            f"{run['air_power_w_after']:.1f} |"
        )
    flow_rise = g["flow"] / a["flow"] - 1
    tail = (
        f"The chamber at the ride height ({eq.p / 1e5:.3f} bar) is below {float(critical_ratio(p.air.kappa)):.3f} "
        "(the critical ratio) times either supply pressure, so the supply port is choked and passes a flow "
        f"proportional to p_0: {100 * flow_rise:.0f} % more per volt at {a['p0'] / 1e5:g} bar gauge, a stiffer "
        "filling half of the loop (the exhaust, to the atmosphere, does not change), and a little more air per "
        f"cycle. The cut rises by {100 * _rise('reduction', f):.1f} % and the air drawn by "
        f"{100 * _rise('air_g_per_s_after', f):.1f} %; the air power M R T_0 ln(p_0/p_A) by "
        f"{100 * _rise('air_power_w_after', f):.0f} %, mostly through its logarithm. The equilibrium is a force "
        "balance without p_0, so the PID's set-point is the same: the reading changes only the dynamics, and both "
        f"readings pass the claims of the Fig 4 cut ({cut.target:g}-fold ± {100 * cut.tolerance:g} %) and of the "
        f"small air demand (under {air.target:g} NL/min). `tests/physics/test_supply_reading.py` holds the choked "
        "flow to eqs 8–9 (in the ratio of the supply pressures) and the equilibrium and the run's mean chamber "
        "pressure to the force balance in both readings."
    )
    return wrap(lead) + "\n\n" + "\n".join(table) + "\n\n" + wrap(tail)


@measured.block("controllers-pid-supply-reading", "docs/controllers.md")
def pid_supply_reading() -> str:
    """The PID's Fig 4 cut and air use with the paper's p_0 read as absolute (shipped) or as gauge."""
    f = figures()
    a, g = f["absolute"], f["gauge"]
    text = (
        f"The Fig 4 cut above is the one with the paper's p_0 read as {a['p0'] / 1e5:g} bar absolute, as the set "
        f"reads it; read as {a['p0'] / 1e5:g} bar gauge ({g['p0'] / 1e5:.3f} bar absolute) the choked supply port "
        f"passes {100 * (g['flow'] / a['flow'] - 1):.0f} % more per volt and the cut is "
        f"{g['run']['reduction']:.2f}-fold instead of {a['run']['reduction']:.2f}, with "
        f"{g['run']['air_nl_per_min_after']:.2f} NL/min of air instead of {a['run']['air_nl_per_min_after']:.2f} "
        "([model.md](model.md#supply))."
    )
    return wrap(text)
