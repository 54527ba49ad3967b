#!/usr/bin/python3
"""tests/test_readme_lookup.py: the README's quick-start catalogue and lookup print what the README shows.

The quick start shows a fenced block of commands ('$ orbmaint ...') each followed by its output. This
test takes the block that holds the 'orbmaint lookup' command, runs every command in it as written
(from the repository root, with 'orbmaint' standing for the binary and the catalogue file moved to a
scratch directory), and compares each printed line with the README's exactly. The only thing masked is
the catalogue's elapsed time ('in 1.41 s'), which depends on the machine. On the catalogue it built, it
also checks that `lookup --refine` ranks settings by their refined fuel (configuration 233, 0.012 r_b,
where the interpolated fuel ranks them the other way), and lists a setting that two grid intervals
refine to once (configuration 342, 0.0086 r_b).

Usage: test_readme_lookup.py ORBMAINT_BINARY SOURCE_DIR. Prints 'N passed, N failed' and exits non-zero on
failure.
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
FILE_FLAGS = ("--out", "--catalogue")  # the flags whose value is the catalogue file
ELAPSED = re.compile(r" in [0-9]+(\.[0-9]+)? s -> ")


def readme_block():
    """The fenced block of the README that contains an 'orbmaint lookup' command, as a list of lines."""
    blocks, block = [], None
    for line in open(os.path.join(SRC, "README.md")).read().splitlines():
        if line.startswith("```") and block is None:
            block = []
        elif line.startswith("```"):
            blocks.append(block)
            block = None
        elif block is not None:
            block.append(line)
    return next((b for b in blocks if any(line.startswith("$ orbmaint lookup ") for line in b)), [])


def commands_and_outputs(lines):
    """[(command, [output lines])] in block order; blank lines between a command's output and the next go."""
    pairs = []
    for line in lines:
        if line.startswith("$ "):
            pairs.append((line[2:], []))
        elif pairs:
            pairs[-1][1].append(line)
    return [(cmd, "\n".join(out).rstrip("\n").splitlines()) for cmd, out in pairs]


def mask_elapsed(line):
    return ELAPSED.sub(" in <elapsed> s -> ", line)


pairs = commands_and_outputs(readme_block())
check([cmd.split()[:2] for cmd, _ in pairs] == [["orbmaint", "catalogue"], ["orbmaint", "lookup"]],
      f"README block holds a catalogue and a lookup command: {[cmd for cmd, _ in pairs]}")

with tempfile.TemporaryDirectory() as scratch:
    for cmd, expected in pairs:
        args = shlex.split(cmd)
        check(args[0] == "orbmaint", f"README command {cmd!r} runs orbmaint")
        # The catalogue goes to the scratch directory; its printed path is mapped back to the README's.
        moved = {}
        for i, arg in enumerate(args[:-1]):
            if arg in FILE_FLAGS:
                moved[args[i + 1]] = os.path.join(scratch, os.path.basename(args[i + 1]))
                args[i + 1] = moved[args[i + 1]]
        p = subprocess.run([BIN, *args[1:]], capture_output=True, text=True, cwd=SRC, timeout=600)
        check(p.returncode == 0, f"{cmd!r}: exit {p.returncode}, stderr {p.stderr!r}")
        check(p.stderr == "", f"{cmd!r}: stderr {p.stderr!r}")
        printed = p.stdout
        for readme_path, scratch_path in moved.items():
            printed = printed.replace(scratch_path, readme_path)
        printed = [mask_elapsed(line) for line in printed.splitlines()]
        expected = [mask_elapsed(line) for line in expected]
        check(len(expected) >= 3, f"{cmd!r}: the README shows its output ({len(expected)} lines)")
        check(len(printed) == len(expected), f"{cmd!r}: printed {len(printed)} lines, the README shows {len(expected)}")
        for n, (got, want) in enumerate(zip(printed, expected), 1):
            check(got == want, f"{cmd!r} line {n}:\n  printed {got!r}\n  README  {want!r}")

    # On the thesis catalogue just built: configuration 233 at 0.012 r_b has two settings whose
    # interpolated and refined fuels rank them in opposite orders; --refine ranks by the refined fuel.
    thesis = next((v for v in moved.values() if v.endswith(".h5")), None) if pairs else None
    if thesis:
        import json
        p = subprocess.run([BIN, "lookup", "--catalogue", thesis, "--label", "233", "--band", "0.012", "--json"],
                           capture_output=True, text=True)
        q = subprocess.run([BIN, "lookup", "--catalogue", thesis, "--label", "233", "--band", "0.012", "--refine",
                            "--json"], capture_output=True, text=True)
        plain, refined = json.loads(p.stdout)["solutions"], json.loads(q.stdout)["solutions"]
        check(len(plain) == 2 and plain[0]["fuel"] < plain[1]["fuel"], f"233: two settings by fuel: {plain}")
        check(len(refined) == 2 and all(s["refine_converged"] for s in refined)
              and refined[0]["refined_fuel"] < refined[1]["refined_fuel"] and refined[0]["most_fuel_efficient"]
              and refined[0]["dr"] == plain[1]["dr"], f"233 --refine: the least refined fuel first and marked: {refined}")
        # Configuration 342 at 0.0086 r_b: two grid intervals refine to one setting, listed once.
        q = subprocess.run([BIN, "lookup", "--catalogue", thesis, "--label", "342", "--band", "0.0086", "--refine",
                            "--json"], capture_output=True, text=True)
        p = subprocess.run([BIN, "lookup", "--catalogue", thesis, "--label", "342", "--band", "0.0086", "--json"],
                           capture_output=True, text=True)
        refined = json.loads(q.stdout)["solutions"]
        drs = sorted(s["refined_dr"] for s in refined)
        check(all(s["refine_converged"] for s in refined) and len(refined) < len(json.loads(p.stdout)["solutions"])
              and all(b - a > 1e-8 * a for a, b in zip(drs, drs[1:])), f"342 --refine: each refined setting once: {drs}")
        # Configuration 242 at 30 km: a refinement that does not converge (the band jumps over the
        # request) ranks after those that found the band, whatever its fuel.
        q = subprocess.run([BIN, "lookup", "--catalogue", thesis, "--label", "242", "--band-km", "30", "--refine",
                            "--json"], capture_output=True, text=True)
        ranked = json.loads(q.stdout)["solutions"]
        solved = [s["refine_converged"] for s in ranked]
        check(False in solved and solved == sorted(solved, reverse=True) and ranked[0]["most_fuel_efficient"],
              f"242 --refine: converged settings first: {solved}")

finish()
