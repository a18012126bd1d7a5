"""The paper's p_0 = 6.0e5 Pa read as absolute (the shipped set) or as 6 bar gauge (p_0 + p_A): what the other
reading must change and what it must not (docs/model.md, "Supply").

* The valve held fully open at the ride height: the chamber's 2.575 bar is below the critical ratio of either
  supply pressure, so the supply port is choked and eqs 8-9 give a flow proportional to p_0,
  M = lambda phi A p_0 sqrt(kappa/(R T_0)) (2/(kappa+1))^((kappa+1)/(2(kappa-1))), written out here.
* The equilibrium is a force balance, A(p - p_A) = G n - c(s_max - s0), without p_0: the ride height's pressure,
  and so the PID's set-point, is the same in both readings, and the PID's integral action holds the mean chamber
  pressure of the Fig 4 run on it whichever supply feeds the valve: the reading changes only the dynamics.
"""

import math

import numpy as np
import pytest

import pneuseat as ps

#: The valve held at its full opening (10 V: the supply port at its largest area, the exhaust shut).
FULL_OPEN = {"pdd2.k1": 0.0, "pdd2.k2": 0.0, "pdd2.k_level": 0.0, "pdd2.k3": 10.0}


def readings(paper):
    """The two readings of the paper's 6.0e5 Pa: absolute (as shipped) and gauge (plus the atmosphere)."""
    p0 = paper.supply.pressure
    return {"absolute": p0, "gauge": p0 + paper.air.p_atm}


def choked_flow(params, area):
    """Eqs 8-9 below the critical ratio, kg/s: lambda phi A p_0 sqrt(kappa/(R T_0)) (2/(kappa+1))^((k+1)/(2(k-1)))."""
    k, R, T0 = params.air.kappa, params.air.gas_constant, params.supply.temperature
    lam, phi = params.valve.contraction, params.valve.velocity_coeff
    psi_c = math.sqrt(k / (R * T0)) * (2 / (k + 1)) ** ((k + 1) / (2 * (k - 1)))  # 1/(m/s): choked flow per p A
    return lam * phi * area * params.supply.pressure * psi_c


def test_shipped_set_reads_absolute(paper):
    assert paper.supply.pressure == 6.0e5  # the paper's number, as printed (sec 2)
    assert "absolute" in paper.provenance["supply.pressure"]


def test_full_opening_flow_at_the_ride_height_scales_with_p0(paper):
    flows = {}
    for name, p0 in readings(paper).items():
        params = paper.replace({"supply.pressure": p0, **FULL_OPEN})
        res = ps.simulate(params, "pdd2", None, duration=0.002, on_at=0.0)
        p_eq = ps.equilibrium(params).p
        assert res["p"][0] == pytest.approx(p_eq, rel=1e-12)
        assert res["u"][0] == pytest.approx(params.valve.u_max)
        k = params.air.kappa
        assert p_eq / p0 < (2 / (k + 1)) ** (k / (k - 1))  # choked in both readings (0.43 and 0.37 < 0.528)
        flows[name] = float(res["mdot_supply"][0])
        assert flows[name] == pytest.approx(choked_flow(params, max(params.valve.supply_area)), rel=1e-9)
        assert res["mdot_exhaust"][0] == 0.0
    # choked: the flow per volt rises in the ratio of the supply pressures, 7.013/6 = 1.169
    p = readings(paper)
    assert flows["gauge"] / flows["absolute"] == pytest.approx(p["gauge"] / p["absolute"], rel=1e-9)


def test_pid_equilibrium_does_not_depend_on_p0(paper):
    """Same set-point; the Fig 4 run's mean chamber pressure over its last 5 s (10 periods of 2 Hz, the integrator
    settled after 7.5 integral times) is that set-point within 100 Pa (observed 14 Pa) in both readings."""
    eqs, means = [], []
    for p0 in readings(paper).values():
        params = paper.replace({"supply.pressure": p0})
        eq = ps.equilibrium(params)
        res = ps.simulate(params, "pid", ps.Sine(2.0, accel_amp=1.0), duration=20.0, on_at=5.0)
        t, p = res["t"], res["p"]
        last = t >= 15.0
        mean = float(np.trapezoid(p[last], t[last]) / (t[last][-1] - t[last][0]))
        assert abs(mean - eq.p) < 100.0
        eqs.append(eq.p)
        means.append(mean)
    assert eqs[0] == eqs[1]
    assert abs(means[0] - means[1]) < 100.0
