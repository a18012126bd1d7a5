"""Fitting the model to rig records
================================

Fit the model to a seat's rig records: the dead volume and the viscous coefficient of eq 5, with 95 % intervals,
their correlation, and a validation on a held-out record.

No rig ships with pneuseat, so the "rig" here is the model itself with known values (dead volume 0.55 L, viscous
coefficient 950 N s/m instead of the paper set's 0.4 L and 700 N s/m) and sensor noise: the fit must give the known
values back within its intervals. With real records, skip step 1 and pass your CSV files (docs/fitting.md).
The same from the command line:

    pneuseat fit --data rig-1.csv --validate rig-2.csv --fit cylinder.dead_volume=1e-4:1e-3 \
        --fit cylinder.viscous=100:3000 --skip 1 --out fit-out

    python examples/fit_rig_data.py
"""

import tempfile
from pathlib import Path

import pneuseat as ps
from pneuseat.fitting.synthetic import synthetic_record, write_record

TRUTH = {"cylinder.dead_volume": 5.5e-4, "cylinder.viscous": 950.0}
BOUNDS = {"cylinder.dead_volume": (1e-4, 1e-3), "cylinder.viscous": (100.0, 3000.0)}
DURATION, RATE, SEEDS = 20.0, 500.0, (1, 2)


def rig_records():
    """The rig's records: one EM3 floor of each seed, the seat acceleration, stroke and chamber pressure with the
    sensor noise of pneuseat.fitting.synthetic."""
    rig = ps.load_params("paper").replace(TRUTH)  # the seat on the rig (unknown to the fit)
    return [
        synthetic_record(rig, "passive", ps.class_floor("EM3", DURATION, seed=s), DURATION, rate=RATE, seed=s,
                         name=f"rig-{s}")
        for s in SEEDS
    ]  # fmt: skip


def main(show_plot=True):
    """Write two synthetic rig records, fit on the first, validate on the second; return the FitResult."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        # 1. two records on EM3 floors of different seeds, written as a rig's CSV files
        for rec in rig_records():
            write_record(rec, folder / f"{rec.name}.csv")
        # 2. the fit, from the paper set's values, with the records' noise estimated from the records themselves
        result = ps.fit([folder / "rig-1.csv"], BOUNDS, params="paper", validate=[folder / "rig-2.csv"], skip=1.0)
        print("\n".join(result.summary_lines()))
        for name, value in TRUTH.items():
            lo, hi = result.intervals[name]
            print(f"{name}: truth {value:g}, inside the 95 % interval: {lo <= value <= hi}")
        corr = result.uncertainty.correlation[0, 1]
        print(f"correlation of the two estimates: {corr:+.2f}; warnings: {result.warnings or 'none'}")
        # 3. fit.toml is an overlay on the paper set: --params fit-out/fit.toml, or load_params
        paths = result.write(folder / "fit-out")
        fitted = ps.load_params(folder / "fit-out" / "fit.toml")
        print(f"wrote {len(paths)} files; fit.toml loads: dead volume {fitted.cylinder.dead_volume:.4g} m^3")
        if show_plot:  # the figures of report.html: measured against simulated, the residuals' spectra
            import matplotlib.image as mpimg
            import matplotlib.pyplot as plt

            for png in sorted(p for p in paths if p.suffix == ".png"):
                plt.figure(figsize=(10, 6))
                plt.imshow(mpimg.imread(png))
                plt.axis("off")
            plt.show()
    return result


if __name__ == "__main__":
    main()
