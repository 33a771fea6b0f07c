#!/usr/bin/python3
"""Pictures of a state diagram from `quakes diagram` CSV (the paper's Figs. 2a, 3a/b, 4).

    plot_diagram.py diagram.csv diagram.png

One row of panels: mean n_C, mean rho_EE and C(drho_EE, dn_C) against the friction parameter
(Sl for sh, log axis; mu0 for ch), one line per phi and wall speed, error bars the standard
error over seeds (none for one seed), each point's marker the majority regime. Needs Debian's python3-matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {  # quakes' regime names (quakes/analysis/regime.cpp)
    "full_friction": ("s", "full friction"),
    "type_I_quaking": ("^", "Type-I quaking"),
    "mixed": ("D", "mixed"),
    "type_II_quaking": ("v", "Type-II quaking"),
    "fully_unjammed": ("o", "fully unjammed"),
    "free_slipping": ("P", "free slipping"),
    "undetermined": ("$?$", "undetermined (too little data)"),
}


def read(path):
    rows = []
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    for r in csv.DictReader(lines):
        rows.append(r)
    return rows


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_diagram.py diagram.csv diagram.png")
    rows = read(sys.argv[1])
    if not rows:
        sys.exit(f"{sys.argv[1]}: no grid points")
    control = rows[0]["control_name"]
    panels = [("mean_nC", "se_nC", "mean n_C"), ("mean_rhoEE", "se_rhoEE", "mean rho_EE (Pa)"),
              ("corr_drho_dn", "se_corr_drho_dn", "C(drho_EE, dn_C)")]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6))
    # one line per (phi, wall speed): a path at another U is another line
    lines = sorted({(r["phi"], r["wall_speed"]) for r in rows}, key=lambda k: (-float(k[0]), float(k[1])))
    seen = set()
    for phi, u in lines:
        sub = sorted((r for r in rows if (r["phi"], r["wall_speed"]) == (phi, u)), key=lambda r: num(r["control"]))
        xs = [num(r["control"]) for r in sub]
        for ax, (m, se, label) in zip(axes, panels):
            ys = [num(r[m]) for r in sub]
            es = [0 if math.isnan(num(r[se])) else num(r[se]) for r in sub]
            line = ax.errorbar(xs, ys, yerr=es, lw=1, capsize=2, label=f"phi = {float(phi):.3f}, U = {float(u):g} m/s")
            for x, y, r in zip(xs, ys, sub):
                mk, name = MARKERS.get(r["regime"], ("x", r["regime"]))
                ax.plot([x], [y], marker=mk, ls="none", color=line[0].get_color(), ms=6,
                        label=name if (ax is axes[0] and name not in seen) else None)
                if ax is axes[0]:
                    seen.add(name)
            ax.set_xlabel("Sl" if control == "Sl" else control)
            ax.set_ylabel(label)
            if all(x > 0 for x in xs) and max(xs) >= 20 * min(xs):  # Sl, or mu0 over decades
                ax.set_xscale("log")
            if m == "mean_rhoEE" and all(y > 0 for y in ys if not math.isnan(y)):
                ax.set_yscale("log")
    axes[-1].axhline(0, color="0.6", lw=0.5)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{os.path.basename(sys.argv[1])}: {len(rows)} grid points; markers: majority regime over seeds",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
