#!/usr/bin/python3
"""One shear run's cost and provenance, as JSON on stdout (a committed product of the campaign).

    run_info.py RUNDIR POINT

From RUNDIR (OUTDIR/runs/<point>/): Snakemake's benchmark.tsv (wall seconds of the last
attempt; a point resumed after a kill adds the earlier attempts' times, which shearsim's log
records as "wall time" lines), the closing line of shearsim's log (steps, strain, wall time,
seconds per unit strain of the shear stage), and the record's creator version. Also the date
and the machine (CPU model, cores). Needs Debian's python3-h5py.
"""
import datetime
import json
import os
import platform
import re
import sys

import h5py

END = re.compile(r"shearsim: (\d+) steps, strain ([0-9.eE+-]+), wall time ([0-9.]+) s \(shear stage: ([0-9.]+) s per unit strain\)")


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: run_info.py RUNDIR POINT")
    run, point = sys.argv[1], sys.argv[2]
    info = {"point": point}
    bench = os.path.join(run, "benchmark.tsv")
    if os.path.exists(bench):
        with open(bench) as f:
            rows = [line.rstrip("\n").split("\t") for line in f if line.strip()]
        if len(rows) >= 2:
            info["benchmark_wall_s"] = float(rows[1][0])
    ends = []
    with open(os.path.join(run, "log.txt"), errors="replace") as f:
        for line in f:
            m = END.search(line)
            if m:
                ends.append(m)
    if ends:
        m = ends[-1]
        info.update(steps=int(m.group(1)), strain=float(m.group(2)), shearsim_wall_s=float(m.group(3)),
                    shear_wall_s_per_strain=float(m.group(4)))
    info["attempts"] = sum(1 for _ in open(os.path.join(run, "log.txt"), errors="replace") if "[workflow] resuming" in _) + 1
    with h5py.File(os.path.join(run, "run.h5"), "r") as h:
        v = h["h5md/creator"].attrs.get("version", "unknown")
        info["shearsim_version"] = v.decode() if isinstance(v, bytes) else str(v)
        dt = h["observables/dt/value"][...]
        info["mean_sampled_dt_s"] = float(dt.mean()) if dt.size else None
    info["finished_utc"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    info["machine"] = {"cpu": cpu_model(), "cores": os.cpu_count(), "host": platform.node()}
    json.dump(info, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
