#!/usr/bin/env python3
"""bench/bench_catalogue_speed.py: two orbmaint builds side by side on the shipped catalogues.

BENCHMARKS.md sections 10 and 11. Runs `catalogue --threads 2 --quiet --json` of each run file with each
binary, alternating (binary-major inside a round, rounds repeated --runs times), and prints per
run file and binary the median wall time of the whole process (what a user waits: start-up, the
run, writing the file, exit), the median `seconds` of the JSON (the catalogue alone, from reading
the checkpoint to closing the file: no start-up or exit) and the median CPU time of the process
(user + system, from the kernel's accounting of the child), with the ratios of medians, and the
fastest wall time of each with its ratio (on a shared machine, the run least disturbed by others).
It also checks that both binaries wrote the same datasets (tests/h5compare.py). The run files:
  thesis        configs/thesis-1994.json as shipped (trust figures on)
  thesis-plain  the same with "trust": {"error_estimate": false, "conditioning": false}
  thesis-err-only, thesis-cond-only  one trust figure each (with --parts)
  mission       configs/thesis-1994-mission.json as shipped (with --mission; one round only)
  orbits-N      the plain thesis run file at N orbits, for the cost per orbit (with --orbits N,...)
With --fortran it compiles bench/legacy-fortran/orbmaint.f (gfortran -O2, as the tests do) and
times the 1994 program on the Appendix D trajectory (50 orbits, output every 0.1 orbit), the median
of --runs runs; its cost does not depend on the point (5000 fixed steps per orbit), so 2625 times
it is the thesis catalogue on one core.

  bench_catalogue_speed.py NEW_BINARY START_BINARY REPO [--runs 5] [--mission] [--orbits 200,500] [--fortran] [--parts]
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ap = argparse.ArgumentParser()
ap.add_argument("new")
ap.add_argument("start")
ap.add_argument("repo")
ap.add_argument("--runs", type=int, default=5)
ap.add_argument("--mission", action="store_true")
ap.add_argument("--orbits", default="")
ap.add_argument("--fortran", action="store_true")
ap.add_argument("--parts", action="store_true")
a = ap.parse_args()
sys.path.insert(0, os.path.join(a.repo, "tests"))
from h5compare import same_datasets  # noqa: E402

tmp = tempfile.mkdtemp()
thesis = json.load(open(os.path.join(a.repo, "configs/thesis-1994.json")))


def write(name, obj):
    path = os.path.join(tmp, name + ".json")
    json.dump(obj, open(path, "w"))
    return path


plain = {**thesis, "trust": {"error_estimate": False, "conditioning": False}}
files = {"thesis": os.path.join(a.repo, "configs/thesis-1994.json"), "thesis-plain": write("plain", plain)}
if a.parts:
    files["thesis-err-only"] = write("err", {**thesis, "trust": {"error_estimate": True, "conditioning": False}})
    files["thesis-cond-only"] = write("cond", {**thesis, "trust": {"error_estimate": False, "conditioning": True}})
for n in [x for x in a.orbits.split(",") if x]:
    files["orbits-" + n] = write("orbits" + n, {**plain, "orbits": float(n)})
if a.mission:
    files["mission"] = os.path.join(a.repo, "configs/thesis-1994-mission.json")


def run(binary, config, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run([binary, "catalogue", "--config", config, "--out", out, "--force", "--threads", "2", "--quiet",
                        "--json"], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, json.loads(p.stdout)["seconds"]


times = {(f, b): [] for f in files for b in ("new", "start")}
for r in range(a.runs):
    for f, config in files.items():
        if f == "mission" and r > 0:
            continue
        for b in ("new", "start"):
            times[(f, b)].append(run(getattr(a, b), config, os.path.join(tmp, f"{f}-{b}.h5")))

print(f"{'run file':16} {'binary':6} {'runs':>4} {'process wall s':>14} {'JSON seconds':>12} {'cpu s':>7}"
      f" {'fastest wall s':>14}  (medians)  all process wall s")
for f in files:
    med, fastest = {}, {}
    for b in ("new", "start"):
        w = [t[0] for t in times[(f, b)]]
        med[b] = tuple(statistics.median(t[k] for t in times[(f, b)]) for k in range(3))
        fastest[b] = min(w)
        print(f"{f:16} {b:6} {len(w):4} {med[b][0]:14.3f} {med[b][2]:12.3f} {med[b][1]:7.3f} {fastest[b]:14.3f}  "
              f"           {', '.join(f'{x:.3f}' for x in w)}")
    same = same_datasets(os.path.join(tmp, f"{f}-new.h5"), os.path.join(tmp, f"{f}-start.h5"), across_versions=True)
    # On a shared machine the fastest run is the one least disturbed by others: its ratio is a
    # second opinion beside the medians'.
    print(f"{'':16} start/new: process wall {med['start'][0] / med['new'][0]:.2f}x, JSON seconds "
          f"{med['start'][2] / med['new'][2]:.2f}x, cpu {med['start'][1] / med['new'][1]:.2f}x, fastest wall "
          f"{fastest['start'] / fastest['new']:.2f}x; datasets identical: {same}")

if a.fortran:
    if shutil.which("gfortran") is None:
        sys.exit("gfortran missing")
    exe = os.path.join(tmp, "orbmaint_f")
    subprocess.run(["gfortran", "-O2", "-std=legacy", "-o", exe, os.path.join(a.repo, "bench/legacy-fortran/orbmaint.f")],
                   check=True)
    # The Appendix D input file with FORBIT = 50, read list-directed (as tests/test_fortran_legacy.py writes it).
    values = [line.split()[0].replace("D", "E") for line in open(os.path.join(a.repo, "configs/appendix-d.input"))]
    values[2] = "5.0E+01"
    open(os.path.join(tmp, "input"), "w").write("\n".join(values) + "\n")
    prompts = "70\n0.001035681\n-0.499492695\n"
    walls = []
    for _ in range(a.runs):
        t0 = time.perf_counter()
        subprocess.run([exe], input=prompts, text=True, cwd=tmp, capture_output=True, check=True)
        walls.append(time.perf_counter() - t0)
    m = statistics.median(walls)
    print(f"1994 program, one 50-orbit trajectory: median {m * 1e3:.1f} ms of {len(walls)} "
          f"({', '.join(f'{x * 1e3:.1f}' for x in walls)}); x 2625 points = {m * 2625:.0f} s on one core "
          f"(fastest: {min(walls) * 2625:.0f} s)")
