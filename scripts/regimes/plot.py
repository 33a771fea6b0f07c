#!/usr/bin/python3
"""Plots the regime table (scripts/regimes/table.py) as the paper's Figs. 3 (right panels) and 4:
mean n_C, mean rho_EE and C(drho_EE, dn_C) against Sl along phi = 0.671 and 0.622, each point
marked by its regime.

    /usr/bin/python3 scripts/regimes/plot.py [data-samples/regimes]"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
d = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "data-samples", "regimes")
rows = list(csv.DictReader(open(os.path.join(d, "table.csv"))))
MARK = {"full_friction": "s", "type_I_quaking": "^", "mixed": "D", "type_II_quaking": "v",
        "fully_unjammed": "o", "free_slipping": "x", "undetermined": "$?$"}
COLOUR = {0.671: "tab:blue", 0.622: "tab:red"}
fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
for phi in (0.671, 0.622):
    # one row per Sl: the campaign's own (extra runs at another wall speed say so in "paper")
    pts = sorted((r for r in rows if abs(float(r["phi"]) - phi) < 1e-6 and not r["paper"].startswith("(another wall speed")),
                 key=lambda r: float(r["Sl"]))
    sl = [float(r["Sl"]) for r in pts]
    for k, (key, err, label, log) in enumerate([("mean_nC", "mean_nC_err", "mean n_C", False),
                                                 ("mean_rhoEE_Pa", "mean_rhoEE_err", "mean rho_EE (Pa)", True),
                                                 ("C", "C_err", "C(drho_EE, dn_C)", False)]):
        y = [float(r[key]) for r in pts]
        e = [float(r[err]) if r[err] not in ("", "nan") else 0.0 for r in pts]
        ax[k].errorbar(sl, y, yerr=e, color=COLOUR[phi], lw=1, capsize=2, label="phi = %.3f" % phi)
        for r, x, v in zip(pts, sl, y):
            reg = r["regime_per_seed"].split(" / ")[0]
            ax[k].plot([x], [v], MARK.get(reg, "?"), color=COLOUR[phi], ms=7, mfc="none")
        ax[k].set_xscale("log")
        if log:
            ax[k].set_yscale("log")
        ax[k].set_xlabel("Sl")
        ax[k].set_ylabel(label)
ax[2].axhline(0, color="grey", lw=0.5)
handles = [plt.Line2D([], [], ls="", marker=m, color="k", mfc="none", label=n) for n, m in MARK.items()]
ax[0].legend(loc="lower left", fontsize=7)
ax[2].legend(handles=handles, fontsize=7, loc="lower right")
fig.suptitle("SH model, paper box, strain 3 (final strain 1 averaged), seeds combined; marker: regime of seed 1\n"
             "U = 1 cm/s, except phi 0.622 at Sl >= 1: 0.1 cm/s (the drop from Sl 0.5 to 1 is partly that change)",
             fontsize=10)
fig.tight_layout()
out = os.path.join(d, "regimes.png")
fig.savefig(out, dpi=110)
print(out)
