"""Stability: poles, margins and the stable region
===============================================

Stability of every controller on the linearised seat: poles, gain and phase margins, and the stable region
over two gains (for LQR and self-tuning: two design parameters) with the paper set's operating point marked.

    python examples/stability_map.py
"""

import tempfile
from pathlib import Path

import pneuseat as ps
from pneuseat.stability import DEFAULT_MAP_GAINS, scale_gains, stability_map, stability_margins


def main(show_plot=True):
    """Print the margins of each controller and map it over two parameters; return {controller: (margins, map)}."""
    params = ps.load_params("paper")
    out = {}
    for controller, gains in DEFAULT_MAP_GAINS.items():
        m = stability_margins(params, controller)
        print(m.summary())
        if controller == "pdd2":
            # the meaning of the gain margin: every loop gain x GM puts a pole pair on the imaginary axis
            at = ps.linearize(scale_gains(params, controller, m.gain_margin), controller)
            print(f"  check: gains x {m.gain_margin:.4g} -> max Re p = {max(p.real for p in at.poles):.2e} 1/s")
        sm = stability_map(params, controller, gains=gains)
        print(
            f"  map over {sm.names[0]}, {sm.names[1]} (0.01x-100x within the allowed values, "
            f"{sm.x.size}x{sm.y.size} points): "
            f"{100 * sm.stable_fraction:.0f} % stable, {sm.elapsed_s:.2f} s"
        )
        if show_plot:
            sm.plot(show=True)
        else:
            with tempfile.TemporaryDirectory() as tmp:  # nothing left in the working directory
                png = sm.plot(Path(tmp) / f"stability_{controller}.png")
                print(f"  figure drawn: {png.name}, {png.stat().st_size // 1024} kB")
        out[controller] = (m, sm)
    print(stability_margins(params, "passive").summary())
    return out


if __name__ == "__main__":
    main()
