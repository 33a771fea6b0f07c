#!/usr/bin/python3
"""The rate question: each quantity against the wall speed U at fixed Sl, from committed
campaign summaries (workflow/rate.yaml and workflow/paper-paths.yaml), one curve per (phi, Sl).

    plot_rate.py OUT.png OUT.csv SUMMARY.json ...

Points are grouped by (phi on 4 decimals, Sl, U); seeds are averaged, with the standard error
sd/sqrt(n) as error bar (none for one seed). Panels: the steady final-window n_C and rho_EE,
C(drho_EE, dn_C), the median and 99th percentile of the kinetic-to-elastic energy ratio, the
median inertia number, and the share of Type-I among the n_C-jump events. The CSV holds the
same numbers, with the labels of the seeds. Needs Debian's python3-matplotlib and numpy.
"""
import csv
import json
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PANELS = [("mean_nC", "n_C (final window)", False), ("mean_rhoEE", "rho_EE (Pa)", True),
          ("corr", "C(drho_EE, dn_C)", False), ("ke_median", "rho_K / rho_EE, median", True),
          ("ke_p99", "rho_K / rho_EE, 99th percentile", True), ("I_median", "inertia number, median", True),
          ("type1_share", "Type-I share of n_C-jump events", False)]


def load(path):
    with open(path) as f:
        d = json.loads(f.readline())
    p, q = d["point"], d["quasi_static"]
    n1, n2 = p["n_type1"], p["n_type2"]
    return {"phi": round(p["phi"], 4), "sl": p["control"], "u": p["wall_speed"], "seed": p["seed"],
            "mean_nC": p["mean_nC"], "mean_rhoEE": p["mean_rhoEE"], "corr": p["corr_drho_dn"],
            "ke_median": q["kinetic_to_elastic"]["median"], "ke_p99": q["kinetic_to_elastic"]["p99"],
            "I_median": q["median"], "type1_share": n1 / (n1 + n2) if n1 + n2 else float("nan"),
            "regime": p["regime"]}


def main():
    if len(sys.argv) < 4:
        sys.exit("usage: plot_rate.py OUT.png OUT.csv SUMMARY.json ...")
    groups = defaultdict(list)
    for path in sys.argv[3:]:
        r = load(path)
        groups[(r["phi"], r["sl"], r["u"])].append(r)
    rows = []
    for (phi, sl, u), rs in sorted(groups.items()):
        row = {"phi": phi, "sl": sl, "u": u, "n_seeds": len(rs), "regimes": " ".join(sorted(r["regime"] for r in rs))}
        for k, _, _ in PANELS:
            v = np.array([r[k] for r in rs], dtype=float)
            row[k] = float(np.mean(v))
            row["se_" + k] = float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
        rows.append(row)
    with open(sys.argv[2], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    fig, axes = plt.subplots(2, 4, figsize=(17, 7.5))
    curves = sorted({(r["phi"], r["sl"]) for r in rows})
    for ax, (k, label, logy) in zip(axes.ravel(), PANELS):
        for phi, sl in curves:
            sub = sorted((r for r in rows if (r["phi"], r["sl"]) == (phi, sl)), key=lambda r: r["u"])
            us = [100 * r["u"] for r in sub]  # cm/s
            ys = [r[k] for r in sub]
            es = [0 if math.isnan(r["se_" + k]) else r["se_" + k] for r in sub]
            ax.errorbar(us, ys, yerr=es, marker="o", capsize=2, label=f"phi {phi:g}, Sl {sl:g}")
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel("U (cm/s)")
        ax.set_ylabel(label)
    axes.ravel()[-1].axis("off")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("fixed Sl (V_c = U / Sl scales with U): seeds averaged, error bars = standard errors", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=100)


if __name__ == "__main__":
    main()
