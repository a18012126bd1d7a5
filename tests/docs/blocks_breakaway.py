"""Where the seal breaks away: the measured block of docs/model.md's breakaway bullet (the closed form of eqs 3,
11, 12 at the ride height and a slowly ramped floor load on the passive seat, required to agree) and the pin of
docs/controllers.md's dead band at constant pressure (the kernel's mode choice at rest, bisected).
tests/physics/test_breakaway.py checks both against the paper's equations written out."""

from __future__ import annotations

import math

import measured
import numpy as np
import runs_b as rb
from runs_b import require, wrap

PAGE = "docs/model.md"
CONTROLLERS = "docs/controllers.md"
#: The floor's acceleration ramp, m/s^3, and the output rate, samples/s (one sample: 0.016 N of load).
RAMP, RATE = 0.1, 1000.0


def closed_form() -> dict[str, float]:
    """n, W = m g n, F_FS, F_C, eq 3's phi sinking and rising (the dissipative sign) and the breakaway loads
    along the cylinder, N: sinking max(F_FS, phi_dn F_C + (phi_dn - 1) W), rising max(F_FS, phi_up F_C + (1 -
    phi_up) W); the floor accelerations that load the held seat so, m/s^2."""
    import pneuseat as ps
    from pneuseat.physics.kinematics import KIND_CODES, paper_friction_factor

    p = rb.paper()
    eq = ps.equilibrium(p)
    fr, m = p.friction, p.mechanism
    circ = 2 * math.sqrt(math.pi * p.cylinder.area)
    f_fs = circ * (fr.f_static + fr.k_static * eq.gauge)
    f_c = circ * (fr.f_kinetic + fr.k_kinetic * eq.gauge)
    kind = KIND_CODES[m.kind]
    phi_dn = paper_friction_factor(kind, m.half_link, m.mu, eq.y, eq.s, 1.0)  # dissipative: the printed +1
    phi_up = paper_friction_factor(kind, m.half_link, m.mu, eq.y, eq.s, -1.0)
    require(phi_up < 1.0 < phi_dn, "eq 3's factor is not dissipative both ways at the ride height")
    W = eq.force
    down = max(f_fs, phi_dn * f_c + (phi_dn - 1.0) * W)
    up = max(f_fs, phi_up * f_c + (1.0 - phi_up) * W)
    mn = p.seat.mass * eq.lever
    return {"n": eq.lever, "W": W, "F_FS": f_fs, "F_C": f_c, "phi_dn": phi_dn, "phi_up": phi_up, "down": down,
            "up": up, "a_down": down / mn, "a_up": up / mn, "a_FS": f_fs / mn}  # fmt: skip


def ramp_breakaway(sign: float) -> tuple[float, float]:
    """(load at the last held sample, at the first sliding one) along the cylinder, N, for the passive seat at rest
    under a floor acceleration ramped at sign * RAMP (positive: the floor accelerates up, the seat is pushed
    down)."""
    import pneuseat as ps

    p = rb.paper()
    eq = ps.equilibrium(p)
    t = np.array([0.0, 10.0])
    res = ps.simulate(p, "passive", ps.Tabulated(t, sign * RAMP * t, name="ramp"), duration=5.0,
                      options=ps.SolverOptions(output_rate=RATE))  # fmt: skip
    moving = np.flatnonzero(res["mode"] != 0)
    require(moving.size > 0, "the ramped load never broke the seat away")
    k = int(moving[0])
    require(res["mode"][k] == -sign, "the seat broke away the wrong way")
    load = np.abs(p.seat.mass * res["z_acc"] * eq.lever)
    return float(load[k - 1]), float(load[k])


@measured.block("model-breakaway", PAGE)
def breakaway_bullet() -> str:
    """The breakaway bullet of the stick mode: the effective static threshold in both directions, with the run."""
    c = closed_form()
    for key, sign in (("down", 1.0), ("up", -1.0)):
        before, after = ramp_breakaway(sign)
        tol = 1e-4 * c[key]
        require(before - tol <= c[key] <= after + tol, f"the ramp breaks away {key} at {before:.3f} N, not {c[key]}")
    require(min(c["up"], c["down"]) > c["F_FS"] + 1.0, "breakaway is at F_FS")
    text = (
        "* **breakaway**: when |F_hold| exceeds F_FS *and* the slip acceleration the way the piston is pushed is "
        "positive (a located event on `max(F_FS − |F_hold|, −σ m d²y/dt²|slip)`). The piston slides the way the net "
        "force pushes it, from rest: the stick mode's residual creep velocity (≤ µm/s) is set to zero at breakaway. "
        "At the ride height the second condition is the stricter one, so the seal breaks away above F_FS: sliding, "
        "the piston meets the kinetic seal force F_C and the sliding pairs, whose eq 3 factor φ (with the "
        "dissipative sign: φ↓ sinking, φ↑ rising) scales the whole cylinder force W = G n = "
        f"{c['W']:.0f} N (n = {c['n']:.3f}). With the load on the held seat grown by ΔL along the cylinder (m a n "
        "for a floor acceleration a, up positive), the seat slides down once "
        f"ΔL > φ↓ F_C + (φ↓ − 1) W = {c['phi_dn']:.4f} · {c['F_C']:.1f} + {c['phi_dn'] - 1:.4f} · {c['W']:.0f} "
        f"= **{c['down']:.1f} N**, and up once −ΔL > φ↑ F_C + (1 − φ↑) W = {c['phi_up']:.4f} · {c['F_C']:.1f} + "
        f"{1 - c['phi_up']:.4f} · {c['W']:.0f} = **{c['up']:.1f} N**; not at F_FS = {c['F_FS']:.1f} N. In floor "
        f"acceleration: {c['a_down']:.2f} m/s² up or {c['a_up']:.2f} m/s² down, where F_FS alone would give "
        f"{c['a_FS']:.2f} m/s². A floor acceleration ramped at {RAMP:g} m/s³ breaks the passive seat away at these "
        "loads within one output sample (`tests/physics/test_breakaway.py`)."
    )
    return wrap(text)


def _band_edge(held, lo: float, hi: float) -> float:
    """The displacement between lo (held) and hi (not) where ``held`` changes, m, bisected to 1 nm."""
    require(held(lo) and not held(hi), "the dead band's bracket does not hold the edge")
    while abs(hi - lo) > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if held(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def dead_band() -> dict[str, float]:
    """The band of heights about the ride height where the seat at rest stays held with the chamber at the
    equilibrium pressure, m: the kernel's choice at rest (``choose_mode``), and where |F_hold| < F_FS alone."""
    from pneuseat.excitation import Rest
    from pneuseat.layout import A_FFS, A_FHOLD, D_MODE, MODE_STICK, N_AUX, X_Y
    from pneuseat.model import signals
    from pneuseat.solve.events import choose_mode
    from pneuseat.solve.record import build_record, initial_state

    p = rb.paper()
    P, eq = build_record(p, "passive", Rest(), 1.0)
    x, d = initial_state(p, eq)
    d[D_MODE] = MODE_STICK
    aux = np.empty(N_AUX)

    def at(dy: float) -> np.ndarray:
        x[X_Y] = dy
        signals(0.0, x, d, P, aux)
        return aux

    def held(dy: float) -> bool:
        return choose_mode(at(dy)) == MODE_STICK

    def seal(dy: float) -> bool:
        a = at(dy)
        return abs(a[A_FHOLD]) < a[A_FFS]

    r = 0.035
    return {"below": _band_edge(held, 0.0, -r), "above": _band_edge(held, 0.0, r),
            "seal_below": _band_edge(seal, 0.0, -r), "seal_above": _band_edge(seal, 0.0, r)}  # fmt: skip


@measured.pin("controllers-dead-band", CONTROLLERS, "the PID levelling's dead band at constant pressure")
def dead_band_phrase() -> list[str]:
    """The dead band's edges as docs/controllers.md states them, mm."""
    b = dead_band()
    return [
        f"from {-1e3 * b['below']:.1f} mm below to {1e3 * b['above']:.1f} mm above the ride height",
        f"F_FS alone would give {-1e3 * b['seal_below']:.1f} and {1e3 * b['seal_above']:.1f} mm",
    ]
