"""The user's seat: hardware components
====================================

The user's seat: the shipped set "air-spring-seat" (air spring, reservoir, damper, ISO 6358 valve, hose, tank)
beside the paper's seat, and one component tried on the paper's seat with ParameterSet.replace (as --set does).

python examples/hardware_seat.py
"""

import numpy as np

import pneuseat as ps


def main(show_plot=True, out_dir=None):
    """Print both sets' passive resonance and isolation frequency, a PID run's air and supply figures on the air
    seat, and the paper seat with a 0.2 L reservoir in place of 0.2 L of its dead volume; return the curves."""
    freqs = np.geomspace(0.5, 8.0, 12)
    curves = {}
    for name in ("paper", "air-spring-seat"):
        params = ps.load_params(name)
        tr = ps.transmissibility(params, ["passive"], freqs)
        curves[name] = tr
        print(
            f"{name}: {params.actuator.kind}, passive resonance {tr.resonance_hz['passive']:.2f} Hz, "
            f"peak {tr.peak['passive']:.2f}, isolates above {tr.isolation_above_hz['passive']:.2f} Hz"
        )
    air = ps.load_params("air-spring-seat")
    run = ps.simulate(air, "pid", ps.Sine(2.0), duration=8.0, on_at=3.0)
    s = run.summary()
    print(
        f"air-spring-seat, PID at 2 Hz: supply {s['supply_pressure_min'] / 1e5:.2f} bar at least (regulator "
        f"{air.supply.regulator_pressure / 1e5:.2f} bar), tank {run['p_tank'][-1] / 1e5:.3f} bar at the end, "
        f"reservoir swing {np.ptp(run['p_reservoir']) / 1e3:.1f} kPa, damper {run['damper_energy'][-1]:.1f} J"
    )
    split = ps.load_params("paper").replace(
        {"cylinder.dead_volume": 2.0e-4, "reservoir.volume": 2.0e-4, "reservoir.orifice_diameter": 0.003},
        source="example",
    )
    tr = ps.transmissibility(split, ["passive"], freqs)
    print(
        f"paper with a 0.2 L reservoir behind 3 mm: resonance {tr.resonance_hz['passive']:.2f} Hz, "
        f"peak {tr.peak['passive']:.2f} (the orifice damps the two-volume spring)"
    )
    if show_plot or out_dir:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots()
        for name, c in curves.items():
            ax.loglog(c.freqs_hz, c.curves["passive"], label=f"{name}, passive")
        ax.loglog(tr.freqs_hz, tr.curves["passive"], "--", label="paper + 0.2 L reservoir")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("transmissibility [-]")
        ax.legend()
        if out_dir:
            fig.savefig(f"{out_dir}/hardware_seat.png", dpi=120)
        if show_plot:
            plt.show()
        else:
            plt.close(fig)
    return curves


if __name__ == "__main__":
    main()
