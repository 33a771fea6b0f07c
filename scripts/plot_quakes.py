#!/usr/bin/python3
"""Figures of one analysed run, from the files the main job writes (never from the simulator).

Usage: plot_quakes.py RECORD.h5 OUTDIR
Reads from OUTDIR: catalog.csv (quakes catalog), increments.csv and cdf.csv (quakes
increments --series/--cdf), spectrum.csv (quakes spectrum), stats.json (quakes stats),
summary.json (quakes summary --json); from RECORD.h5 the n_C and rho_EE time series of the
shear stage (/observables/*, stage 3). Writes OUTDIR/plots/*.png:
  timeseries.png  n_C and rho_EE against strain, events marked (cf. paper Fig. 5c, 6c)
  scatter.png     drho_EE/mean against dn_C per increment (Fig. 4a)
  cdf.png         CDF of drho_EE/mean, log scale of the negative branch (Fig. 7a) and linear
  spectra.png     PSD of n_C, rho_EE and wall shear stress per unit strain
  ccdf.png        complementary CDFs of the event sizes, with the power-law fit if one was made
Debian packages: python3-h5py, python3-numpy, python3-matplotlib.
"""
import csv
import json
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def table(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(rows))


def column(rows, key):
    return np.array([float(r[key]) for r in rows])


def main(record, outdir):
    plots = os.path.join(outdir, "plots")
    os.makedirs(plots, exist_ok=True)
    summary = json.loads(open(os.path.join(outdir, "summary.json")).readline())
    events = table(os.path.join(outdir, "catalog.csv"))
    title = "%s: %s, %d events (%d Type-I, %d Type-II), C = %.2f" % (
        os.path.basename(record), summary["regime"], summary["n_events"], summary["n_type1"],
        summary["n_type2"], summary["corr_drho_dn"])

    with h5py.File(record, "r") as f:
        stage = f["observables/stage/value"][:]
        shear = stage == 3
        strain = f["observables/strain/value"][:][shear]
        n_c = f["observables/n_C/value"][:][shear]
        rho = f["observables/rho_EE/value"][:][shear]

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    a1.plot(strain, n_c, lw=0.7, color="k")
    a2.plot(strain, rho, lw=0.7, color="C1")
    for e in events:
        colour = "C3" if e["type"] == "1" else "C0"
        for a in (a1, a2):
            a.axvspan(float(e["strain_minus"]), float(e["strain_plus"]), color=colour, alpha=0.35, lw=0)
            a.axvline(float(e["strain_minus"]), color=colour, lw=0.6, alpha=0.7)
    a1.set_ylabel("n_C")
    a2.set_ylabel("rho_EE (Pa)")
    a2.set_xlabel("shear strain")
    a1.set_title(title + "\nred: Type-I (n_C jumps up), blue: Type-II", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "timeseries.png"), dpi=120)
    plt.close(fig)

    inc = table(os.path.join(outdir, "increments.csv"))
    dn = column(inc, "dn_C")
    dr = column(inc, "drho_over_mean")
    fig, ax = plt.subplots(figsize=(5, 4.2))
    ax.plot(dn, dr, ".", ms=2, alpha=0.4)
    ax.axhline(0, color="grey", lw=0.5)
    ax.axvline(0, color="grey", lw=0.5)
    ax.set_xlabel("dn_C over dt_q")
    ax.set_ylabel("drho_EE / mean(rho_EE)")
    ax.set_title("C(drho_EE, dn_C) = %.3f" % summary["corr_drho_dn"], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "scatter.png"), dpi=120)
    plt.close(fig)

    cdf = table(os.path.join(outdir, "cdf.csv"))
    x = column(cdf, "drho_over_mean")
    p = column(cdf, "cdf")
    fig, (b1, b2) = plt.subplots(1, 2, figsize=(9, 3.8))
    neg = x < 0
    b1.loglog(-x[neg], p[neg], lw=1)
    b1.invert_xaxis()
    b1.axvline(0.1, color="grey", lw=0.6, ls="--")
    b1.set_xlabel("-drho_EE / mean (release side)")
    b1.set_ylabel("CDF")
    b1.set_title("P(drho/mean < -0.1) = %.3g" % summary["frac_drho_below_minus_0p1"], fontsize=9)
    b2.plot(x, p, lw=1)
    b2.axvline(0, color="grey", lw=0.6)
    b2.axhline(0.5, color="grey", lw=0.6, ls="--")
    b2.set_xlim(-0.3, 0.3)
    b2.set_xlabel("drho_EE / mean")
    b2.set_title("CDF at 0 = %.3f [%.3f, %.3f]" % (summary["cdf_drho_at_zero"], summary["cdf_drho_ci_low"],
                                                   summary["cdf_drho_ci_high"]), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "cdf.png"), dpi=120)
    plt.close(fig)

    psd = table(os.path.join(outdir, "spectrum.csv"))
    f_s = column(psd, "f_per_strain")
    fig, ax = plt.subplots(figsize=(6, 4))
    for key, label in [("S_n_C_per_strain", "n_C"), ("S_rho_EE_per_strain", "rho_EE (Pa^2)"),
                       ("S_shear_stress_per_strain", "shear stress (Pa^2)")]:
        s = column(psd, key)
        ax.loglog(f_s[1:], s[1:] / s[1:].max(), label=label, lw=1)
    ax.set_xlabel("frequency per unit strain")
    ax.set_ylabel("PSD / its maximum")
    ax.legend(fontsize=8)
    ax.set_title("Welch spectra (normalised so each integrates to its variance)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "spectra.png"), dpi=120)
    plt.close(fig)

    stats = json.load(open(os.path.join(outdir, "stats.json")))
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    for ax, key, label in zip(axes, ["abs_dn_C", "energy_drop", "waiting_time"],
                              ["|dn_C|", "energy drop (%s)" % stats["energy_unit"], "waiting time (s)"]):
        q = stats["quantities"][key]
        xs, ps = np.array(q["ccdf"]["x"], dtype=float), np.array(q["ccdf"]["p"], dtype=float)
        if len(xs):
            ax.loglog(xs, ps, "o", ms=3)
        fit = q["fit"]
        if fit.get("fitted"):
            xx = np.logspace(np.log10(fit["xmin"]), np.log10(xs.max()), 50)
            tail = fit["n_tail"] / fit["n"]
            ax.loglog(xx, tail * (xx / fit["xmin"]) ** (1 - fit["alpha"]), "-",
                      label="alpha = %.2f +- %.2f" % (fit["alpha"], fit["alpha_err"]))
            ax.legend(fontsize=8)
        else:
            ax.set_title("no fit: " + fit.get("reason", ""), fontsize=7)
        ax.set_xlabel(label)
        ax.set_ylabel("P(X >= x)")
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "ccdf.png"), dpi=120)
    plt.close(fig)
    print("plots written to " + plots)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
