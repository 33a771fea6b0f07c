#!/usr/bin/python3
"""Two HDF5 files hold the same data: every dataset of one is in the other with the same
shape, type and bytes, and every attribute the same value. Unlike `h5diff -d 0`, which exits 0
for datasets of different lengths ("Some objects are not comparable"), a row more or less is a
difference here.

    same_record.py A.h5 B.h5 [--only PREFIX]... [--skip-attr NAME]... [--skip-param KEY]...

--only limits the comparison to paths under the prefixes (e.g. /observables /particles);
--skip-attr leaves out attributes of that name wherever they are (run identity, timestamps);
--skip-param leaves out /parameters/<section> attribute KEY ("run/run_id", "output/file").
Records of runs that differ only in their file names: compare config_text nowhere (it names
them), and skip output/file and output/checkpoint. Exits 0 when the same, 1 listing the first
differences, 2 on bad use. Needs Debian's python3-h5py and python3-numpy. Opens killed records
with SWMR reading.
"""
import argparse
import sys

import h5py
import numpy as np


def walk(f, only):
    out = {}

    def visit(name, obj):
        path = "/" + name
        if only and not any(path == p or path.startswith(p.rstrip("/") + "/") or p.startswith(path + "/") for p in only):
            return
        out[path] = obj

    f.visititems(visit)
    if not only or "/" in only:
        out["/"] = f
    return out


def attr_value(v):
    if isinstance(v, bytes):
        return v
    if isinstance(v, str):
        return v.encode()
    a = np.asarray(v)
    if a.dtype.kind == "O":  # variable-length strings: compare the texts
        return (a.shape, tuple(x.decode() if isinstance(x, bytes) else str(x) for x in a.ravel()))
    return (a.dtype.str, a.shape, a.tobytes())


def data_bytes(d):
    v = d[()]
    return v if isinstance(v, bytes) else np.asarray(v).tobytes()


def open_file(path):
    try:
        return h5py.File(path, "r", swmr=True)
    except OSError:
        return h5py.File(path, "r")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--only", action="append", default=[])
    ap.add_argument("--skip-attr", action="append", default=[])
    ap.add_argument("--skip-param", action="append", default=[])
    o = ap.parse_args()
    diffs = []
    n_sets = 0
    with open_file(o.a) as fa, open_file(o.b) as fb:
        wa, wb = walk(fa, o.only), walk(fb, o.only)
        for p in sorted(set(wa) - set(wb)):
            diffs.append(f"{p}: only in {o.a}")
        for p in sorted(set(wb) - set(wa)):
            diffs.append(f"{p}: only in {o.b}")
        for p in sorted(set(wa) & set(wb)):
            x, y = wa[p], wb[p]
            if isinstance(x, h5py.Dataset) != isinstance(y, h5py.Dataset):
                diffs.append(f"{p}: a dataset in one file, a group in the other")
                continue
            if isinstance(x, h5py.Dataset):
                n_sets += 1
                if x.shape != y.shape:
                    diffs.append(f"{p}: shape {x.shape} against {y.shape}")
                elif x.dtype != y.dtype:
                    diffs.append(f"{p}: type {x.dtype} against {y.dtype}")
                elif data_bytes(x) != data_bytes(y):
                    diffs.append(f"{p}: values differ")
            skip = set(o.skip_attr)
            if p.startswith("/parameters/"):
                section = p[len("/parameters/"):]
                skip |= {k.split("/", 1)[1] for k in o.skip_param if k.split("/", 1)[0] == section}
            ka, kb = set(x.attrs) - skip, set(y.attrs) - skip
            for k in sorted(ka ^ kb):
                diffs.append(f"{p}: attribute {k} in one file only")
            for k in sorted(ka & kb):
                if attr_value(x.attrs[k]) != attr_value(y.attrs[k]):
                    diffs.append(f"{p}: attribute {k} differs ({x.attrs[k]!r} against {y.attrs[k]!r})"[:300])
    if diffs:
        print(f"same_record: {o.a} and {o.b} differ in {len(diffs)} places:")
        for d in diffs[:20]:
            print("  " + d)
        return 1
    print(f"same_record: {n_sets} datasets identical in shape, type and bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
