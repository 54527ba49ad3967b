#!/usr/bin/python3
"""bench/bench_mpi.py: the cost of sharing a catalogue across MPI ranks, on the same cores.

Runs the thesis catalogue (configs/thesis-1994.json, trust figures on, and without them) as one
process and as MPI jobs, alternating the variants round by round so that the machine's drift hits
them alike, and prints the median wall time of each and its ratio to the single process. On a
machine of C cores the variants use the same C cores: what is measured is the overhead of the
coordination (rank 0's main thread, messages, one writer), not a speed-up from more machines.
Every MPI file is checked dataset by dataset against the single-process file.

Usage: bench_mpi.py ORBMAINT SOURCE_DIR [--rounds 5] [--mpiexec mpirun]
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
from h5compare import same_datasets  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
args = sys.argv[3:]
rounds = int(args[args.index("--rounds") + 1]) if "--rounds" in args else 5
mpiexec = args[args.index("--mpiexec") + 1] if "--mpiexec" in args else "mpirun"
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
cores = os.cpu_count()
tmp = tempfile.mkdtemp()
thesis = os.path.join(SRC, "configs", "thesis-1994.json")
no_trust = os.path.join(tmp, "no-trust.json")
cfg = json.load(open(thesis))
cfg["trust"] = {"error_estimate": False, "conditioning": False}
json.dump(cfg, open(no_trust, "w"))

variants = [
    ("one process", [], cores),
    ("mpirun -np 2 --bind-to none", [mpiexec, "-np", "2", "--bind-to", "none"], max(1, cores // 2)),
    ("mpirun -np 2 (default binding)", [mpiexec, "-np", "2"], None),
    ("mpirun -np 3 --oversubscribe", [mpiexec, "--oversubscribe", "-np", "3"], max(1, cores // 3)),
]
for name, run_file in (("with trust", thesis), ("no trust", no_trust)):
    times = {v[0]: [] for v in variants}
    ref = os.path.join(tmp, "ref.h5")
    for r in range(rounds):
        for label, launch, threads in variants:
            out = os.path.join(tmp, "out.h5")
            cmd = launch + [BIN, "catalogue", "--config", run_file, "--out", out, "--quiet", "--force"]
            if threads:
                cmd += ["--threads", str(threads)]
            t0 = time.time()
            p = subprocess.run(cmd, capture_output=True, text=True, env=env)
            times[label].append(time.time() - t0)
            if p.returncode != 0:
                sys.exit(f"{' '.join(cmd)}: {p.stderr}")
            if label == "one process":
                os.replace(out, ref)
            elif not same_datasets(ref, out):
                sys.exit(f"{label}: datasets differ from the single process")
    base = statistics.median(times["one process"])
    print(f"\n{name} ({rounds} rounds, medians; {cores} cores; threads per rank given as --threads)")
    print("| run | threads per rank | median wall s | ratio to one process |")
    print("|---|---:|---:|---:|")
    for label, _, threads in variants:
        m = statistics.median(times[label])
        print(f"| {label} | {threads or 'default'} | {m:.2f} | {m / base:.2f}x |")
