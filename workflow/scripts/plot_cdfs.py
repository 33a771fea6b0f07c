#!/usr/bin/python3
"""CDFs of drho_EE / mean(rho_EE) per grid point (the paper's Fig. 7), from `quakes increments --cdf`.

    plot_cdfs.py OUT.png RUNDIR/cdf.csv ...

Each cdf.csv is one run's; the seeds of a grid point (run directories that differ only in
their _s<seed> suffix) are pooled into one empirical CDF. One column of panels per packing
fraction: the CDF on a log axis (Fig. 7a, b) and on linear axes (Fig. 7c), one curve per Sl or
mu0; the dotted line marks 0.5. Needs Debian's python3-matplotlib and python3-numpy.
"""
import os
import re
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

POINT = re.compile(r"phi(?P<phi>[^_]+)_(?P<model>[a-z]+)_(?P<ctl>sl|mu0)(?P<val>[^_]+)_u(?P<u>[^_]+)_s\d+$")


def values(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return np.array([float(line.split(",")[0]) for line in lines[1:] if line.strip()])


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_cdfs.py OUT.png cdf.csv ...")
    pooled = defaultdict(list)
    for path in sys.argv[2:]:
        m = POINT.match(os.path.basename(os.path.dirname(os.path.abspath(path))))
        if not m:
            sys.exit(f"{path}: its directory is not a workflow point name (phi.._model_sl.._u.._s..)")
        key = (float(m["phi"]), m["ctl"], float(m["val"]), float(m["u"]))
        pooled[key].append(values(path))
    phis = sorted({k[0] for k in pooled}, reverse=True)
    fig, axes = plt.subplots(2, len(phis), figsize=(4.5 * len(phis), 7), squeeze=False)
    for col, phi in enumerate(phis):
        keys = sorted(k for k in pooled if k[0] == phi)
        for key in keys:
            x = np.sort(np.concatenate(pooled[key]))
            if x.size == 0:
                continue
            cdf = np.arange(1, x.size + 1) / x.size
            label = f"{'Sl' if key[1] == 'sl' else 'mu0'} = {key[2]:g}, U = {key[3]:g} m/s ({len(pooled[key])} seeds)"
            axes[0][col].semilogy(x, cdf, lw=1, label=label)
            axes[1][col].plot(x, cdf, lw=1, label=label)
        for row, ax in enumerate(axes[:, col]):
            ax.axvline(0, color="0.6", lw=0.5)
            ax.axhline(0.5, color="0.6", lw=0.5, ls=":")
            ax.set_xlabel("drho_EE / mean(rho_EE)")
            ax.set_ylabel("CDF")
            ax.set_title(f"phi = {phi:g}" + (" (log)" if row == 0 else " (linear)"), fontsize=9)
        axes[0][col].set_xlim(-0.5, 0.1)
        axes[0][col].set_ylim(1e-4, 1)
        axes[1][col].set_xlim(-0.3, 0.3)
        axes[0][col].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=120)


if __name__ == "__main__":
    main()
