"""Where the seal breaks away: the load at which a slowly ramped floor acceleration first moves the passive seat.

With the stick mode, breakaway needs two things (docs/model.md, "a true stick mode"): the force the seal must
supply to hold the piston beyond F_FS (eq 11), *and* the piston, once sliding, really moving the way it is
pushed, against the kinetic seal force F_C (eq 12) and the sliding pairs' friction (eq 3's factor phi). At the
ride height the second is the larger, so the seat breaks away above F_FS, and at a load that depends on the
direction (phi differs for rising and sinking).

The closed form here is written from the paper's equations and the set's values (eqs 2, 3, 5, 11, 12), not
from the kernel; the run is the kernel's.

Load on the held seat: with the floor accelerating at a (up positive), the seat's weight and inertia need the
vertical force m (g + a); along the cylinder (virtual work, eq 2: F = n F_vertical, n = s/y) that is W + m a n,
W = m g n the cylinder force at rest. The valve is shut and the piston held, so the chamber's pressure (and with
it W's balance, F_FS and F_C) does not change until it slides.

* Sinking (a > 0, the piston pushed in, ds/dt < 0, the seal's kinetic force +F_C resisting): the seat's slip
  acceleration is negative once phi_dn (W + F_C)/n < m (g + a), i.e. m a n > phi_dn F_C + (phi_dn - 1) W.
* Rising (a < 0, pushed out, ds/dt > 0, the seal's force -F_C): positive once phi_up (W - F_C)/n > m (g + a),
  i.e. -m a n > phi_up F_C + (1 - phi_up) W.

phi_up < 1 < phi_dn is eq 3 with the dissipative sign (the power reaching the seat never exceeds what the
cylinder delivers, docs/model.md): the printed formula evaluated with sigma = -1 while rising, +1 while sinking.
"""

import math

import numpy as np
import pytest
from physics_helpers import kinetic_friction, static_friction

import pneuseat as ps

#: The floor's acceleration ramp, m/s^3: slow, so that an output sample (1 ms) spans 1e-4 m/s^2 of floor
#: acceleration, 0.016 N along the cylinder.
RAMP = 0.1
#: Output rate of the runs, samples/s.
RATE = 1000.0


def ride_geometry(params):
    """(y, s, n) at the ride height: eq 2, y = sqrt(s^2 - L^2), n = dy/ds = s/y (the oblique cylinder)."""
    c, L = params.cylinder, params.mechanism.half_link
    s = c.min_length + c.ride_position * c.stroke
    y = math.sqrt(s * s - L * L)
    return y, s, s / y


def eq3_factor(params, y, s, sigma):
    """Eq 3's sliding-pair factor as printed, (s L mu sigma + s^2 - 5L^2)/(2 y L mu sigma + s^2 - 5L^2)."""
    L, mu = params.mechanism.half_link, params.mechanism.mu
    d = s * s - 5.0 * L * L
    return (s * L * mu * sigma + d) / (2.0 * y * L * mu * sigma + d)


def thresholds(params):
    """The closed form at the ride height: dict of n, W, the equilibrium pressure, F_FS, F_C, phi_up, phi_dn and
    the breakaway loads along the cylinder, N (``up``: the seat pushed up, ``down``: pushed down), each the
    larger of F_FS and the force at which the slip acceleration becomes positive."""
    y, s, n = ride_geometry(params)
    W = params.seat.mass * 9.81 * n  # the paper's G = m g, g = 9.81 m/s^2, along the cylinder
    c = params.spring.stiffness
    s_max = params.cylinder.min_length + params.cylinder.stroke
    # eq 5 at rest, friction free: A (p - p_A) - c (s - s_max) = W
    p = params.air.p_atm + (W + c * (s - s_max)) / params.cylinder.area
    f_fs, f_c = float(static_friction(params, p)), float(kinetic_friction(params, p))
    phi_up, phi_dn = eq3_factor(params, y, s, -1.0), eq3_factor(params, y, s, 1.0)
    slide_up = phi_up * f_c + (1.0 - phi_up) * W
    slide_dn = phi_dn * f_c + (phi_dn - 1.0) * W
    return {"n": n, "W": W, "p": p, "F_FS": f_fs, "F_C": f_c, "phi_up": phi_up, "phi_dn": phi_dn,
            "up": max(f_fs, slide_up), "down": max(f_fs, slide_dn)}  # fmt: skip


def ramp_run(params, sign):
    """The passive seat (valve shut) at rest at its equilibrium, the floor's acceleration ramped at sign * RAMP."""
    t = np.array([0.0, 10.0])
    floor = ps.Tabulated(t, sign * RAMP * t, name="ramp")
    a_end = 1.3 * thresholds(params)["down"] / (params.seat.mass * ride_geometry(params)[2])
    opts = ps.SolverOptions(output_rate=RATE)
    return ps.simulate(params, "passive", floor, duration=a_end / RAMP, options=opts)


def first_motion(params, res):
    """(k, load at sample k - 1, load at sample k): k the first output sample not in stick; the load is the
    floor's m a along the cylinder, m a n at the ride height (N)."""
    mode = res["mode"]
    moving = np.flatnonzero(mode != 0)
    assert moving.size, "the seat never broke away"
    k = int(moving[0])
    n = ride_geometry(params)[2]
    load = params.seat.mass * res["z_acc"] * n
    return k, float(load[k - 1]), float(load[k])


def test_the_closed_form_at_the_ride_height(paper):
    """The numbers docs/model.md states, and the facts the derivation rests on."""
    th = thresholds(paper)
    eq = ps.equilibrium(paper)
    assert th["n"] == pytest.approx(eq.lever, rel=1e-12)
    assert th["W"] == pytest.approx(eq.force, rel=1e-9)
    assert th["p"] == pytest.approx(eq.p, rel=1e-9)
    assert th["phi_up"] < 1.0 < th["phi_dn"]  # dissipative both ways
    # both directions break away above F_FS: the kinetic seal force plus the sliding pairs set the threshold
    assert th["up"] > th["F_FS"] + 4.0 and th["down"] > th["F_FS"] + 4.0
    assert th["down"] - th["up"] > 2.0  # and it depends on the direction


@pytest.mark.parametrize("direction", ["down", "up"])
def test_a_ramped_load_breaks_the_seat_away_at_the_closed_form(paper, direction):
    """The load at the first sample out of stick brackets the closed-form threshold, and is not F_FS."""
    sign = 1.0 if direction == "down" else -1.0  # floor accelerating up: the seat's inertia pushes it down
    th = thresholds(paper)
    res = ramp_run(paper, sign)
    k, before, after = first_motion(paper, res)
    # held until then: not a micrometre of motion, the pressure untouched (valve shut, piston held)
    eq = ps.equilibrium(paper)
    assert np.max(np.abs(res["y"][:k] - eq.y)) < 1e-9
    assert np.max(np.abs(res["p"][:k] - eq.p)) < 1e-6 * eq.p
    # then it slides the way it is pushed (slip down is mode -1: the cylinder shortens) and keeps moving
    assert res["mode"][k] == -sign
    assert np.all(res["mode"][k:] == -sign)
    assert -sign * (res["y"][-1] - eq.y) > 1e-5
    # the threshold lies between the loads of the last held and the first sliding sample: one output period of
    # the ramp, m RAMP n / RATE = 0.016 N, plus 1e-4 relative for the event's location and the interpolation
    step = paper.seat.mass * RAMP * th["n"] / RATE
    assert step < 0.02 and abs(after) - abs(before) <= 1.01 * step
    tol = 1e-4 * th[direction]
    assert abs(before) - tol <= th[direction] <= abs(after) + tol
    # not F_FS: breakaway at F_FS would have happened 5-7 N of load earlier
    assert abs(before) > th["F_FS"] + 4.0


def test_without_the_sliding_pairs_the_seal_breaks_away_at_F_FS(paper):
    """mu = 0: sliding meets only F_C < F_FS, so the threshold is F_FS itself (the max of the closed form), both
    ways."""
    params = paper.replace({"mechanism.mu": 0.0})
    th = thresholds(params)
    assert th["phi_up"] == th["phi_dn"] == 1.0
    assert th["F_C"] < th["F_FS"] and th["up"] == th["down"] == th["F_FS"]
    step = params.seat.mass * RAMP * th["n"] / RATE
    for sign in (1.0, -1.0):
        res = ramp_run(params, sign)
        k, before, after = first_motion(params, res)
        assert res["mode"][k] == -sign
        tol = 1e-4 * th["F_FS"]
        assert abs(before) - tol <= th["F_FS"] <= abs(after) + tol
        assert abs(after) - abs(before) <= 1.01 * step


def held_at_constant_pressure(params, dy, seal_only=False):
    """Closed form: whether the piston, at rest at y0 + dy with the chamber at the equilibrium pressure, stays
    held. It breaks away only if the holding force m g n - F (eq 5 at rest, F = A (p - p_A) - c (s - s_max))
    exceeds F_FS *and* sliding the way it is pushed accelerates it: phi_dn (F + F_C)/n < m g (down) or
    phi_up (F - F_C)/n > m g (up). F_FS and F_C stay those of the equilibrium pressure. ``seal_only``: the
    first condition alone (breakaway at F_FS)."""
    th = thresholds(params)
    y0, _, _ = ride_geometry(params)
    L, c = params.mechanism.half_link, params.spring.stiffness
    y = y0 + dy
    s = math.sqrt(y * y + L * L)
    n = s / y
    s_max = params.cylinder.min_length + params.cylinder.stroke
    F = params.cylinder.area * (th["p"] - params.air.p_atm) - c * (s - s_max)
    weight = params.seat.mass * 9.81
    hold = weight * n - F
    if abs(hold) < th["F_FS"]:
        return True
    if seal_only:
        return False
    if hold > 0.0:  # pushed down
        return not eq3_factor(params, y, s, 1.0) * (F + th["F_C"]) / n < weight
    return not eq3_factor(params, y, s, -1.0) * (F - th["F_C"]) / n > weight


def band_edge(held, lo, hi):
    """The displacement between lo (held) and hi (not held) where ``held`` changes, m, by bisection to 1 nm."""
    assert held(lo) and not held(hi)
    while abs(hi - lo) > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if held(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def kernel_held(params):
    """held(dy): the kernel's choice at rest (solve/events.choose_mode) for the seat at y0 + dy, the pressure at
    the equilibrium's."""
    from pneuseat.excitation import Rest
    from pneuseat.layout import D_MODE, MODE_STICK, N_AUX, X_Y
    from pneuseat.model import signals
    from pneuseat.solve.events import choose_mode
    from pneuseat.solve.record import build_record, initial_state

    P, eq = build_record(params, "passive", Rest(), 1.0)
    x, d = initial_state(params, eq)
    d[D_MODE] = MODE_STICK
    aux = np.empty(N_AUX)

    def held(dy):
        x[X_Y] = dy
        signals(0.0, x, d, P, aux)
        return choose_mode(aux) == MODE_STICK

    return held


#: Displacements from the ride height bracketing the dead band's edges, m.
BRACKET = 0.035


def dead_band(held):
    """(lower, upper) edge of the band of heights about the ride height where ``held``, m."""
    return band_edge(held, 0.0, -BRACKET), band_edge(held, 0.0, BRACKET)


def test_the_dead_band_at_constant_pressure(paper):
    """At the equilibrium pressure held constant (docs/controllers.md: the PID's levelling at rest) the seat stays
    wherever it is put within a band set by the breakaway thresholds, wider than F_FS alone would give, both
    ways; the kernel's mode choice has the closed form's edges."""
    below, above = dead_band(lambda dy: held_at_constant_pressure(paper, dy))
    k_below, k_above = dead_band(kernel_held(paper))
    assert k_below == pytest.approx(below, abs=1e-8) and k_above == pytest.approx(above, abs=1e-8)
    s_below, s_above = dead_band(lambda dy: held_at_constant_pressure(paper, dy, seal_only=True))
    assert below < s_below - 5e-4 and above > s_above + 2e-3
