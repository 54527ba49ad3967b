"""tests/test_mpi.py: catalogues shared across MPI ranks are the single-process catalogue, bit for bit.

Usage: test_mpi.py ORBMAINT SOURCE_DIR MPIEXEC

- `mpiexec --oversubscribe -np 2` and `-np 3` (1 and 2 threads per rank) write datasets identical to
  one process's, for the thesis catalogue and a small mission catalogue (horizons, settle values);
- a job whose rank 0 is killed with SIGKILL part way, resumed with 3 ranks, killed again (a worker
  this time), then resumed as a single process, ends with the identical file;
- bad input under mpiexec is one line from rank 0, exit status 2, nothing written.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
from h5compare import same_datasets  # noqa: E402

BIN, SRC, MPIEXEC = sys.argv[1], sys.argv[2], sys.argv[3]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
HEADER, RECORD = 40, 8 * 12
tmp = tempfile.mkdtemp()
thesis = os.path.join(SRC, "configs", "thesis-1994.json")


def mpi(np_, *args):
    return [MPIEXEC, "--oversubscribe", "-np", str(np_), BIN, *args]


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=600)


def leftovers(out):
    return [p for p in (out + ".tmp", out + ".lock", out + ".checkpoint") if os.path.exists(p)]


def orbmaint_lines(text):
    return [line for line in text.splitlines() if line.startswith("orbmaint")]


# --- the same file for any number of ranks and threads ------------------------------------------------
ref = os.path.join(tmp, "ref.h5")
p = run([BIN, "catalogue", "--config", thesis, "--out", ref, "--threads", "2", "--quiet"])
check(p.returncode == 0, f"single-process reference: {p.stderr}")
for np_, threads in ((2, 1), (3, 1), (2, 2)):
    out = os.path.join(tmp, f"np{np_}-t{threads}.h5")
    p = run(mpi(np_, "catalogue", "--config", thesis, "--out", out, "--threads", str(threads), "--quiet", "--json"))
    check(p.returncode == 0, f"-np {np_} --threads {threads}: exit {p.returncode} {p.stderr[-500:]!r}")
    summary = json.loads(p.stdout) if p.returncode == 0 else {}
    check(summary.get("points") == 2625 and summary.get("status", {}).get("ok") == 2500,
          f"-np {np_}: one summary from rank 0 with the thesis counts: {p.stdout[:200]!r}")
    check(os.path.exists(out) and same_datasets(ref, out), f"-np {np_} --threads {threads}: datasets identical")
    check(not leftovers(out), f"-np {np_}: only the output remains: {leftovers(out)}")

# A mission catalogue (horizons and per-point settle values: wider records) on 3 ranks.
mission = json.load(open(os.path.join(SRC, "tests", "data", "small-catalogue.json")))
mission.update({"horizons": [5, 10, 20], "settle_window": 5, "dry_mass": 0.5})
mission_json = os.path.join(tmp, "mission.json")
json.dump(mission, open(mission_json, "w"))
mref = os.path.join(tmp, "mission-ref.h5")
p = run([BIN, "catalogue", "--config", mission_json, "--out", mref, "--quiet"])
check(p.returncode == 0, f"mission reference: {p.stderr}")
mout = os.path.join(tmp, "mission-np3.h5")
p = run(mpi(3, "catalogue", "--config", mission_json, "--out", mout, "--threads", "1", "--quiet"))
check(p.returncode == 0 and same_datasets(mref, mout), f"mission catalogue on 3 ranks identical: {p.stderr[-300:]!r}")


# --- kill -9 part way, resume on other rank counts -------------------------------------------------------
def rank_pid(rank):
    """The pid of the orbmaint process that is MPI rank `rank` (from its environment), or None."""
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            env = open(f"/proc/{d}/environ", "rb").read().split(b"\0")
            cmd = open(f"/proc/{d}/cmdline", "rb").read().split(b"\0")
        except OSError:
            continue
        if cmd and cmd[0] == BIN.encode() and f"OMPI_COMM_WORLD_RANK={rank}".encode() in env and killed_out.encode() in cmd:
            return int(d)
    return None


def killed_part_way(np_, rank, extra):
    """Starts an -np job, SIGKILLs rank `rank` once the checkpoint holds 5 blocks; True if it was killed before the end."""
    proc = subprocess.Popen(mpi(np_, "catalogue", "--config", thesis, "--out", killed_out, "--threads", "1", "--quiet",
                                "--checkpoint-every", "21", *extra),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    target = os.path.getsize(killed_out + ".checkpoint") + 5 * 21 * RECORD if os.path.exists(killed_out + ".checkpoint") \
        else HEADER + 5 * 21 * RECORD
    killed = False
    deadline = time.time() + 300
    while proc.poll() is None and time.time() < deadline:
        ck = killed_out + ".checkpoint"
        if os.path.exists(ck) and os.path.getsize(ck) >= target:
            pid = rank_pid(rank)
            if pid:
                os.kill(pid, signal.SIGKILL)
                killed = True
                break
        time.sleep(0.005)
    proc.communicate(timeout=300)
    return killed and proc.returncode != 0


killed_out = os.path.join(tmp, "killed.h5")
check(killed_part_way(2, 0, []), "-np 2: rank 0 killed with SIGKILL part way")
check(not os.path.exists(killed_out), "after the kill: no output file")
size = os.path.getsize(killed_out + ".checkpoint")
check((size - HEADER) % RECORD == 0 and HEADER < size < HEADER + 2625 * RECORD,
      f"after the kill: a checkpoint of whole records, part of the grid ({size} bytes)")
check(killed_part_way(3, 1, ["--resume"]), "-np 3 --resume: a worker killed with SIGKILL part way")
check(not os.path.exists(killed_out), "after the second kill: no output file")
check(os.path.getsize(killed_out + ".checkpoint") > size, "the second run added to the checkpoint")
p = run([BIN, "catalogue", "--config", thesis, "--out", killed_out, "--threads", "2", "--quiet", "--resume", "--json"])
check(p.returncode == 0 and same_datasets(ref, killed_out),
      f"resumed as one process after two killed MPI runs: datasets identical ({p.stderr[-300:]!r})")
resumed = json.loads(p.stdout).get("resumed_points", -1) if p.returncode == 0 else -1
check(210 <= resumed < 2625 and resumed % 21 == 0,
      f"the summary counts the points taken from the checkpoint, whole configurations: {resumed}")
check(not leftovers(killed_out), f"after the resume only the output remains: {leftovers(killed_out)}")

# --- bad input: one line, from rank 0 only ------------------------------------------------------------------
bad_out = os.path.join(tmp, "bad.h5")
for args, want in (
        (["--config", os.path.join(tmp, "missing.json")], "--config"),
        (["--config", thesis, "--threads", "0"], "--threads"),
        (["--config", ref], "config"),  # an HDF5 file is not a run file
):
    p = run(mpi(2, "catalogue", *args, "--out", bad_out, "--quiet"))
    lines = orbmaint_lines(p.stderr)
    check(p.returncode == 2 and len(lines) == 1 and want in lines[0],
          f"{args}: exit 2 and one orbmaint line naming {want}: {p.returncode} {lines!r}")
    check(not os.path.exists(bad_out) and not leftovers(bad_out), f"{args}: nothing written")
# --help once, from rank 0; the other commands refuse to run as several ranks.
p = run(mpi(2, "catalogue", "--help"))
check(p.returncode == 0 and p.stdout.count("Usage:") == 1, f"--help printed once: {p.stdout.count('Usage:')}")
p = run(mpi(2, "simulate", "--label", "234", "--orbits", "1"))
lines = orbmaint_lines(p.stderr)
check(p.returncode == 2 and len(lines) == 1 and "only `orbmaint catalogue` runs across MPI ranks" in lines[0]
      and not p.stdout, f"simulate under mpirun refused: {p.returncode} {lines!r}")
# An existing output, refused by rank 0 before any work; the other ranks follow it quietly.
p = run(mpi(3, "catalogue", "--config", thesis, "--out", ref, "--quiet"))
lines = orbmaint_lines(p.stderr)
check(p.returncode == 2 and len(lines) == 1 and "exists" in lines[0],
      f"existing output: one line: {p.returncode} {lines!r} {p.stderr[-400:]!r}")

finish()
