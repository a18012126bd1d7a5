"""The paper's whole study
=======================

The paper's whole study (Figs 4-7, the claims table, report.md/report.html) from Python.

python examples/paper_study.py            # into a temporary folder; main(out_dir="pneuseat-study") keeps it
"""

import tempfile

import pneuseat as ps
from pneuseat.study import run_study


def main(show_plot=True, out_dir=None, points=40):
    """Run the study (into a temporary folder unless out_dir is given) and print the claims; return the result."""
    out_dir = out_dir or tempfile.mkdtemp(prefix="pneuseat-study-")
    result = run_study(out_dir, params=ps.load_params("paper"), points=points)
    for c in result.claims:
        print(
            f"[{'holds' if c.holds else 'FAILS'}] rank {c.rank}: {c.paper}\n      measured: {c.measured}"
            + (f"\n      note: {c.note}" if not c.holds else "")
        )
    print(f"report: {result.files[0].parent / 'report.html'}")
    if show_plot:  # the study's figures as it wrote them
        import matplotlib.image as mpimg
        import matplotlib.pyplot as plt

        for png in sorted(p for p in result.files if p.suffix == ".png"):
            plt.figure(figsize=(10, 6))
            plt.imshow(mpimg.imread(png))
            plt.axis("off")
        plt.show()
    return result


if __name__ == "__main__":
    main()
