#!/usr/bin/python3
"""bench/bench_memory.py: peak memory of a catalogue against the size of its grid, alone and on MPI ranks.

Each grid is C configurations x 1000 bands of very short runs (0.1 orbit, no trust runs), so the
points are cheap and the memory of the catalogue machinery (spec, checkpoint replay, batches, the
file writer) is what is measured, not the integrator's. Peak RSS is the largest resident set of the
process and every process it waited for (os.wait4 of the command; for mpirun, the largest rank).
Each catalogue is then run again, stopped with SIGINT once 80 % of the grid is in its checkpoint,
and resumed: the resume column measures the streamed replay of that checkpoint plus the rest.

Usage: bench_memory.py ORBMAINT [--points 1e4,1e5,1e6] [--np 3] [--mpiexec mpirun] [--batch 1000]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

BIN = sys.argv[1]
args = sys.argv[2:]
points = [int(float(x)) for x in (args[args.index("--points") + 1] if "--points" in args else "1e4,1e5,1e6").split(",")]
ranks = int(args[args.index("--np") + 1]) if "--np" in args else 0
mpiexec = args[args.index("--mpiexec") + 1] if "--mpiexec" in args else "mpirun"
batch = int(float(args[args.index("--batch") + 1])) if "--batch" in args else 1000  # the default of --checkpoint-every
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
tmp = tempfile.mkdtemp(dir=os.environ.get("TMPDIR", "/tmp"))


def peak(cmd):
    """(wall seconds, peak RSS in MiB, exit status) of a command."""
    t0 = time.time()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read().decode()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(f"{' '.join(cmd)}: exit {code}: {err}")
    return time.time() - t0, usage.ru_maxrss / 1024.0, code


print(f"| points | configurations | {'ranks' if ranks else 'processes'} | wall s | peak RSS MiB | resume wall s | resume peak RSS MiB | file MiB |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in points:
    configs = max(1, n // 1000)
    cfg = {"name": f"memory benchmark, {n} points", "grid": {"td": {"start": 1, "stop": configs, "step": 1},
                                                           "b_kg_m2": [150], "isp_s": [500]},
           "bands": {"band_km": {"start": 0, "stop": 99.9, "step": 0.1}}, "orbits": 0.1,
           "trust": {"error_estimate": False, "conditioning": False}}
    path = os.path.join(tmp, f"grid-{n}.json")
    json.dump(cfg, open(path, "w"))
    out = os.path.join(tmp, f"grid-{n}.h5")
    launch = [mpiexec, "--oversubscribe", "-np", str(ranks)] if ranks else []
    cmd = launch + [BIN, "catalogue", "--config", path, "--out", out, "--quiet", "--force", "--threads", "2",
                    "--checkpoint-every", str(batch)]
    wall, rss, _ = peak(cmd)
    size = os.path.getsize(out) / 2**20
    # Again, stopped with SIGINT at 80 % of the grid, then resumed.
    os.remove(out)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    ck = out + ".checkpoint"
    target = 40 + 0.8 * n * 96
    while proc.poll() is None:
        if os.path.exists(ck) and os.path.getsize(ck) >= target:
            proc.send_signal(2)
            break
        time.sleep(0.01)
    proc.communicate()
    rwall, rrss = float("nan"), float("nan")
    if os.path.exists(ck) and not os.path.exists(out):
        rwall, rrss, _ = peak([c for c in cmd if c != "--force"] + ["--resume"])
    print(f"| {n} | {configs} | {ranks or 1} | {wall:.1f} | {rss:.0f} | {rwall:.1f} | {rrss:.0f} | {size:.1f} |", flush=True)
    for f in (out, ck):
        if os.path.exists(f):
            os.remove(f)
shutil.rmtree(tmp)
