#!/usr/bin/python3
"""tests/test_data_safety.py: what orbmaint's output files survive.

- kill -9 at chosen points (strace's fault injection delivers SIGKILL at the N-th write system
  call: before the checkpoint header, between checkpoint batches, before the output file), then
  --resume, killed again, resumed: every dataset equals an uninterrupted run's;
- checkpoints damaged by hand (a record torn in the middle, garbage after the last record, a
  flipped byte, records whose checksum is right but whose values are impossible, an older format):
  the tail is cut off before appending, impossible values are recomputed, never used;
- a full disk (a small tmpfs) while writing the output and while appending to the checkpoint:
  exit 1, one line, no temporary left, and the kept checkpoint resumes to the uninterrupted file;
- SIGINT/SIGTERM during a catalogue: the batch in flight is finished and saved, one line says how
  to continue, exit 130/143, and that command completes the file;
- outputs checked before any work: a directory, an empty path, an input file, two outputs that are
  one file, an output held by another process (the lock), --resume without a checkpoint over an
  existing file: exit 2, one line, nothing created or changed.

The reference values are those of the same binary run without interruption; the property tested is
that interruptions and damage never change them.

Usage: test_data_safety.py ORBMAINT_BINARY SOURCE_DIR
"""
import fcntl
import json
import os
import shlex
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
from h5compare import same_datasets  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
STRACE = shutil.which("strace")

HEADER = 40          # checkpoint header: magic, fingerprint, n_points, width, checksum
WIDTH = 10           # doubles per catalogue point
RECORD = 8 * (WIDTH + 2)


def run(*args, strace_inject=None, syscall="write", cwd=None):
    cmd = [BIN, *args]
    if strace_inject:
        cmd = [STRACE, "-f", "-o", "/dev/null", "-e", "trace=" + syscall, "-e", f"inject={syscall}:" + strace_inject, *cmd]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=cwd)


def fnv1a(data, h=1469598103934665603):
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def record(index, values):
    body = struct.pack("<Q", index) + struct.pack(f"<{WIDTH}d", *values)
    return body + struct.pack("<Q", fnv1a(body))


def leftovers(out):
    return [p for p in (out + ".tmp", out + ".lock") if os.path.exists(p)]


tmp = tempfile.mkdtemp()
cfg = json.load(open(os.path.join(SRC, "tests", "data", "small-catalogue.json")))
# 8 configurations x 5 bands: a catalogue's checkpoint holds whole configurations (blocks), so a
# batch of 5 points is one configuration.
cfg["bands"] = {"band_km": {"start": 40, "stop": 20, "step": 5}}
cfg["orbits"] = 10.0


def reference(spec, name):
    """Writes run file NAME.json and its uninterrupted catalogue NAME-ref.h5; returns both paths."""
    path, out = os.path.join(tmp, name + ".json"), os.path.join(tmp, name + "-ref.h5")
    json.dump(spec, open(path, "w"))
    p = run("catalogue", "--config", path, "--out", out, "--quiet")
    check(p.returncode == 0, f"{name} reference run: {p.stderr}")
    return path, out


few, ref = reference(cfg, "few")
N = 40
# A longer run (60 points, 50 orbits) for a signal sent from outside and a checkpoint filling a disk.
slow_json, slow_ref = reference({**cfg, "grid": {"td": [75, 100, 250], "b_kg_m2": [150, 300], "isp_s": [500, 1000]},
                                 "orbits": 50.0, "tol": 1e-12}, "slow")
N_SLOW = 60
geo_json = os.path.join(tmp, "geo.json")
shutil.copy(os.path.join(SRC, "configs", "chouw-2013-run-a.json"), geo_json)
sim_json = os.path.join(tmp, "sim.json")
shutil.copy(os.path.join(SRC, "configs", "sample-234.json"), sim_json)


def catalogue(out, *extra, **kw):
    # Batches of 5 points: write 1 is the checkpoint header, writes 2..9 the 8 batches, 10 the output.
    return run("catalogue", "--config", few, "--out", out, "--quiet", "--threads", "2", "--checkpoint-every", "5",
               *extra, **kw)


def resumed_equals_reference(out, what):
    p = catalogue(out, "--resume")
    check(p.returncode == 0, f"{what}: final resume exit {p.returncode}: {p.stderr!r}")
    check(os.path.exists(out) and same_datasets(ref, out), f"{what}: datasets identical to an uninterrupted run")
    check(not os.path.exists(out + ".checkpoint") and not leftovers(out), f"{what}: only the output remains")


# --- kill -9 at chosen writes, resumed, killed again, resumed ------------------------------------------
if STRACE is None:
    check(False, "strace is required (scripts/install-deps.sh installs it)")
else:
    # (On a resume the count restarts: write 1 is its first batch. "rename": killed as the complete
    # output is about to be renamed into place; the file itself is written with pwrite, not counted.)
    for kills in ([3, 6], [1, 2], ["rename"], [5, 3, 2], [4, "rename"], [2, 2, 2]):
        out = os.path.join(tmp, "kill-" + "-".join(map(str, kills)) + ".h5")
        for k, when in enumerate(kills):
            at = dict(strace_inject="signal=SIGKILL:when=1", syscall="rename") if when == "rename" else \
                dict(strace_inject=f"signal=SIGKILL:when={when}")
            p = catalogue(out, *(["--resume"] if k else []), **at)
            check(p.returncode in (-9, 137), f"kill at write {when}: killed ({p.returncode})")
            check(not os.path.exists(out), f"kill at write {when}: no output file yet")
            size = os.path.getsize(out + ".checkpoint")
            check(size == 0 or (size - HEADER) % RECORD == 0, f"kill at write {when}: whole records ({size} bytes)")
        resumed_equals_reference(out, f"kills at writes {kills}")

    # A complete checkpoint (killed just before the output file was written) to damage by hand.
    full_out = os.path.join(tmp, "full.h5")
    p = catalogue(full_out, strace_inject="signal=SIGKILL:when=1", syscall="rename")
    full = open(full_out + ".checkpoint", "rb").read()
    check(len(full) == HEADER + N * RECORD, f"complete checkpoint {len(full)} bytes")

    def damaged(name, data, valid_records, when=2):
        out = os.path.join(tmp, name + ".h5")
        open(out + ".checkpoint", "wb").write(data)
        # Resume, killed after its first batch: the damaged tail must have been cut off before it.
        p = catalogue(out, "--resume", strace_inject=f"signal=SIGKILL:when={when}")
        size = os.path.getsize(out + ".checkpoint")
        check(p.returncode in (-9, 137) and size == HEADER + (valid_records + 5) * RECORD,
              f"{name}: tail cut off, one batch appended ({size} bytes, {p.returncode})")
        resumed_equals_reference(out, name)

    damaged("torn-mid-record", full[: HEADER + 7 * RECORD + RECORD // 2], 7)
    damaged("torn-in-index", full[: HEADER + 3 * RECORD + 5], 3)
    damaged("garbage-tail", full[: HEADER + 10 * RECORD] + b"\0" * 50 + bytes(range(200)), 10)
    flipped = bytearray(full)
    flipped[HEADER + 4 * RECORD + 30] ^= 0x01
    damaged("flipped-byte", bytes(flipped[: HEADER + 12 * RECORD]), 4)
    # Without --quiet the resume says what it dropped (8 records from the flipped one to the end).
    out = os.path.join(tmp, "flipped-told.h5")
    open(out + ".checkpoint", "wb").write(bytes(flipped[: HEADER + 12 * RECORD]))
    p = run("catalogue", "--config", few, "--out", out, "--threads", "2", "--checkpoint-every", "5", "--resume")
    check(p.returncode == 0 and f"its last {8 * RECORD} bytes were incomplete or damaged" in p.stderr,
          f"a resume names the bytes it drops: {p.returncode} {p.stderr!r}")
    damaged("index-out-of-range", full[: HEADER + 6 * RECORD] + record(N + 3, [0.0] * WIDTH), 6)
    damaged("torn-header", full[:21], 0, when=3)  # the header is written again first

    # Checksums right, values impossible: a status 49 (which once indexed past an array), half a
    # burn, an infinite band, a negative slide count. Each point is recomputed, not used.
    good = [struct.unpack(f"<{WIDTH}d", full[HEADER + i * RECORD + 8: HEADER + i * RECORD + 8 + 8 * WIDTH])
            for i in range(N)]
    idx = [struct.unpack("<Q", full[HEADER + i * RECORD: HEADER + i * RECORD + 8])[0] for i in range(N)]
    bad = []
    for field, value in ((9, 49.0), (5, 2.5), (0, float("inf")), (6, -1.0), (9, float("nan"))):
        v = list(good[len(bad)])
        v[field] = value
        bad.append(record(idx[len(bad)], v))
    out = os.path.join(tmp, "implausible.h5")
    open(out + ".checkpoint", "wb").write(full[:HEADER] + b"".join(bad))
    p = catalogue(out, "--resume")
    check(p.returncode == 0, f"implausible records: exit {p.returncode}: {p.stderr!r}")
    check(os.path.exists(out) and same_datasets(ref, out), "implausible records recomputed: identical datasets")

    # A checkpoint of the first format is refused with a clear line, and left as it is.
    out = os.path.join(tmp, "old.h5")
    old = b"ORBMCKP1" + bytes(24) + bytes(88 * 3)
    open(out + ".checkpoint", "wb").write(old)
    p = catalogue(out, "--resume")
    check(p.returncode == 2 and p.stderr.count("\n") == 1 and "older format" in p.stderr and "--force" in p.stderr,
          f"old checkpoint refused: {p.returncode} {p.stderr!r}")
    check(open(out + ".checkpoint", "rb").read() == old and not os.path.exists(out) and not leftovers(out),
          "old checkpoint untouched, nothing written")
    p = catalogue(out, "--force")
    check(p.returncode == 0 and same_datasets(ref, out), "--force replaces an old checkpoint")

    # A header that is not even the format's mark (damaged, or another file): said so, not called
    # "a different configuration".
    out = os.path.join(tmp, "garbled.h5")
    garbled = b"XXXXXXXX" + full[8:]
    open(out + ".checkpoint", "wb").write(garbled)
    p = catalogue(out, "--resume")
    check(p.returncode == 2 and p.stderr.count("\n") == 1 and "is not an orbmaint checkpoint (its header is damaged"
          in p.stderr, f"damaged header: {p.returncode} {p.stderr!r}")
    check(open(out + ".checkpoint", "rb").read() == garbled and not os.path.exists(out), "damaged header untouched")

# --- a full disk --------------------------------------------------------------------------------------
mnt = os.path.join(tmp, "mnt")
os.mkdir(mnt)
mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", mnt], capture_output=True).returncode == 0
if not mounted:
    print("SKIP: full-disk cases need `mount -t tmpfs` (root); not permitted here")
else:
    try:
        filler = os.path.join(mnt, "filler")

        def fill(leave_bytes):
            """Fills the tmpfs, then frees `leave_bytes` (whole pages)."""
            fd = os.open(filler, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
            try:
                while os.write(fd, b"\0" * 4096) > 0:
                    pass
            except OSError:
                pass
            os.close(fd)
            size = os.path.getsize(filler)
            os.truncate(filler, max(0, size - leave_bytes))

        # (a) space for the checkpoint (one 4 KiB page) but not for the output (six).
        out = os.path.join(mnt, "cat.h5")
        fill(3 * 4096)
        p = catalogue(out)
        check(p.returncode == 1 and p.stderr.count("\n") == 1 and ".tmp" in p.stderr and "disk full" in p.stderr,
              f"full disk at the output: exit 1, one line: {p.returncode} {p.stderr!r}")
        check(not os.path.exists(out) and not leftovers(out), "full disk at the output: no output, no .tmp, no .lock")
        check(os.path.getsize(out + ".checkpoint") == HEADER + N * RECORD, "full disk at the output: checkpoint complete")
        elsewhere = os.path.join(tmp, "elsewhere.h5")
        shutil.copy(out + ".checkpoint", elsewhere + ".checkpoint")
        resumed_equals_reference(elsewhere, "full disk at the output, resumed elsewhere")
        os.remove(filler)
        resumed_equals_reference(out, "full disk at the output, resumed with space")
        os.remove(out)

        # (b) the checkpoint itself fills the disk: one page holds the header and 42 records, so the
        # ninth batch of 5 of the 60-point run does not fit (a second page holds the output file as
        # it is created; its values reach the disk at the end).
        out = os.path.join(mnt, "slow.h5")
        fill(2 * 4096)
        p = run("catalogue", "--config", slow_json, "--out", out, "--quiet", "--checkpoint-every", "5")
        size = os.path.getsize(out + ".checkpoint") if os.path.exists(out + ".checkpoint") else -1
        check(p.returncode == 1 and p.stderr.count("\n") == 1 and "checkpoint" in p.stderr and "No space" in p.stderr,
              f"full disk at the checkpoint: exit 1, one line: {p.returncode} {p.stderr!r}")
        check(size >= HEADER and (size - HEADER) % (5 * RECORD) == 0, f"full disk at the checkpoint: whole batches ({size})")
        check(not os.path.exists(out) and not leftovers(out), "full disk at the checkpoint: nothing else left")
        os.remove(filler)
        p = run("catalogue", "--config", slow_json, "--out", out, "--quiet", "--resume")
        check(p.returncode == 0 and same_datasets(slow_ref, out) and not os.path.exists(out + ".checkpoint"),
              f"full disk at the checkpoint, resumed with space: identical datasets {p.stderr!r}")
        os.remove(out)

        # (c) geo on a full disk.
        geo_out = os.path.join(mnt, "geo.h5")
        fill(0)
        p = run("geo", "--config", geo_json, "--out", geo_out)
        check(p.returncode == 1 and p.stderr.count("\n") == 1 and "No space left" in p.stderr,
              f"geo on a full disk: exit 1, one line: {p.returncode} {p.stderr!r}")
        check(not os.path.exists(geo_out) and not leftovers(geo_out), "geo on a full disk: no output, no .tmp, no .lock")
        os.remove(filler)
    finally:
        subprocess.run(["umount", mnt])

# --- SIGINT / SIGTERM ------------------------------------------------------------------------------------
# Deterministic: the signal arrives as the 4th write (the third batch) starts.
for sig, status in (("SIGINT", 130), ("SIGTERM", 143)):
    out = os.path.join(tmp, f"{sig}.h5")
    if STRACE is None:
        break
    p = catalogue(out, strace_inject=f"signal={sig}:when=4")
    check(p.returncode == status, f"{sig}: exit {p.returncode}, expected {status}")
    check(p.stderr.count("\n") == 1 and f"interrupted by {sig}: 15 of {N} points are saved" in p.stderr,
          f"{sig}: one line saying what is saved: {p.stderr!r}")
    check(os.path.getsize(out + ".checkpoint") == HEADER + 15 * RECORD, f"{sig}: the batch in flight is saved")
    check(not os.path.exists(out) and not leftovers(out), f"{sig}: no output, no .tmp, no .lock")
    hint = p.stderr.split("to continue, run: ", 1)[-1].strip()
    check(hint.endswith("--resume"), f"{sig}: the hint reruns with --resume: {hint!r}")
    q = subprocess.run(shlex.split(hint), capture_output=True, text=True, timeout=300)
    check(q.returncode == 0 and same_datasets(ref, out), f"{sig}: the printed command completes the file")

# A real SIGINT, sent by another process to a running catalogue, and a second orbmaint on the same
# --out refused while the first runs.
out = os.path.join(tmp, "sigint.h5")
args = ["catalogue", "--config", slow_json, "--out", out, "--quiet", "--threads", "1", "--checkpoint-every", "1"]
proc = subprocess.Popen([BIN, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
deadline = time.time() + 120
while time.time() < deadline and proc.poll() is None and (
        not os.path.exists(out + ".checkpoint") or os.path.getsize(out + ".checkpoint") < HEADER + 2 * RECORD):
    time.sleep(0.005)
proc.send_signal(signal.SIGSTOP)  # held mid-run (and holding its lock) while the second one tries
second = run(*args)
check(second.returncode == 2 and second.stderr.count("\n") == 1 and "another orbmaint process" in second.stderr,
      f"a second orbmaint on the same --out is refused: {second.returncode} {second.stderr!r}")
proc.send_signal(signal.SIGINT)
proc.send_signal(signal.SIGCONT)
_, err = proc.communicate(timeout=120)
check(proc.returncode == 130 and err.count("\n") == 1 and "to continue, run: " in err,
      f"SIGINT: exit {proc.returncode}, {err!r}")
size = os.path.getsize(out + ".checkpoint")
check((size - HEADER) % RECORD == 0 and size < HEADER + N_SLOW * RECORD, f"SIGINT: checkpoint of whole records ({size})")
check(not os.path.exists(out) and not leftovers(out), "SIGINT: no output, no .tmp, no .lock")
p = run(*args, "--resume")
check(p.returncode == 0 and same_datasets(slow_ref, out), "SIGINT, then --resume: identical to an uninterrupted run")

# Without --quiet the first signal is acknowledged at once, before the batch in flight is finished.
out = os.path.join(tmp, "told.h5")
loud = [a for a in args if a != "--quiet"]
proc = subprocess.Popen([BIN, *loud[:4], out, *loud[5:]], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
while time.time() < deadline + 120 and proc.poll() is None and (
        not os.path.exists(out + ".checkpoint") or os.path.getsize(out + ".checkpoint") < HEADER + 2 * RECORD):
    time.sleep(0.005)
proc.send_signal(signal.SIGINT)
_, err = proc.communicate(timeout=120)
check(proc.returncode == 130 and "orbmaint: SIGINT: finishing the points in flight and saving them (a second signal "
      "ends the run at once)" in err and "to continue, run: " in err, f"SIGINT acknowledged: {proc.returncode} {err!r}")

# A second signal while the batch in flight finishes ends the run at once; the lock goes with it and
# the checkpoint still resumes.
out = os.path.join(tmp, "twice.h5")
proc = subprocess.Popen([BIN, *args[:4], out, *args[5:]], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
while time.time() < deadline + 120 and proc.poll() is None and (
        not os.path.exists(out + ".checkpoint") or os.path.getsize(out + ".checkpoint") < HEADER + 2 * RECORD):
    time.sleep(0.005)
proc.send_signal(signal.SIGSTOP)
proc.send_signal(signal.SIGINT)
proc.send_signal(signal.SIGTERM)
proc.send_signal(signal.SIGCONT)
proc.communicate(timeout=120)
size = os.path.getsize(out + ".checkpoint")
check(proc.returncode in (-signal.SIGINT, -signal.SIGTERM), f"a second signal ends the run: {proc.returncode}")
check(not os.path.exists(out) and not leftovers(out) and (size - HEADER) % RECORD == 0,
      f"a second signal: no output, no .tmp, no .lock, whole records ({size})")
p = run(*args[:4], out, *args[5:], "--resume")
check(p.returncode == 0 and same_datasets(slow_ref, out), "a second signal, then --resume: identical")

# A signal while the last batch is computed: that batch is finished and the file completed (exit 0),
# or, had the signal come before the batch was handed out, the run stops as above (exit 130). The
# temporary file must survive the first signal either way (it once was removed by it: exit 1).
# 60 points of 2000 orbits: about a second, in one batch.
long_json, long_ref = reference({**json.load(open(slow_json)), "orbits": 2000.0}, "long")
out = os.path.join(tmp, "last-batch.h5")
proc = subprocess.Popen([BIN, "catalogue", "--config", long_json, "--out", out, "--quiet", "--checkpoint-every", "1000"],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
while proc.poll() is None and not os.path.exists(out + ".tmp"):
    time.sleep(0.002)
time.sleep(0.05)
proc.send_signal(signal.SIGINT)
_, err = proc.communicate(timeout=300)
if proc.returncode == 0:
    check(same_datasets(long_ref, out) and not leftovers(out) and not os.path.exists(out + ".checkpoint"),
          "SIGINT in the last batch: the file is completed")
else:
    check(proc.returncode == 130 and "to continue, run: " in err and not leftovers(out),
          f"SIGINT in the last batch: exit {proc.returncode}, {err!r}")

# Started with SIGINT ignored (as a background job of a script is), it stays ignored: the run completes.
out = os.path.join(tmp, "ignored.h5")
proc = subprocess.Popen([BIN, "catalogue", "--config", long_json, "--out", out, "--quiet", "--checkpoint-every", "20"],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
while proc.poll() is None and not os.path.exists(out + ".tmp"):
    time.sleep(0.002)
time.sleep(0.05)
proc.send_signal(signal.SIGINT)
proc.communicate(timeout=300)
check(proc.returncode == 0 and same_datasets(long_ref, out) and not leftovers(out),
      f"SIGINT ignored from the start stays ignored: exit {proc.returncode}")

# simulate has no checkpoint: SIGINT ends it as usual, and takes its lock files (and any temporary).
series_csv = os.path.join(tmp, "long.csv")
proc = subprocess.Popen([BIN, "simulate", "--orbits", "20000", "--print-interval", "100", "--series", series_csv,
                         "--arcs", series_csv + ".arcs"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def catches_sigint(pid):
    # Linux lists the caught signals in /proc: SIGINT is caught once the outputs are locked.
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("SigCgt:"):
                return int(line.split()[1], 16) & (1 << (signal.SIGINT - 1)) != 0
    except OSError:
        pass
    return False


while proc.poll() is None and not catches_sigint(proc.pid):
    time.sleep(0.002)
check(os.path.exists(series_csv + ".lock") and os.path.exists(series_csv + ".arcs.lock"), "simulate locks its outputs")
proc.send_signal(signal.SIGINT)
try:
    proc.communicate(timeout=60)
except subprocess.TimeoutExpired:
    proc.kill()
    proc.communicate()
check(proc.returncode == -signal.SIGINT, f"simulate ends on SIGINT: {proc.returncode}")
check(not any(os.path.exists(f) for f in [series_csv, *leftovers(series_csv), series_csv + ".arcs",
                                          *leftovers(series_csv + ".arcs")]), "simulate on SIGINT: nothing left")

# A GEO study has no checkpoint either: SIGINT stops it within a point; one line, exit 130, nothing left
# (a study of several seconds: the RK4 propagator at a 60 s step, one thread).
slow_geo = os.path.join(tmp, "slow-geo.json")
with open(slow_geo, "w") as f:
    json.dump({**json.load(open(geo_json)), "propagator": "rk4", "rk4_step_s": 60.0}, f)
geo_out = os.path.join(tmp, "slow-geo.h5")
proc = subprocess.Popen([BIN, "geo", "--config", slow_geo, "--out", geo_out, "--threads", "1"],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
while proc.poll() is None and not os.path.exists(geo_out + ".lock"):
    time.sleep(0.002)
time.sleep(0.2)  # into the sweep
proc.send_signal(signal.SIGINT)
_, err = proc.communicate(timeout=120)
check(proc.returncode == 130 and err == "orbmaint: interrupted by SIGINT: the study stopped and nothing was written "
      "(a study has no checkpoint)\n", f"geo on SIGINT: exit {proc.returncode}, {err!r}")
check(not os.path.exists(geo_out) and not leftovers(geo_out), "geo on SIGINT: nothing left")

# --- outputs checked before any work ---------------------------------------------------------------------
def refused(args, what, expect):
    before = sorted(os.listdir(tmp))
    stamps = {f: os.path.getmtime(os.path.join(tmp, f)) for f in before}
    p = run(*args)
    check(p.returncode == 2 and p.stderr.count("\n") == 1 and expect in p.stderr,
          f"{what}: exit {p.returncode}, {p.stderr!r}")
    after = sorted(os.listdir(tmp))
    check(after == before and all(os.path.getmtime(os.path.join(tmp, f)) == stamps[f] for f in after),
          f"{what}: nothing created or changed")


adir = os.path.join(tmp, "adir")
os.mkdir(adir)
ok_csv = os.path.join(tmp, "ok.csv")
refused(["catalogue", "--config", few, "--out", adir], "catalogue --out a directory", "is a directory")
refused(["catalogue", "--config", few, "--out", ""], "catalogue --out ''", "must name a file")
refused(["catalogue", "--config", few, "--out", few, "--force"], "catalogue --out its own config", "is an input")
refused(["catalogue", "--config", few, "--out", os.path.join(tmp, "nodir", "x.h5")], "catalogue --out in no directory",
        "does not exist or is not writable")
refused(["catalogue", "--config", few, "--out", ref, "--resume"], "--resume without a checkpoint over an existing file",
        "no checkpoint")
refused(["geo", "--config", geo_json, "--out", adir], "geo --out a directory", "is a directory")
for side in (".tmp", ".lock", ".checkpoint"):  # another run's side files
    refused(["catalogue", "--config", few, "--out", os.path.join(tmp, "other.h5" + side), "--force"],
            f"--out ending in {side}", "that is the name of orbmaint's temporary, lock or checkpoint files")
refused(["geo", "--config", geo_json, "--out", geo_json, "--force"], "geo --out its own config", "is an input")
refused(["simulate", "--orbits", "1", "--series", ok_csv, "--arcs", adir], "simulate --arcs a directory",
        "is a directory")
refused(["simulate", "--orbits", "1", "--series", ok_csv, "--arcs", ok_csv], "simulate --series and --arcs one file",
        "another output")
refused(["simulate", "--config", sim_json, "--series", sim_json], "simulate --series its own --config", "is an input")
lock = open(ref + ".lock", "w")
fcntl.flock(lock, fcntl.LOCK_EX)
before = os.path.getmtime(ref)
p = run("catalogue", "--config", few, "--out", ref, "--force", "--quiet")
check(p.returncode == 2 and p.stderr.count("\n") == 1 and "another orbmaint process" in p.stderr,
      f"a held lock refuses: {p.returncode} {p.stderr!r}")
check(os.path.getmtime(ref) == before and not os.path.exists(ref + ".checkpoint"), "a held lock: nothing written")
fcntl.flock(lock, fcntl.LOCK_UN)
lock.close()
os.remove(ref + ".lock")

# simulate's two outputs appear together, fsync'd and renamed, nothing left beside them.
arcs_csv = os.path.join(tmp, "arcs.csv")
p = run("simulate", "--orbits", "2", "--series", ok_csv, "--arcs", arcs_csv)
check(p.returncode == 0 and os.path.exists(ok_csv) and os.path.exists(arcs_csv), f"series and arcs written: {p.stderr}")
check(not leftovers(ok_csv) and not leftovers(arcs_csv), "no .tmp or .lock beside the CSV files")

finish()
