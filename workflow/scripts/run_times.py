#!/usr/bin/python3
"""The run time of every shear run of a workflow output directory, as CSV on stdout.

    run_times.py OUTDIR

Per run (OUTDIR/runs/<point>/): Snakemake's benchmark wall time (benchmark.tsv, s), and from
the end of shearsim's log the steps, strain and wall seconds per unit strain of the shear
stage; the mean dt is the shear stage's simulated time over its steps, read from the record
(the `dt` series, averaged over samples, weighted by the steps between them).
"""
import csv
import glob
import os
import re
import sys

import h5py
import numpy as np

END = re.compile(r"shearsim: (\d+) steps, strain ([0-9.eE+-]+), wall time ([0-9.]+) s \(shear stage: ([0-9.]+) s per unit strain\)")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: run_times.py OUTDIR")
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["point", "benchmark_wall_s", "steps", "strain", "wall_s_per_strain", "mean_dt_s", "min_dt_s", "max_dt_s"])
    for d in sorted(glob.glob(os.path.join(sys.argv[1], "runs", "*", ""))):
        point = os.path.basename(os.path.dirname(d))
        if not os.path.exists(os.path.join(d, "run.done")):
            continue
        bench = ""
        with open(os.path.join(d, "benchmark.tsv")) as f:
            rows = [line.split("\t") for line in f.read().splitlines()[1:] if line.strip()]
            if rows:
                bench = rows[-1][0]
        steps = strain = per = ""
        with open(os.path.join(d, "log.txt")) as f:
            for line in f:
                m = END.search(line)
                if m:
                    steps, strain, per = m.group(1), m.group(2), m.group(4)
        with h5py.File(os.path.join(d, "run.h5"), "r") as f:
            stage = f["/observables/stage/value"][:]
            step = f["/observables/stage/step"][:]
            time = f["/observables/stage/time"][:]
            dt = f["/observables/dt/value"][:]
        shear = np.flatnonzero(stage == 3)
        mean_dt = (time[shear[-1]] - time[shear[0]]) / (step[shear[-1]] - step[shear[0]]) if shear.size > 1 else float("nan")
        w.writerow([point, bench, steps, strain, per, f"{mean_dt:.4g}", f"{dt[shear].min():.4g}", f"{dt[shear].max():.4g}"])


if __name__ == "__main__":
    main()
