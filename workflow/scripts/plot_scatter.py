#!/usr/bin/python3
"""Scatter plots of drho_EE/mean(rho_EE) against dn_C, one panel per run (the paper's Fig. 4
insets), from `quakes increments --series` (thinned to non-overlapping increments).

    plot_scatter.py OUT.png POINT_DIR/increments.csv ...

Each panel is titled with its point (the folder's name) and C(drho_EE, dn_C) of the plotted
increments; Type-I quaking shows as a cloud along a negative slope (n_C up while the energy
drops), Type-II along a positive one. Needs Debian's python3-matplotlib and python3-numpy.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    cols = lines[0].strip().split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:] if line.strip()])
    return data[:, cols.index("dn_C")], data[:, cols.index("drho_over_mean")]


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_scatter.py OUT.png POINT_DIR/increments.csv ...")
    paths = sys.argv[2:]
    fig, axes = plt.subplots(1, len(paths), figsize=(4 * len(paths), 3.6), squeeze=False)
    for ax, p in zip(axes[0], paths):
        dn, dr = read(p)
        c = np.corrcoef(dr, dn)[0, 1] if len(dn) > 2 else float("nan")
        ax.plot(dn, dr, ".", ms=2, alpha=0.5)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.axvline(0, color="0.6", lw=0.5)
        ax.set_xlabel("dn_C over dt_q")
        ax.set_ylabel("drho_EE / mean(rho_EE)")
        ax.set_title(f"{os.path.basename(os.path.dirname(os.path.abspath(p)))}\nC = {c:+.2f}, {len(dn)} increments",
                     fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
