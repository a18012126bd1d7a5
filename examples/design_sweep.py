"""A design sweep: dead volume x operator mass
===========================================

A small design study: dead volume x operator mass on the EM3 input class, passive against PID.

Runs the sweep on two local worker processes into a temporary folder, prints the table and the report's
sensitivities, and (with show_plot) opens the heat map of the SEAT value.
"""

import tempfile

import pneuseat as ps

STUDY = {
    "params": "paper",
    "controllers": ["passive", "pid"],
    "metrics": ["seat_value", "a_w", "end_stop_hits"],
    "excitations": [{"input": "EM3", "duration": 20, "seed": 1}],
    "vary": {"cylinder.dead_volume": [2e-4, 3e-4, 4e-4], "seat.mass": [65.0, 85.0, 105.0]},
}


def main(show_plot: bool = True):
    with tempfile.TemporaryDirectory(prefix="pneuseat-example-") as out:
        df = ps.sweep(STUDY, out_dir=out, workers=2)
        print(
            df[["cylinder.dead_volume", "seat.mass", "controller", "seat_value", "a_w", "status"]].to_string(
                index=False
            )
        )
        rep = ps.sweep_report(out, metric="seat_value", top=3)
        for r in rep["sensitivities"]:
            if r["metric"] == "seat_value":
                print(
                    f"SEAT value vs {r['parameter']}: Spearman rho {r['spearman_rho']:+.2f}, "
                    f"main effect {r['main_effect']:.3f}"
                )
        if show_plot:
            import matplotlib.image as mpimg
            import matplotlib.pyplot as plt

            plt.imshow(mpimg.imread(f"{out}/heatmap_seat_value.png"))
            plt.axis("off")
            plt.show()


if __name__ == "__main__":
    main()
