#!/usr/bin/python3
"""Thins a point's two large CSV products before they are committed (a campaign's products
must stay small: 45 points of the paper's paths would be 63 MB in full).

    thin_products.py POINT_DIR

increments.csv: the increments over dt_q start at every sample, so consecutive rows overlap by
all but one sample; every lag-th row (lag from increments.json) keeps the non-overlapping ones,
which are what a scatter plot of drho_EE/mean against dn_C shows. cdf.csv: the empirical CDF
at every increment; 2001 rows evenly spaced in rank, every row of the lowest and highest 1 %
(at least 100 rows each: the tails that a log axis shows down to 1e-4), and both rows next to
0 keep the curve for plotting (the exact CDF(0) and its interval are in summary.json and
increments.json).
Each file gets a comment line saying how it was thinned. Idempotent: a thinned file is kept.
"""
import json
import os
import sys

MAX_CDF_ROWS = 2001


def split(path):
    with open(path) as f:
        lines = f.read().splitlines()
    head = [line for line in lines if line.startswith("#")]
    body = [line for line in lines if line and not line.startswith("#")]
    return head, body[0], body[1:]


def write(path, head, cols, rows):
    tmp = path + ".thin.tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(head + [cols] + rows) + "\n")
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: thin_products.py POINT_DIR")
    d = sys.argv[1]
    lag = int(json.load(open(os.path.join(d, "increments.json")))["lag"])
    inc = os.path.join(d, "increments.csv")
    head, cols, rows = split(inc)
    if not any(line.startswith("# thinned") for line in head) and lag > 1:
        kept = rows[::lag]
        write(inc, head + [f"# thinned: every {lag}th row (lag), the non-overlapping increments: {len(kept)} of {len(rows)}"],
              cols, kept)
    cdf = os.path.join(d, "cdf.csv")
    head, cols, rows = split(cdf)
    if not any(line.startswith("# thinned") for line in head) and len(rows) > MAX_CDF_ROWS:
        n = len(rows)
        keep = {round(k * (n - 1) / (MAX_CDF_ROWS - 1)) for k in range(MAX_CDF_ROWS)}
        tail = max(100, n // 100)
        keep |= set(range(min(tail, n))) | set(range(max(n - tail, 0), n))
        x = [float(r.split(",")[0]) for r in rows]
        below = [i for i, v in enumerate(x) if v < 0]
        if below:
            keep |= {below[-1], min(below[-1] + 1, n - 1)}
        kept = [rows[i] for i in sorted(keep)]
        write(cdf, head + [f"# thinned: {len(kept)} of {n} rows, evenly spaced in rank, all of the lowest and highest {tail}, and both rows next to 0"],
              cols, kept)


if __name__ == "__main__":
    main()
