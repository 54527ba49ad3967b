#!/usr/bin/env python3
"""bench/compare_trust.py: the trust figures of two catalogues of one grid, against a converged reference.

BENCHMARKS.md section 12. OLD.h5 and NEW.h5 are catalogues of the same run file made by two builds
(their ACTBAND must be identical: only the trust figures may differ); REF.h5 is the same grid
without trust figures at a much tighter tolerance (tol 1e-15), the converged reference. Per horizon
(the whole run for a catalogue without horizons) it prints:
- how many records are ok in each, and every record whose status differs (old -> new), with its
  true error |ACTBAND - reference| / reference and both err_est;
- on how many records err_est differs, and their statuses;
- for each catalogue, over its ok records: on how many err_est is below the true error (a failed
  bound; a NaN err_est or reference counts as failed), the largest true error, how many exceed
  1e-8, the median and largest err_est, and the median ratio err_est / true error (how
  pessimistic the bound is), with the first failed records.

  compare_trust.py OLD.h5 NEW.h5 REF.h5
"""
import sys

import h5py
import numpy as np

if len(sys.argv) != 4:
    sys.exit(__doc__)
old, new, ref = (h5py.File(p, "r") for p in sys.argv[1:])
names = ("actband", "status", "err_est")
o = {k: old[k][()] for k in names}
n = {k: new[k][()] for k in names}
r = ref["actband"][()]
if not np.array_equal(o["actband"], n["actband"]):
    sys.exit("the two catalogues' ACTBAND differ: they are not of the same runs")
if r.shape != n["actband"].shape:
    sys.exit(f"the reference's ACTBAND has shape {r.shape}, the catalogues' {n['actband'].shape}: not the same grid")
for coord in ("td", "bbar", "pbar", "dr", "horizon"):
    if (coord in new) != (coord in ref) or (coord in new and not np.array_equal(new[coord][()], ref[coord][()])):
        sys.exit(f"the reference's coordinate {coord} differs from the catalogues'")
meaning = dict(zip(new["status"].attrs["flag_values"], new["status"].attrs["flag_meanings"].decode().split()))
if "horizon" in new:
    horizons = list(new["horizon"][()])
else:  # one record per point: give it a horizon axis of length 1
    horizons = ["whole run"]
    o = {k: v[..., None] for k, v in o.items()}
    n = {k: v[..., None] for k, v in n.items()}
    r = r[..., None]

for h, label in enumerate(horizons):
    a = o["actband"][..., h].ravel()
    true = np.abs(a - r[..., h].ravel()) / np.abs(r[..., h].ravel())
    so, sn = o["status"][..., h].ravel(), n["status"][..., h].ravel()
    eo, en = o["err_est"][..., h].ravel(), n["err_est"][..., h].ravel()
    changed = np.nonzero(so != sn)[0]
    print(f"horizon {label}: ok old {int((so == 0).sum())}, new {int((sn == 0).sum())}; status differs at {len(changed)}"
          + "".join(f"; point {i}: {meaning[so[i]]} -> {meaning[sn[i]]}, true {true[i]:.2e}, "
                    f"err_est {eo[i]:.2e} -> {en[i]:.2e}" for i in changed[:6]))
    differs = ~((eo == en) | (np.isnan(eo) & np.isnan(en)))
    kinds = ", ".join(f"{int(c)} {meaning[s]}" for s, c in zip(*np.unique(sn[differs], return_counts=True)))
    print(f"  err_est differs at {int(differs.sum())}" + (f" (new status: {kinds})" if kinds else ""))
    for name, status, est in (("old", so, eo), ("new", sn, en)):
        ok = np.nonzero(status == 0)[0]
        if len(ok) == 0:
            continue
        t, e = true[ok], est[ok]
        failed = ok[~(e >= t)]
        print(f"  {name}: err_est < true on {len(failed)} of {len(ok)}; largest true {t.max():.2e}, "
              f"above 1e-8: {int((t > 1e-8).sum())}; err_est median {np.median(e):.2e}, largest {e.max():.2e}; "
              f"median err_est / true {np.median(e / np.maximum(t, 1e-300)):.0f}"
              + "".join(f"; point {i}: true {true[i]:.2e}, err_est {est[i]:.2e}" for i in failed[:4]))
