#!/usr/bin/python3
"""tests/test_cli.py: orbmaint simulate as a user runs it (exit codes, messages, outputs, README example).

Usage: test_cli.py ORBMAINT_BINARY SOURCE_DIR. Prints 'N passed, N failed' and exits non-zero on failure.
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]




def run(*args, cwd=None):
    p = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=cwd, timeout=300)
    return p.returncode, p.stdout, p.stderr


def bad_input(args, expected_stderr):
    """Bad input: status 2, exactly one line on stderr (matched exactly), nothing on stdout, no file."""
    with tempfile.TemporaryDirectory() as d:
        series = os.path.join(d, "s.csv")
        rc, out, err = run(*args, "--series", series)
        check(rc == 2, f"{args}: exit {rc}, expected 2 (stderr {err!r})")
        check(err == expected_stderr + "\n", f"{args}: stderr {err!r}, expected {expected_stderr!r}")
        check(out == "", f"{args}: stdout should be empty, got {out!r}")
        check(os.listdir(d) == [], f"{args}: files were written: {os.listdir(d)}")


cfg = os.path.join(SRC, "configs")

# --- JSON contract -------------------------------------------------------------------------------
rc, out, err = run("simulate", "--config", f"{cfg}/sample-234.json", "--json")
check(rc == 0, f"sample-234 --json exit {rc}: {err}")
res = json.loads(out)
for key in ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "thrust_time", "slide_time",
            "t_end", "steps", "rhs_evals", "status", "inputs"]:
    check(key in res, f"--json lacks {key}")
check(res["status"] == "ok", "sample status ok")
check(abs(res["actband"] - (res["r_max"] - res["r_min"])) < 1e-15, "actband = r_max - r_min")
check(res["inputs"]["band_km"] == 13.75 and abs(res["resolved"]["dr"] - 0.001035681) < 2e-9, "band resolved to dr")
# The resolved inputs reproduce the run: feed them back as a config.
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "resolved.json")
    json.dump(res["inputs"], open(path, "w"))
    rc, out2, err = run("simulate", "--config", path, "--json")
    check(rc == 0 and json.loads(out2)["actband"] == res["actband"], f"resolved inputs reproduce the run: {err}")

# --- the usual 1994 form: legacy file plus the prompted values, with a series ------------------------
with tempfile.TemporaryDirectory() as d:
    series = os.path.join(d, "series.csv")
    rc, out, err = run("simulate", "--legacy-input", f"{cfg}/appendix-d.input", "--alpha-deg", "70", "--dr",
                       "0.001035681", "--eth", "-0.499492695", "--orbits", "20", "--law", "legacy", "--series",
                       series, "--print-interval", "1", "--json")
    check(rc == 0, f"legacy run exit {rc}: {err}")
    res = json.loads(out)
    check(f"{res['actband']:.7f}" == "0.0059946", f"legacy ACTBAND {res['actband']} rounds to 0.0059946")
    rows = list(csv.reader(open(series)))
    check(rows[0] == ["orbit", "radius", "velocity", "fuel", "energy", "sma", "ecc", "apogee", "perigee", "period",
                      "drag", "gamma_deg", "thrust", "fkt_fuel"], f"series header {rows[0]}")
    check(len(rows) == 21, f"20 records plus header, got {len(rows)}")
    # Orbit 1 radius as printed in Appendix D ORBPAR: 0.999733807; full precision in the file.
    check(f"{float(rows[1][1]):.9f}" == "0.999733807", f"orbit-1 radius {rows[1][1]}")
    check(len(rows[1][1].replace("0.", "", 1)) >= 15, f"full precision: {rows[1][1]}")
    check(res["inputs"]["alpha_deg"] == 70 and res["inputs"]["orbits"] == 20, "flags override the legacy file")
    check(res["resolved"]["steps_per_orbit"] == 5000 and res["resolved"]["td"] == 75, "legacy file values used")

# --- dimensional spacecraft -----------------------------------------------------------------------
rc, out, err = run("simulate", "--config", f"{cfg}/platform-20t.json", "--json", "--orbits", "5")
check(rc == 0, f"platform run exit {rc}: {err}")
res = json.loads(out)
# Table 1 scaling B_bar = 2.403901513e4 * B/150 with B = 20000/(2.2*60); rho_b printed to 4 digits.
check(abs(res["resolved"]["bbar"] / (2.403901513e4 * (20000 / 132.0) / 150) - 1) < 5e-5, "platform B_bar")
check("spacecraft" in res["inputs"] and "td" not in res["inputs"], "inputs keep the spacecraft block")

# --- text summary -----------------------------------------------------------------------------------
rc, out, err = run("simulate", "--config", f"{cfg}/sample-234.json")
check(rc == 0 and "ACTBAND" in out and "status       ok" in out, f"text summary: {out}")

# --- help and version -------------------------------------------------------------------------------
rc, out, err = run("simulate", "--help")
check(rc == 0 and "--band-km" in out and "km" in out and "degrees" in out, "help lists flags with units")
rc, out, err = run("--version")
check(rc == 0 and re.match(r"\d+\.\d+\.\d+", out.strip()), f"version {out!r}")

# The help's own notation for a budget is accepted, and the value is the one given.
rc, out, err = run("simulate", "--orbits", "1", "--max-steps", "1e8", "--max-events", "2e6", "--json")
check(rc == 0 and json.loads(out)["inputs"]["max_steps"] == 100000000 and json.loads(out)["inputs"]["max_events"] == 2000000,
      f"--max-steps 1e8 accepted: {rc} {err}")

# --- bad input --------------------------------------------------------------------------------------
bad_input(["simulate", "--bbar", "0"], "orbmaint: --bbar: must be a finite number > 0")
bad_input(["simulate", "--td", "-1"], "orbmaint: --td: must be a finite number >= 0")
bad_input(["simulate", "--orbits", "0"], "orbmaint: --orbits: must be a number in (0, 1e5]")
bad_input(["simulate", "--alpha-deg", "90"], "orbmaint: --alpha-deg: must be a finite angle with |alpha| < 90 degrees")
bad_input(["simulate", "--dr", "1"], "orbmaint: --dr: must be a finite number with 0 <= dr < r0 (r0 = 1)")
# The default decay floor (0.985) above r_th: the message shows the values that meet.
bad_input(["simulate", "--dr", "0.02"], "orbmaint: decay_floor: must be in (0, r0 - dr): decay_floor 0.985 is not below "
          "r_th = r0 - dr = 1 - 0.02 (lower decay_floor, or give a smaller band or a higher r0)")
for text in ["nan", "inf", "abc", "", "0x10", "1e5x"]:
    bad_input(["simulate", "--td", text], f"orbmaint: --td: '{text}' is not a number (give a decimal such as 75, 0.5 or 1e-3)")
bad_input(["simulate", "--td", "1e400"], "orbmaint: --td: '1e400' is out of range (numbers must be finite, |x| < 1.8e308)")
bad_input(["simulate", "--max-steps", "1e13"], "orbmaint: --max-steps: must be a whole number in [1, 1e12]")
bad_input(["simulate", "--rb-km", "-1"], "orbmaint: --rb-km: must be > 0")
bad_input(["simulate", "--frobnicate", "3"], "orbmaint: --frobnicate: unknown option of orbmaint simulate (see orbmaint simulate --help)")
cat_cfg = os.path.join(SRC, "tests", "data", "small-catalogue.json")
# Whole-number flags take a whole decimal (1e0, 2.0), not hex or a fraction.
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run("catalogue", "--config", cat_cfg, "--out", os.path.join(d, "c.h5"), "--quiet", "--threads", "1e0",
                       "--checkpoint-every", "2.0e1")
    check(rc == 0 and os.path.exists(os.path.join(d, "c.h5")), f"--threads 1e0 --checkpoint-every 2.0e1: {rc} {err!r}")
    for bad in ("0x10", " 2", "1.5"):
        rc, out, err = run("catalogue", "--config", cat_cfg, "--out", os.path.join(d, "x.h5"), "--threads", bad)
        check(rc == 2 and err == f"orbmaint: --threads: must be a whole number from 1 to 1024 (got '{bad}')\n"
              and not os.path.exists(os.path.join(d, "x.h5")), f"--threads {bad!r}: {rc} {err!r}")
# A band given twice, a band too wide: named by their entries in the run file.
with tempfile.TemporaryDirectory() as d:
    for change, expected in (
            ({"bands": {"band_km": [10, 40, 10]}}, "orbmaint: config.bands.band_km[2]: repeats band_km[0] (10): give each value once"),
            ({"bands": {"band_km": [10, 1e5]}},
             "orbmaint: config.bands.band_km[1]: dr: must be a finite number with 0 <= dr < r0 (r0 = 1)"),
            ({"grid": {"td": [75, 75], "b_kg_m2": [150], "isp_s": [1000]}},
             "orbmaint: config.grid.td[1]: repeats td[0] (75): give each value once")):
        path = os.path.join(d, "c.json")
        json.dump({**json.load(open(cat_cfg)), **change}, open(path, "w"))
        never = os.path.join(d, "never.h5")
        rc, out, err = run("catalogue", "--config", path, "--out", never)
        check(rc == 2 and err == expected + "\n" and out == "" and not os.path.exists(never), f"{change}: {rc} {err!r}")
bad_input(["catalogue", "--config", cat_cfg, "--out", "never.h5", "--threads", "1.5"],
          "orbmaint: --threads: must be a whole number from 1 to 1024 (got '1.5')")
bad_input(["catalogue", "--config", cat_cfg, "--out", "never.h5", "--checkpoint-every", "x"],
          "orbmaint: --checkpoint-every: must be a whole number from 1 to 1000000 (got 'x')")
bad_input(["simualte", "--td", "75"],
          "orbmaint: 'simualte' is not a command (allowed: simulate, catalogue, lookup, geo; see orbmaint --help)")
bad_input(["simulate", "--law", "legacy", "--dry-mass", "0.5"],
          "orbmaint: --dry-mass: needs the sliding law (the legacy law has no propellant limit)")
bad_input(["simulate", "--law", "legacy", "--horizons", "10"], "orbmaint: --horizons: need the sliding law")
bad_input(["simulate", "--law", "legacy", "--until-settled"], "orbmaint: --until-settled: settle detection needs the sliding law")
bad_input(["simulate", "--law", "legacy", "--settle-window", "10"], "orbmaint: --settle-window: settle detection needs the sliding law")
bad_input(["simulate", "--law", "smart"], "orbmaint: --law: must be sliding or legacy, not 'smart'")
bad_input(["simulate", "--integrator", "euler"], "orbmaint: --integrator: must be dopri5, rk4, taylor, cvode or cvode-bdf, not 'euler'")
bad_input(["simulate", "--config", f"{SRC}/tests/data/nonexistent.json"],
          f"orbmaint: --config: File does not exist: {SRC}/tests/data/nonexistent.json")
bad_input(["simulate", "--config", f"{SRC}/tests/data/malformed.json"],
          f"orbmaint: --config: '{SRC}/tests/data/malformed.json' is not valid JSON (byte 21)")
bad_input(["simulate", "--legacy-input", f"{SRC}/tests/data/short.input"],
          f"orbmaint: --legacy-input: '{SRC}/tests/data/short.input' has 8 value lines, expected 9")
bad_input(["simulate", "--band-km", "10", "--dr", "0.001"],
          "orbmaint: --band-km: conflicts with dr/eth: give the band or the control parameters")
# A spacecraft block fixes r_b (its altitude) and the unit of mass (its mass_kg): a flag or key giving
# them instead was ignored (--rb-km) or scaled every kg wrongly (m0).
platform = f"{SRC}/configs/platform-20t.json"
bad_input(["simulate", "--config", platform, "--rb-km", "7000"],
          "orbmaint: --rb-km: conflicts with the spacecraft: give its altitude_km or rb_km there")
bad_input(["simulate", "--config", platform, "--m0", "2"],
          "orbmaint: --m0: conflicts with the spacecraft: its mass_kg is the unit of mass, m0 = 1")
with tempfile.TemporaryDirectory() as d:
    with_m0 = os.path.join(d, "m0.json")
    json.dump({**json.load(open(platform)), "m0": 2.0}, open(with_m0, "w"))
    rc, out, err = run("simulate", "--config", with_m0)
    check(rc == 2 and err == "orbmaint: config.m0: conflicts with the spacecraft: its mass_kg is the unit of mass, m0 = 1\n",
          f"m0 beside a spacecraft: {rc} {err!r}")
    # A lower layer's m0 under the spacecraft: the 1994 input file with M0BAR 2.
    heavy = os.path.join(d, "m0-2.input")
    open(heavy, "w").write(open(f"{SRC}/configs/appendix-d.input").read().replace(
        "1.000000000D+00      M0BAR", "2.000000000D+00      M0BAR"))
    rc, out, err = run("simulate", "--legacy-input", heavy, "--config", platform)
    check(rc == 2 and err == "orbmaint: legacy-input.m0: conflicts with the spacecraft: its mass_kg is the "
          "unit of mass, m0 = 1\n", f"a lower m0 under a spacecraft: {rc} {err!r}")
rc, out, err = run("simulate", "--series", "/nonexistent-dir/s.csv")
check(rc == 2 and err == "orbmaint: --series: directory of '/nonexistent-dir/s.csv' does not exist or is not "
      "writable\n", f"unwritable series: {rc} {err!r}")

# --- the README examples run as written ------------------------------------------------------------------
readme = open(os.path.join(SRC, "README.md")).read()
examples = re.findall(r"^\$ (orbmaint simulate .*)$", readme, re.M)
check(len(examples) >= 1, "README has orbmaint simulate examples")
for line in examples:
    args = line.split()[1:]
    rc, out, err = run(*args, cwd=SRC)
    check(rc == 0, f"README example {line!r}: exit {rc} {err}")

finish()
