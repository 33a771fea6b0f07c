#!/usr/bin/python3
"""The regime table of the campaign (scripts/regimes/run_points.sh): runs `quakes summary
--json` on every finished record, keeps each JSON next to its record and a copy under
data-samples/regimes/runs/, and writes data-samples/regimes/table.md and table.csv with one row
per (phi, Sl), seeds combined.

    /usr/bin/python3 scripts/regimes/table.py [campaign dir] [output dir]

Errors: a run's final-window means carry batch-means standard errors (quakes' steady.*); the
row's error is the larger of the combined within-run error sqrt(sum se^2) / n and the
between-seed standard error sd / sqrt(n)."""
import csv
import json
import math
import os
import subprocess
import sys
from collections import defaultdict

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
camp = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "campaign")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(root, "data-samples", "regimes")
quakes = os.path.join(root, "build", "bin", "quakes")

# What Tsai et al. report for the same points (their Figs. 3, 4, 7 and section III-IV text).
PAPER = {
    (0.671, 0.01): "Type-I quaking, C strongly negative",
    (0.671, 0.1): "not stated (Type-I band lies between full friction and free slipping)",
    (0.671, 1.0): "not stated (free slipping side of the Type-I band)",
    (0.671, 10.0): "not stated (free slipping side of the Type-I band)",
    (0.622, 0.01): "Type-I quaking, C negative",
    (0.622, 0.1): "mixed (both types alternate)",
    (0.622, 0.2): "not a point of the paper (between its mixed, near 0.1, and Type-II, near 1)",
    (0.622, 0.3): "not a point of the paper (between its mixed, near 0.1, and Type-II, near 1)",
    (0.622, 0.5): "not a point of the paper (between its mixed, near 0.1, and Type-II, near 1)",
    (0.622, 1.0): "Type-II quaking, n_C ~ 4, C > 0 side",
    (0.622, 10.0): "fully unjammed, CDF(0) = 0.5, C > 0",
    (0.622, 100.0): "fully unjammed, CDF(0) = 0.5, C > 0",
}


# The campaign's wall speed per point (table rows at another U are extra runs).
PAPER_U = {k: (0.001 if (k[0] == 0.622 and k[1] >= 1) else 0.01) for k in PAPER}


def param(d, section, key):
    return d["parameters"][section][key]


def summarise(record):
    js = subprocess.run([quakes, "summary", "--json", record], check=True, capture_output=True, text=True).stdout
    return json.loads(js)


def config_value(record, section, key):
    # the record's resolved configuration, via h5py (Debian python3-h5py)
    import h5py
    with h5py.File(record, "r") as f:
        return f["parameters/" + section].attrs[key]


def fmt(x, err, digits=3):
    if err is None or not math.isfinite(err) or err <= 0:
        return "%.*g" % (digits, x)
    return "%.*g ± %.2g" % (digits, x, err)


def combine(values, ses):
    n = len(values)
    m = sum(values) / n
    within = math.sqrt(sum(s * s for s in ses)) / n
    between = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) / math.sqrt(n) if n > 1 else float("nan")
    err = max(within, between) if math.isfinite(between) else within
    return m, err


def main():
    runs = []
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    for name in sorted(os.listdir(camp)):
        d = os.path.join(camp, name)
        rec = os.path.join(d, "run.h5")
        if not os.path.isfile(os.path.join(d, "run.done")):
            continue
        s = summarise(rec)
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(s, f, indent=1)
        with open(os.path.join(out, "runs", name + ".json"), "w") as f:
            json.dump(s, f, indent=1)
        phi = float(config_value(rec, "derived", "phi"))
        sl = float(config_value(rec, "contact", "slipperiness"))
        u = float(config_value(rec, "protocol", "wall_speed"))
        dt = float(config_value(rec, "integration", "dt"))
        seed = int(config_value(rec, "protocol", "seed"))
        wall = None
        with open(os.path.join(d, "log.txt")) as f:
            for line in f:
                if line.startswith("shearsim:") and "wall time" in line:
                    wall = float(line.split("wall time")[1].split()[0])
        runs.append(dict(name=name, phi=round(phi, 3), sl=sl, u=u, dt=dt, seed=seed, s=s, wall=wall))
    groups = defaultdict(list)
    for r in runs:
        groups[(r["phi"], r["sl"], r["u"])].append(r)

    cols = ["phi", "Sl", "U_m_s", "dt_s", "seeds", "strain", "regime_per_seed", "events_I", "events_II",
            "releases_I_II_without_event", "C", "C_err", "cdf0", "cdf0_err", "frac_below_0p1", "frac_below_err",
            "mean_nC", "mean_nC_err", "mean_rhoEE_Pa", "mean_rhoEE_err", "steady_strain_per_seed",
            "median_I", "frac_I_above_1e-2", "quasi_static_per_seed", "wall_s_per_run", "paper"]
    rows = []
    for key in sorted(groups, key=lambda k: (-k[0], k[1], -k[2])):
        g = sorted(groups[key], key=lambda r: r["seed"])
        ss = [r["s"] for r in g]

        def comb(field):
            v = [s[field] for s in ss]
            m = sum(v) / len(v)
            e = (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) / math.sqrt(len(v))) if len(v) > 1 else float("nan")
            return m, e

        nc, nc_e = combine([s["steady"]["mean_nC"] for s in ss], [s["steady"]["se_nC"] for s in ss])
        rho, rho_e = combine([s["steady"]["mean_rhoEE"] for s in ss], [s["steady"]["se_rhoEE"] for s in ss])
        c, c_e = comb("corr_drho_dn")
        f0, f0_e = comb("cdf_drho_at_zero")
        fb, fb_e = comb("frac_drho_below_minus_0p1")
        rows.append({
            "phi": key[0], "Sl": key[1], "U_m_s": g[0]["u"], "dt_s": g[0]["dt"], "seeds": len(g),
            "strain": round(min(s["strain_last"] for s in ss), 2),
            "regime_per_seed": " / ".join(s["regime"] for s in ss),
            "events_I": " / ".join(str(s["n_type1"]) for s in ss),
            "events_II": " / ".join(str(s["n_type2"]) for s in ss),
            "releases_I_II_without_event": " / ".join(
                "%d+%d" % (s["releases"]["n_type1_without_event"], s["releases"]["n_type2_without_event"]) for s in ss),
            "C": c, "C_err": c_e, "cdf0": f0, "cdf0_err": f0_e, "frac_below_0p1": fb, "frac_below_err": fb_e,
            "mean_nC": nc, "mean_nC_err": nc_e, "mean_rhoEE_Pa": rho, "mean_rhoEE_err": rho_e,
            "steady_strain_per_seed": " / ".join(
                ("%.1f" % s["steady"]["steady_strain"]) if s["steady"]["steady"] else "no" for s in ss),
            "median_I": max(s["quasi_static"]["median"] for s in ss),
            "frac_I_above_1e-2": max(s["quasi_static"]["frac_above"] for s in ss),
            "quasi_static_per_seed": " / ".join("yes" if s["quasi_static"]["quasi_static"] else "no" for s in ss),
            "wall_s_per_run": round(sum(r["wall"] or 0 for r in g) / len(g)),
            "paper": PAPER.get(key[:2], "") if abs(key[2] - PAPER_U.get(key[:2], key[2])) < 1e-12 else
                     "(another wall speed than the campaign's point)",
        })
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("| phi | Sl | U (m/s) | regime per seed | n_C-jump events I per seed | II per seed | C | CDF(0) | "
                "frac < -0.1 | n_C | rho_EE (Pa) | steady from | median I (max frac > 1e-2) | paper |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %.3f | %g | %g | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.2g (%.1f %%) | %s |\n" % (
                r["phi"], r["Sl"], r["U_m_s"], r["regime_per_seed"], r["events_I"], r["events_II"],
                fmt(r["C"], r["C_err"], 2), fmt(r["cdf0"], r["cdf0_err"], 2), fmt(r["frac_below_0p1"], r["frac_below_err"], 2),
                fmt(r["mean_nC"], r["mean_nC_err"], 3), fmt(r["mean_rhoEE_Pa"], r["mean_rhoEE_err"], 3),
                r["steady_strain_per_seed"], r["median_I"], 100 * r["frac_I_above_1e-2"], r["paper"]))
    print("%d runs, %d points -> %s" % (len(runs), len(rows), out))


if __name__ == "__main__":
    main()
