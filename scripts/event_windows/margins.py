#!/usr/bin/python3
# Used by report.sh: per event, how far t- lies after its window's first snapshot and t+ before its last (strain).
import h5py, json, sys, numpy as np
rec, ex = sys.argv[1], sys.argv[2]
f = h5py.File(rec, 'r', swmr=True)
w = f['particles/all/event_window/value'][:]; s = f['particles/all/strain/value'][:]
d = json.load(open(ex + '/export.json'))
lo, hi = [], []
for e in d['events']:
    k = e['window']
    if k < 0: continue
    ws = s[w == k]
    lo.append(e['strain_minus'] - ws.min()); hi.append(ws.max() - e['strain_plus'])
lo, hi = np.array(lo), np.array(hi)
print(f"{len(lo)} events in windows of {len(set(w[w>=0]))}; snapshots {len(w)}; "
      f"t- after window start: min {lo.min():.4f} median {np.median(lo):.4f}; "
      f"t+ before window end: min {hi.min():.4f} median {np.median(hi):.4f}")
