#!/usr/bin/python3
"""Plot of `shearsim accuracy --csv` output: error of each mean against wall time per strain.

Usage: plot_accuracy.py table.csv plot.png   (Debian: python3-matplotlib)
Each point is one dt; the error is |mean(dt) - mean(smallest dt)| relative to the reference
mean, with the run's own relative standard error drawn as a dashed line of the same colour.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    rows = [r for r in csv.DictReader(open(src)) if r["status"] == "ok"]
    if len(rows) < 2:
        sys.exit("plot_accuracy: need at least two successful runs in " + src)
    ref = rows[0]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for key, label, colour in [("nC", "n_C", "C0"), ("rhoEE", "rho_EE", "C1"), ("shear_stress", "shear stress", "C2")]:
        mean_key = "mean_" + key + ("_Pa" if key != "nC" else "")
        refmean = abs(float(ref[mean_key])) or 1.0
        xs = [float(r["wall_s_per_strain"]) for r in rows[1:]]
        # an error of exactly 0 (identical means) has no place on a log axis: left out
        errs = [float(r["err_" + key]) / refmean or float("nan") for r in rows[1:]]
        ses = [float(r["se_" + key]) / refmean for r in rows[1:]]
        ax.loglog(xs, errs, "o-", color=colour, label=label + " |error|")
        ax.loglog(xs, ses, "--", color=colour, alpha=0.6, label=label + " std. error")
        for x, e, r in zip(xs, errs, rows[1:]):
            ax.annotate("dt=%g" % float(r["dt_s"]), (x, e), fontsize=7, textcoords="offset points", xytext=(3, 3))
    ax.set_xlabel("wall time per unit strain (s)")
    ax.set_ylabel("relative deviation from dt = %g s" % float(ref["dt_s"]))
    ax.set_title("error against run time")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
