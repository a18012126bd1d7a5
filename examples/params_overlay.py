"""A parameter overlay
===================

A parameter overlay: a TOML file that changes only what it names (here a heavier operator) on top of "paper".

python examples/params_overlay.py
"""

import tempfile
from pathlib import Path

import pneuseat as ps

OVERLAY = """\
# A heavier operator; everything else comes from the base set.
base = "paper"

[seat]
mass = 120.0  # kg | example: a 120 kg operator
"""


def main(show_plot=True, out_dir=None):
    """Write the overlay, load it, compare the equilibrium pressures, run the passive seat; return the Result."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "heavy_operator.toml"
        path.write_text(OVERLAY)
        heavy = ps.load_params(path)
    paper = ps.load_params("paper")
    p_paper, p_heavy = ps.equilibrium(paper).gauge, ps.equilibrium(heavy).gauge
    print(
        f"seat.mass {paper.seat.mass:g} kg -> {heavy.seat.mass:g} kg ({heavy.provenance['seat.mass']}): "
        f"equilibrium gauge pressure {p_paper / 1e5:.3f} bar -> {p_heavy / 1e5:.3f} bar"
    )
    result = ps.simulate(heavy, controller="passive", excitation=ps.Sine(freq_hz=2.0, accel_amp=1.0), duration=10.0)
    summary = result.summary()
    print(
        f"passive seat, {summary['excitation']}: r.m.s. operator acceleration over the last "
        f"{summary['window_s']:g} s = {summary['a_rms_after']:.3f} m/s^2"
    )
    if show_plot or out_dir is not None:
        result.plot(out_dir=out_dir, show=show_plot)
    return result


if __name__ == "__main__":
    main()
