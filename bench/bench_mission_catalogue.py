#!/usr/bin/python3
"""bench/bench_mission_catalogue.py: time the mission catalogue and check its accuracy per horizon.

1. Wall time of `orbmaint catalogue --config configs/thesis-1994-mission.json --threads 2` as shipped
   (three runs per point: the run, the 100x tighter error estimate, the perturbed conditioning run)
   and without the trust runs, and without trust for the last horizon at 200, 500, 1000 and 2000
   orbits (the same file with `orbits` and `horizons` cut there), to see how the cost grows.
2. Accuracy: on a sample of points, every horizon's ACTBAND at the shipped tol 1e-12 against a
   converged reference, the same point simulated with the Taylor integrator at tol 1e-15 (the
   tightest it accepts), through `orbmaint simulate --horizons`.

Usage: bench_mission_catalogue.py ORBMAINT_BINARY SOURCE_DIR [--skip-timing] [--sample N]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

BIN, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "scripts"))
from figlib import read_catalogue  # noqa: E402  (one row per configuration, in label order)
skip_timing = "--skip-timing" in sys.argv
sample = int(sys.argv[sys.argv.index("--sample") + 1]) if "--sample" in sys.argv else 50
CONFIG = os.path.join(SRC, "configs", "thesis-1994-mission.json")
tmp = tempfile.mkdtemp()
base = json.load(open(CONFIG))


def catalogue(cfg, name):
    path = os.path.join(tmp, name + ".json")
    json.dump(cfg, open(path, "w"))
    out = os.path.join(tmp, name + ".h5")
    t0 = time.perf_counter()
    subprocess.run([BIN, "catalogue", "--config", path, "--out", out, "--threads", "2", "--quiet", "--force"],
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0, out


shipped = None
if not skip_timing:
    print("| run | last horizon (orbits) | wall s (2 threads) | us per point-orbit (2 threads) |")
    print("|---|---|---|---|")
    t, shipped = catalogue(base, "shipped")
    print(f"| as shipped (3 runs per point) | 2000 | {t:.1f} | {1e6 * t / (2625 * 2000):.2f} |")
    no_trust = {**base, "trust": {"error_estimate": False, "conditioning": False}}
    for last in [200, 500, 1000, 2000]:
        hs = [h for h in base["horizons"] if h <= last]
        t, _ = catalogue({**no_trust, "orbits": float(last), "horizons": hs, "settle_window": min(500, last)},
                        f"notrust-{last}")
        print(f"| no trust runs | {last} | {t:.1f} | {1e6 * t / (2625 * last):.2f} |")

# Accuracy on a sample of points spread over the grid (every k-th point, config-major).
if shipped is None:
    _, shipped = catalogue(base, "accuracy")
f = read_catalogue(shipped, ["td", "bbar", "pbar", "dr", "eth", "horizon", "actband", "status"])
act, status = f["actband"], f["status"]
nc, nb, nh = act.shape
horizons = list(f["horizon"])
idx = np.linspace(0, nc * nb - 1, sample).astype(int)
worst = np.zeros(nh)
worst_ok = np.zeros(nh)
n_ok = np.zeros(nh, dtype=int)
worst_not_ok = [""] * nh
errs = [[] for _ in range(nh)]
for i in idx:
    c, b = divmod(int(i), nb)
    args = ["simulate", "--td", repr(float(f["td"][c])), "--bbar", repr(float(f["bbar"][c])),
            "--pbar", repr(float(f["pbar"][c])), "--dr", repr(float(f["dr"][b])), "--eth", repr(float(f["eth"][b])),
            "--orbits", "2000", "--horizons", ",".join(str(h) for h in horizons), "--json"]
    ref = json.loads(subprocess.run([BIN, *args, "--tol", "1e-15", "--max-steps", "1e10"], check=True,
                                    capture_output=True, text=True).stdout)
    for h in range(nh):
        r = ref["horizons"][h]["actband"]
        e = abs(act[c, b, h] - r) / abs(r)
        errs[h].append(e)
        worst[h] = max(worst[h], e)
        if status[c, b, h] == 0:
            worst_ok[h] = max(worst_ok[h], e)
            n_ok[h] += 1
        elif e > 1e-8:
            worst_not_ok[h] += f" {f['label'][c]}/b{b}:s{status[c, b, h]}:{e:.0e}"
print()
print(f"ACTBAND at tol 1e-12 (catalogue) vs tol 1e-15 (simulate), {len(idx)} points")
print("| horizon | median rel err | max (all points) | points ok | max (status ok) |")
print("|---|---|---|---|---|")
for h in range(nh):
    print(f"| {horizons[h]:g} | {np.median(errs[h]):.1e} | {worst[h]:.1e} | {n_ok[h]} | {worst_ok[h]:.1e} |")
print("points not ok above 1e-8 (label/band:status:error):")
for h in range(nh):
    print(f"  {horizons[h]:g}:{worst_not_ok[h]}")
