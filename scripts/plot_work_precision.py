#!/usr/bin/python3
"""Work-precision plot from bench/orbmaint_bench_integrators's CSV: error versus time, log-log.

One line per method: for each setting, the median over the problems of the wall time per
trajectory and of the relative ACTBAND error.

Usage: plot_work_precision.py work_precision.csv work_precision.png
"""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(src)))
methods = {}
for r in rows:
    methods.setdefault(r["method"], {}).setdefault(r["setting"], []).append(r)

fig, ax = plt.subplots(figsize=(9.5, 5.5), dpi=120)
for method, settings in methods.items():
    pts = []
    for setting, rs in settings.items():
        t = statistics.median(float(r["us_per_traj"]) for r in rs)
        e = statistics.median(max(float(r["actband_rel_err"]), 1e-16) for r in rs)
        pts.append((t, e, setting))
    pts.sort()
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=method)
ax.axhline(1e-8, color="grey", linestyle=":", linewidth=1, label="1e-8 target")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("wall time per 50-orbit trajectory (us, median over problems)")
ax.set_ylabel("relative ACTBAND error (median over problems)")
n_problems = len({(r["config"], r["band_km"], r["alpha_deg"]) for r in rows})
ax.set_title(f"orbmaint integrators: work versus precision ({n_problems} problems)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: every corner holds data
fig.tight_layout()
fig.savefig(dst)
print(f"wrote {dst}")
