#!/usr/bin/env python3
"""bench/check_trust.py: the trust figures against the data of orbmaint_bench_trust (BENCHMARKS.md section 7).

Per horizon (0: the whole run), over the points whose run has status ok there:
- the conditioning screen: how many the perturbed run changes (ACTBAND by more than 1e-6 relative,
  or the status), how many of those the screen would miss (decision margin >= --margin, 1e-6), and
  how many points the screen sends to the perturbed run;
- with --catalogue F.h5 (a catalogue of the same run file): how often its err_est is below the
  true error |ACTBAND - reference| / reference, the median and largest of both, how many true
  errors exceed 1e-8, and how often max(S * err_est, F) (--bound S,F) is below the true error.

  check_trust.py TRUST.csv [--margin 1e-6] [--catalogue F.h5] [--bound 1,0]
(err_est is itself a bound since the catalogue applies max(2 x difference, 1000 tol): --bound 1,0 counts
where it fails; the default.)
"""
import argparse
import csv
from collections import defaultdict

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("csv")
ap.add_argument("--margin", type=float, default=1e-6)
ap.add_argument("--catalogue")
ap.add_argument("--bound", default="1,0", help="S,F: also count where max(S * err_est, F) is below the true error")
a = ap.parse_args()

rows = defaultdict(list)
for r in csv.DictReader(open(a.csv)):
    rows[int(r["horizon"])].append(r)
err_est = None
if a.catalogue:
    import h5py
    with h5py.File(a.catalogue, "r") as f:
        e = f["err_est"][()]
    # [td, bbar, pbar, band(, horizon)] -> [point, horizon]: points in label order, band fastest
    err_est = e.reshape(-1, e.shape[4] if e.ndim == 5 else 1)

print(f"{'horizon':>7} {'ok':>5} {'changed':>7} {'missed':>6} {'screened in':>11} {'max margin changed':>18}"
      + ("  err_est<true  median true  max true  true>1e-8  median est  max est  bound<true" if a.catalogue else ""))
bound_s, bound_f = (float(x) for x in a.bound.split(","))
for h in sorted(rows):
    ok = [r for r in rows[h] if r["status"] == "ok"]
    if not ok:
        continue
    margin = np.array([float(r["margin"]) for r in ok])
    changed = np.array([r["changed"] == "1" for r in ok])
    screened_in = ~(margin >= a.margin)
    missed = int(np.sum(changed & ~screened_in))
    mc = f"{np.max(margin[changed]):.2e}" if changed.any() else "-"
    line = f"{h:7d} {len(ok):5d} {int(changed.sum()):7d} {missed:6d} {int(screened_in.sum()):11d} {mc:>18}"
    if err_est is not None and not (h == 0 and err_est.shape[1] > 1):  # with horizons, 0 is the last one
        keep = ~changed  # the flag takes the changed points out of the accuracy claim
        col = 0 if h == 0 else h - 1
        true = np.array([abs(float(r["actband"]) - float(r["ref_actband"])) / abs(float(r["ref_actband"])) for r in ok])
        est = np.array([err_est[int(r["point"]), col] for r in ok])
        t, e = true[keep], est[keep]
        b = np.maximum(bound_s * e, bound_f)
        line += (f"  {int(np.sum(e < t)):5d} of {len(t):4d}  {np.median(t):.2e}  {t.max():.2e}  {int(np.sum(t > 1e-8)):9d}"
                 f"  {np.median(e):.2e}  {e.max():.2e}  {int(np.sum(b < t)):9d}")
    print(line)
