"""tests/test_bad_input.py: many malformed inputs, each refused cleanly.

Usage: test_bad_input.py ORBMAINT SOURCE_DIR

Generates several hundred bad inputs for simulate, catalogue, lookup and geo: mutations of the
shipped run files (every value replaced by one of the wrong type, required keys deleted, numbers
that overflow a double, values outside their range, unknown and duplicate keys, trailing text,
truncations, non-object files), malformed flags, and malformed catalogue HDF5 files (missing or
mistyped datasets, wrong shapes, non-finite values at ok points, bad status values, damaged
run_config, the old layout, truncated or zeroed files). Every mutation is invalid by construction (no generated
input is a valid run that would start a computation).

For each one it checks: exit status 2, one to three lines on stderr, nothing on stdout, no file
created in the working directory, and no hang (a generous timeout detects one; it is not a speed
assertion).
"""
import concurrent.futures
import copy
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish

BIN, SRC = sys.argv[1], sys.argv[2]
CFG = os.path.join(SRC, "configs")
HANG_SECONDS = 120  # a run that takes this long on a bad input is hung

tmp = tempfile.mkdtemp(prefix="orbmaint-bad-input-")
inputs = os.path.join(tmp, "inputs")  # bad files live here ...
work = os.path.join(tmp, "work")      # ... and every command runs here, which must stay empty
os.mkdir(inputs)
os.mkdir(work)

seen = set()
counts = {}
jobs = []  # (args, what), run together at the end


def refused(args, what):
    """Queues a run of orbmaint that must be a clean refusal (see run_one)."""
    key = tuple(args)
    if key in seen:
        return
    seen.add(key)
    jobs.append((list(args), what))


def run_one(index, args, what):
    """Runs orbmaint in its own empty directory; returns what failed, or None."""
    cwd = os.path.join(work, str(index))
    os.mkdir(cwd)
    try:
        p = subprocess.run([BIN, *args], cwd=cwd, capture_output=True, text=True, errors="replace",
                           timeout=HANG_SECONDS)
    except subprocess.TimeoutExpired:
        return f"{what}: hung (no answer in {HANG_SECONDS} s)"
    finally:
        left = os.listdir(cwd)
        shutil.rmtree(cwd)
    lines = p.stderr.splitlines()
    if p.returncode == 2 and 1 <= len(lines) <= 3 and p.stderr.endswith("\n") and p.stdout == "" and not left:
        return None
    return f"{what}: exit {p.returncode}, stderr {p.stderr[:300]!r}, stdout {p.stdout[:100]!r}, left {left}"


def run_all():
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda j: run_one(j[0], *j[1]), enumerate(jobs)))
    for (args, what), failure in zip(jobs, results):
        counts[args[0] if args else "-"] = counts.get(args[0] if args else "-", 0) + 1
        check(failure is None, failure)


def write_text(name, text, binary=False):
    path = os.path.join(inputs, name)
    with open(path, "wb" if binary else "w") as f:
        f.write(text)
    return path


# --- the commands, each taking a run file ---------------------------------------------------------
def simulate_with(path):
    return ["simulate", "--config", path, "--series", "s.csv", "--arcs", "a.csv"]


def catalogue_with(path):
    return ["catalogue", "--config", path, "--out", "out.h5", "--quiet"]


def geo_with(path):
    return ["geo", "--config", path, "--out", "out.h5"]


RUN_FILES = [
    ("simulate", os.path.join(CFG, "sample-234.json"), simulate_with),
    ("simulate", os.path.join(CFG, "platform-20t.json"), simulate_with),
    ("catalogue", os.path.join(CFG, "thesis-1994.json"), catalogue_with),
    ("geo", os.path.join(CFG, "chouw-2013-run-a.json"), geo_with),
]

counter = [0]


def refused_text(text, command, what, binary=False):
    counter[0] += 1
    path = write_text(f"bad{counter[0]}.json", text, binary)
    refused(command(path), what)


def refused_json(obj, command, what):
    refused_text(json.dumps(obj), command, what)


# Replacements of the wrong kind for a value of each kind: none of them is valid anywhere in a run
# file (numbers must be numbers, strings strings, objects objects with known keys, lists non-empty
# lists of numbers).
def wrong_kinds(v):
    if isinstance(v, bool):
        return ["yes", 1, None, [], {"x": 1}]
    if isinstance(v, (int, float)):
        return [str(v), None, True, [], {"start": v}, [str(v)]]
    if isinstance(v, str):
        return [5, None, True, [v], {"x": v}]
    if isinstance(v, list):
        return ["x", None, True, [], ["x"], [None], {"bogus": 1}]
    if isinstance(v, dict):
        return ["x", None, True, [], {"bogus": 1}]
    return []


def paths(obj, prefix=()):
    """Every (path, value) of the tree, objects and lists included."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield prefix + (k,), v
            yield from paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj[:2]):
            yield prefix + (i,), v
            yield from paths(v, prefix + (i,))


def replaced(obj, path, value):
    out = copy.deepcopy(obj)
    node = out
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return out


def deleted(obj, path):
    out = copy.deepcopy(obj)
    node = out
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]
    return out


# Keys without which a run file is incomplete (deleting an optional key gives a valid run).
REQUIRED = {
    "platform-20t.json": [("spacecraft", k) for k in ("mass_kg", "area_m2", "cd", "isp_s", "rho_b_kg_m3",
                                                      "scale_height_km", "thrust_to_drag", "altitude_km")],
    "thesis-1994.json": [("grid",), ("bands",), ("grid", "td"), ("grid", "b_kg_m2"), ("grid", "isp_s"),
                         ("bands", "band_km"), ("bands", "band_km", "step"), ("bands", "band_km", "stop"),
                         ("bands", "band_km", "start")],
    "small-catalogue.json": [("grid",), ("bands",), ("grid", "td"), ("grid", "isp_s")],
    "chouw-2013-run-a.json": [("elements",), ("epoch",), ("first_burn",), ("elements", "a_km"), ("elements", "e"),
                              ("elements", "i_deg"), ("elements", "raan_deg"), ("elements", "argp_deg"),
                              ("elements", "nu_deg"), ("first_burn", "start"), ("separation_h", "step"),
                              ("ratio", "stop")],
}

# Values outside what a key allows (by key path), each a physical or size limit.
OUT_OF_RANGE = {
    "simulate": {
        ("td",): [-1, -1e-300], ("bbar",): [0, -1], ("pbar",): [-0.5], ("beta_bar",): [-1],
        ("alpha_deg",): [90, -90, 1e300], ("r0",): [0, -1], ("m0",): [0, -2], ("dr",): [-0.1, 1, 5],
        ("eth",): [0, 0.5, 1e300], ("band_km",): [-1, -1e-9], ("rb_km",): [0, -1, -6638.137],
        ("orbits",): [0, -1, 1e6, 1e300], ("tol",): [0, 1, 1e-20, -1e-12], ("steps_per_orbit",): [1, 0, 1e9],
        ("print_interval",): [-1, 1e-12, 1e-300], ("decay_floor",): [0, 1, -1, 2], ("max_steps",): [0, -5, 1.5, 1e13,
                                                                                                      1e300],
        ("max_events",): [0, 1e13, 2.5], ("law",): ["smart", "", "SLIDING"],
        ("integrator",): ["euler", "", "rk45"],
    },
    "spacecraft": {k: [0, -1] for k in ("mass_kg", "area_m2", "cd", "isp_s", "rho_b_kg_m3", "scale_height_km",
                                        "thrust_to_drag", "altitude_km")},
    "catalogue": {
        ("rb_km",): [0, -1], ("alpha_deg",): [90, 1e300], ("beta_bar",): [-1], ("orbits",): [0, 1e6],
        ("tol",): [0, 1], ("max_steps",): [0, 1e13, 0.5], ("max_events",): [-1], ("decay_floor",): [0, 1],
        ("steps_per_orbit",): [2, 1e9], ("law",): ["smart"], ("integrator",): ["euler"],
        ("bbar_per_b_kg_m2",): [0, -1], ("pbar_times_isp_s",): [0, -1],
        ("grid", "td"): [[-1], [75, -75], [75, 100, 75]], ("grid", "b_kg_m2"): [[0], [150, -1], [150, 150]],
        ("grid", "isp_s"): [[0], [-1000], [1000, 1000.0]],
        ("bands", "band_km"): [[-1], [40, 10, 40], {"start": 0, "stop": 10, "step": 3}, {"start": 0, "stop": 10, "step": 0},
                               {"start": 0, "stop": 10, "step": -1}, {"start": 0, "stop": 1e7, "step": 1e-3}, [1e300]],
        ("trust",): [{"error_estimate": 1}],
        # axes that each pass the per-axis limit but whose product does not
        ("grid",): [{"td": {"start": 1, "stop": 1000, "step": 1}, "bbar": {"start": 1, "stop": 1000, "step": 1},
                     "pbar": {"start": 1, "stop": 1000, "step": 1}},
                    {"td": {"start": 1, "stop": 1000, "step": 1}, "bbar": {"start": 1, "stop": 1001, "step": 1}, "pbar": [1]}],
    },
    "geo": {
        ("elements", "a_km"): [0, -42086.0, 1e9, 6000], ("elements", "e"): [1.0, -0.1, 0.5],
        ("epoch",): ["2012-02-30T00:00:00", "2011-02-29T00:00:00", "2012-04-31T00:00:00", "2012-03-28T24:00:00",
                     "2012-03-28T12:60:00", "2012-03-28T12:13:60", "2012-13-01T00:00:00", "2012-00-10T00:00:00",
                     "2012-03-00T00:00:00", "2012-03-28", "2012-03-28T12:13:31Z", "2012-3-28T12:13:31",
                     "1800-01-01T00:00:00", "2200-01-01T00:00:00", " 2012-03-28T12:13:31", "2012-03-28T12:13:31 ",
                     "yesterday", "", "2012-03-28T12:13:31.", "+2012-03-28T12:13:31"],
        ("first_burn",): ["2012-03-28T00:00:00", "2012-02-30T00:00:00", {"start": "2012-03-29T00:00:00", "step": 1},
                          {"start": "2012-03-29T00:00:00", "stop": "2012-03-29T23:00:00", "step_h": 0},
                          {"start": "2012-03-29T00:00:00", "stop": "2012-03-29T23:00:00", "step_h": -1},
                          {"start": "2012-03-29T00:00:00", "stop": "2012-03-29T23:00:00", "step_h": 1e-6},
                          {"start": "2012-03-29T00:00:00", "stop": "2012-03-29T23:00:00", "step_h": 0.7},
                          {"stop": "2012-03-29T23:00:00"}],
        ("separation_h",): [0, -1, 1e300, [12, 0], {"start": 9, "stop": 15, "step": 0}],
        ("ratio",): [1.5, -0.5, {"start": 0.0, "stop": 1.5, "step": 0.5}, {"start": 0, "stop": 1, "step": 1e-7}],
        ("propagate_after_h",): [-1, 1e300, 1e7], ("target_longitude_deg",): [-180, 181, 1e300],
        ("propagator",): ["euler", "", "Kepler"], ("rk4_step_s",): [0, -10, 1e-9, 1e300],
        ("dv_reference",): ["v", ""], ("nominal_separation_h",): [0, -12, 1e300],
        ("history_step_s",): [0, -600, 1e-12, 1e-5],
    },
}

# Whole-study changes that pass every per-key check but ask for more than can run.
GEO_TOO_BIG = [
    {"propagator": "rk4", "rk4_step_s": 0.001},                                  # RK4 steps
    {"propagate_after_h": 1e6},                                                  # history samples at 600 s
    {"history_step_s": 0.01},                                                    # history samples
    {"ratio": {"start": 0, "stop": 1, "step": 1e-5}, "separation_h": {"start": 1, "stop": 100, "step": 0.01}},
    {"ratio": {"start": 0, "stop": 1, "step": 1e-4}, "separation_h": {"start": 9, "stop": 15, "step": 0.001}},
]


def mutate_run_files():
    for command_name, path, command in RUN_FILES:
        name = os.path.basename(path)
        text = open(path).read()
        obj = json.loads(text)
        # Every value of the tree replaced by values of the wrong kind.
        # (One of them per value, in turn, to keep the run short; every kind is used across the values.)
        for i, (p, v) in enumerate(paths(obj)):
            kinds = wrong_kinds(v)
            for w in [kinds[i % len(kinds)]] if kinds else []:
                if name == "appendix-d.json" and len(p) == 1 and p[0] not in ("td", "law", "orbits", "name"):
                    continue  # sample-234.json covers the same keys
                refused_json(replaced(obj, p, w), command, f"{name}: {p} = {w!r}")
        # Numbers that overflow a double, and JSON's missing NaN/Infinity, in place of each number.
        tokens = ["1e400", "-1e400", "NaN", "Infinity", "-Infinity", "1e99999"]
        for i, (p, v) in enumerate(paths(obj)):
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                for token in [tokens[i % len(tokens)]]:
                    marker = "__NUMBER__"
                    t = json.dumps(replaced(obj, p, marker)).replace(f'"{marker}"', token)
                    refused_text(t, command, f"{name}: {p} = {token}")
        # Required keys deleted.
        for p in REQUIRED.get(name, []):
            refused_json(deleted(obj, p), command, f"{name}: {p} deleted")
        # Unknown keys, at the top and in every nested object.
        refused_json({**obj, "bogus": 1}, command, f"{name}: unknown top-level key")
        for p, v in paths(obj):
            if isinstance(v, dict):
                refused_json(replaced(obj, p, {**v, "bogus_key": 0}), command, f"{name}: unknown key in {p}")
        # Duplicate keys, written into the text (a JSON library would drop them): each top-level key twice.
        for k, v in obj.items():
            dup = "{" + json.dumps(k) + ": " + json.dumps(v) + ", " + text.lstrip()[1:]
            refused_text(dup, command, f"{name}: duplicate key {k}")
        for p, v in paths(obj):
            if isinstance(v, dict) and v:
                k0 = next(iter(v))
                marker = "__DUP__"
                t = json.dumps(replaced(obj, p, marker))
                inner = json.dumps(v)
                t = t.replace(f'"{marker}"', "{" + json.dumps(k0) + ": " + json.dumps(v[k0]) + ", " + inner[1:])
                refused_text(t, command, f"{name}: duplicate key {k0} in {p}")
        # Text after the object.
        file_index = [f for _, f, _ in RUN_FILES].index(path)
        tails = ["x", "}", "{}", ",", "[", "null", "0", '{"td": 1}', "\x00", "//"]
        for tail in [tails[(4 * file_index + k) % len(tails)] for k in range(4)]:
            refused_text(text.rstrip() + tail, command, f"{name}: trailing {tail!r}")
        # Truncations: any prefix that stops before the closing brace.
        body = text.rstrip()
        for cut in sorted({1 + file_index, len(body) // (3 + file_index), len(body) - 1}):
            refused_text(body[:cut], command, f"{name}: truncated at {cut}")
        # Not an object at all.
        others = ["", "   \n", "[]", "[" + text + "]", "5", '"text"', "null", "true", "\ufeff"]
        for other in [others[(3 * file_index + k) % len(others)] for k in range(3)]:
            refused_text(other, command, f"{name}: top level {other[:10]!r}")
        refused_text(b'{"name": "\xff\xfe"}', command, f"{name}: invalid UTF-8", binary=True)
        # Values outside their range.
        ranges = OUT_OF_RANGE["simulate"] if command_name == "simulate" else OUT_OF_RANGE[command_name]
        if command_name == "simulate" and "spacecraft" in obj:
            for k, vals in OUT_OF_RANGE["spacecraft"].items():
                if k in obj["spacecraft"]:
                    for w in vals:
                        refused_json(replaced(obj, ("spacecraft", k), w), command, f"{name}: spacecraft.{k} = {w}")
            continue
        for p, vals in ranges.items():
            for w in vals:
                base = obj
                if command_name == "simulate" and p[0] in ("dr", "eth") and "band_km" in obj:
                    base = deleted(obj, ("band_km",))
                if command_name == "simulate" and p[0] == "band_km" and "dr" in obj:
                    base = deleted(deleted(obj, ("dr",)), ("eth",))
                if p[0] == "b_kg_m2" and "b_kg_m2" not in obj.get("grid", {}):
                    continue
                refused_json(replaced(base, p, w), command, f"{name}: {p} = {w!r}")
        if command_name == "geo":
            for change in GEO_TOO_BIG:
                refused_json({**obj, **change}, command, f"{name}: too big {change}")


def bad_flags():
    sim = ["simulate", "--orbits", "1", "--series", "s.csv"]
    numeric = ["--td", "--bbar", "--pbar", "--beta-bar", "--alpha-deg", "--r0", "--m0", "--dr", "--eth", "--band-km",
               "--rb-km", "--orbits", "--tol", "--steps-per-orbit", "--print-interval", "--decay-floor", "--max-steps",
               "--max-events"]
    not_numbers = ["", " ", "abc", "nan", "NaN", "inf", "-inf", "Infinity", "1e400", "-1e400", "0x10", "1,5", "1.2.3",
                   "1e", "--", "1 2", "+-1", "1d3", "٣"]
    for i, flag in enumerate(numeric):
        for k in range(5):
            text = not_numbers[(5 * i + k) % len(not_numbers)]
            refused([*sim, f"{flag}={text}"], f"simulate {flag}={text!r}")
    ranges = {"--td": ["-1"], "--bbar": ["0", "-1"], "--pbar": ["-1"], "--beta-bar": ["-1"], "--alpha-deg": ["90", "-91"],
              "--r0": ["0", "-1"], "--m0": ["0"], "--dr": ["-0.01", "1"], "--eth": ["0", "1"],
              "--band-km": ["-1"], "--rb-km": ["-1", "0", "-6638"], "--orbits": ["0", "-1", "1e6"],
              "--tol": ["0", "1", "1e-16"], "--steps-per-orbit": ["7", "1e8"], "--print-interval": ["-1", "1e-12", "1e-7"],
              "--decay-floor": ["0", "1"], "--max-steps": ["0", "-1", "1.5", "1e13", "99999999999999999999999"],
              "--max-events": ["0", "1e13", "0.5"]}
    for flag, vals in ranges.items():
        for v in vals:
            refused([*sim, f"{flag}={v}"], f"simulate {flag}={v}")
    refused([*sim, "--print-interval=1e-12"], "simulate series of 5e13 rows")
    refused(["simulate", "--orbits", "1", "--law", "legacy", "--print-interval", "1e-5", "--series", "s.csv"],
            "legacy print interval below half a step")
    refused([*sim, "--band-km", "10", "--dr", "0.001"], "band and dr together")
    for law in ["", "smart", "Sliding"]:
        refused([*sim, f"--law={law}"], f"--law {law!r}")
    for integ in ["", "euler", "RK4"]:
        refused([*sim, f"--integrator={integ}"], f"--integrator {integ!r}")
    # Settings the legacy law would ignore (it takes the 1994 program's fixed RK4 steps).
    for extra in [["--integrator", "dopri5"], ["--integrator", "taylor"], ["--tol", "1e-9"], ["--decay-floor", "0.9"]]:
        refused([*sim, "--law", "legacy", *extra], f"legacy law with {extra[0]}")
    refused(["simulate", "--config", os.path.join(CFG, "appendix-d.json"), "--integrator", "rk4"],
            "a legacy-law run file with an integrator")
    refused([*sim, "--frobnicate", "3"], "unknown flag")
    refused([*sim, "--td"], "flag without value")
    refused(["simulate", "--config", os.path.join(inputs, "nonexistent.json")], "missing config")
    refused(["simulate", "--config", inputs], "config is a directory")
    refused(["simulate", "--config", "/dev/null"], "config is /dev/null")
    refused(["simulate", "--config", "/dev/zero"], "config is /dev/zero")
    refused(["frobnicate"], "unknown subcommand")
    refused([], "no subcommand")
    # The 1994 input file.
    legacy = open(os.path.join(CFG, "appendix-d.input")).read().splitlines()
    variants = {
        "short": legacy[:8], "long": legacy + legacy[:1], "renamed": [legacy[0].replace("R0BAR", "RBAR")] + legacy[1:],
        "not a number": ["one R0BAR"] + legacy[1:], "overflow": ["1.0D+400 R0BAR"] + legacy[1:],
        "nan": ["nan R0BAR"] + legacy[1:], "negative step": legacy[:3] + ["-2.0D-04 STEP"] + legacy[4:],
        "zero step": legacy[:3] + ["0 STEP"] + legacy[4:], "empty": [], "value only": ["1.0"] + legacy[1:],
        "zero radius": ["0 R0BAR"] + legacy[1:], "swapped": [legacy[1], legacy[0]] + legacy[2:],
    }
    for name, lines in variants.items():
        path = write_text(f"legacy-{name.replace(' ', '-')}.input", "\n".join(lines) + "\n")
        refused(["simulate", "--legacy-input", path, "--alpha-deg", "70"], f"legacy input {name}")
    # catalogue and geo flags.
    small = os.path.join(SRC, "tests", "data", "small-catalogue.json")
    run_a = os.path.join(CFG, "chouw-2013-run-a.json")
    for cmd, cfg in [("catalogue", small), ("geo", run_a)]:
        for threads in ["0", "", "x", "2000", "-1", "1.5"]:
            refused([cmd, "--config", cfg, "--out", "out.h5", f"--threads={threads}"], f"{cmd} --threads {threads!r}")
        refused([cmd, "--config", cfg], f"{cmd} without --out")
        refused([cmd, "--out", "out.h5"], f"{cmd} without --config")
        refused([cmd, "--config", cfg, "--out", "out.h5", "--bogus"], f"{cmd} unknown flag")
    for every in ["0", "", "x", "-5"]:
        refused(["catalogue", "--config", small, "--out", "out.h5", f"--checkpoint-every={every}"],
                f"--checkpoint-every {every!r}")


def bad_lookups():
    # A small valid catalogue to ask wrong questions of, and to damage.
    spec = {"grid": {"td": [75, 100], "b_kg_m2": [150], "isp_s": [1000]}, "bands": {"band_km": [40, 30, 20, 10, 0]},
            "orbits": 5, "trust": {"error_estimate": False, "conditioning": False}}
    spec_path = write_text("tiny.json", json.dumps(spec))
    good = os.path.join(inputs, "good.h5")
    p = subprocess.run([BIN, "catalogue", "--config", spec_path, "--out", good, "--quiet"], capture_output=True, text=True)
    check(p.returncode == 0, f"building the small catalogue: {p.stderr}")
    q = ["lookup", "--catalogue", good]
    for band in ["", "x", "nan", "inf", "-1", "0", "1e400", "0x1"]:
        refused([*q, "--label", "111", f"--band={band}"], f"lookup --band {band!r}")
    refused([*q, "--label", "111", "--band", "0.004", "--band-units", "miles"], "lookup --band-units miles")
    refused([*q, "--label", "999", "--band", "0.004"], "lookup unknown label")
    refused([*q, "--label", "111", "--band", "0.004", "--scan-points", "50"], "lookup --scan-points with a label")
    refused([*q, "--label", "111"], "lookup without --band")
    refused([*q, "--label", "111", "--td", "75", "--bbar", "1", "--pbar", "1", "--band", "0.004"], "two ways")
    refused([*q, "--td", "75", "--band", "0.004"], "td without bbar and pbar")
    refused([*q, "--band", "0.004"], "no configuration")
    for flag in ["--td", "--bbar", "--pbar"]:
        for v in ["", "x", "nan", "-1", "0", "1e400"]:
            args = {"--td": "80", "--bbar": "24039.01513", "--pbar": "0.7902309754"}
            args[flag] = v
            refused([*q, "--band", "0.004", *[f"{k}={x}" for k, x in args.items()]], f"lookup {flag}={v!r}")
    refused([*q, "--td", "1000", "--bbar", "24039.01513", "--pbar", "0.7902309754", "--band", "0.004"], "outside the grid")
    refused([*q, "--spacecraft", os.path.join(inputs, "bad1.json"), "--band", "0.004"], "bad spacecraft file")
    refused(["lookup", "--catalogue", os.path.join(inputs, "missing.h5"), "--label", "111", "--band", "0.004"],
            "missing catalogue")
    refused(["lookup", "--catalogue", inputs, "--label", "111", "--band", "0.004"], "catalogue is a directory")

    def damaged(what, change=None, raw=None):
        counter[0] += 1
        path = os.path.join(inputs, f"damaged{counter[0]}.h5")
        if raw is not None:
            with open(path, "wb") as f:
                f.write(raw)
        else:
            shutil.copy(good, path)
            with h5py.File(path, "r+") as h:
                change(h)
        # A raw damage can be anywhere: ask off the grid, between 111 and 211, which reads both.
        ask = ["--td", "87.5", "--bbar", "24039.01513", "--pbar", "0.7902309754"] if raw is not None else ["--label", "111"]
        refused(["lookup", "--catalogue", path, *ask, "--band", "0.004"], f"catalogue: {what}")

    fields = ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "thrust_time", "err_est", "status"]
    coords = ["td", "bbar", "pbar", "band", "dr", "eth"]
    for name in fields + coords + ["run_config"]:
        damaged(f"no {name}", lambda h, n=name: h.__delitem__(n))

        def as_strings(h, n=name):
            shape = h[n].shape
            del h[n]
            h.create_dataset(n, data=np.full(shape, "x", dtype=object), dtype=h5py.string_dtype())
        if name in ("actband", "status", "td", "dr"):
            damaged(f"string {name}", as_strings)

        def wrong_shape(h, n=name):
            data = h[n][()]
            del h[n]
            h[n] = np.concatenate([data.ravel(), data.ravel()[:1]])
        if name != "run_config":
            damaged(f"{name} of the wrong shape", wrong_shape)
        if name in fields and h5py.File(good)[name].ndim == 4:
            def transposed(h, n=name):
                data = h[n][()]
                del h[n]
                h[n] = data.T
            damaged(f"{name} transposed", transposed)
            def scalar(h, n=name):
                del h[n]
                h[n] = 1.0
            damaged(f"{name} scalar", scalar)
    for i, name in enumerate(["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "thrust_time"]):
        for bad_value in [[np.nan, np.inf, -np.inf][i % 3]]:
            def non_finite(h, n=name, x=bad_value):
                d = h[n][()].astype(float)
                d[0, 0, 0, 1] = x
                del h[n]
                h[n] = d
            damaged(f"{name} = {bad_value} at an ok point", non_finite)
    for s in [4, -1, 49, 2**31 - 1]:
        def bad_status(h, s=s):
            d = h["status"][()]
            d[0, 0, 0, 2] = s
            h["status"][...] = d
        damaged(f"status {s}", bad_status)

    def float_status(h):
        d = h["status"][()].astype(float)
        del h["status"]
        h["status"] = d
    damaged("status stored as floats", float_status)
    damaged("status without flag_meanings", lambda h: h["status"].attrs.__delitem__("flag_meanings"))
    damaged("status flag_meanings cut short", lambda h: h["status"].attrs.__setitem__("flag_meanings", "ok"))
    for name in ["burns", "slides"]:
        def float_count(h, n=name):
            d = h[n][()].astype(float)
            del h[n]
            h[n] = d
        damaged(f"{name} stored as floats", float_count)
    for name in coords:
        def zeroed(h, n=name):
            h[n][...] = np.zeros(h[n].shape)
        damaged(f"{name} zeroed", zeroed)
    # A lookup reads only the configuration it answers: damage in another one (211) does not stop
    # it, and a lookup of that one is refused.
    other = os.path.join(inputs, "damaged-211.h5")
    shutil.copy(good, other)
    with h5py.File(other, "r+") as h:
        d = h["status"][()]
        d[1, 0, 0, 2] = 49
        h["status"][...] = d
    p = subprocess.run([BIN, "lookup", "--catalogue", other, "--label", "111", "--band", "0.004"], capture_output=True,
                       text=True)
    check(p.returncode == 0, f"a lookup of 111 does not read the damaged 211: {p.stderr}")
    refused(["lookup", "--catalogue", other, "--label", "211", "--band", "0.004"], "catalogue: status 49 in 211")
    cfg = json.loads(h5py.File(good)["run_config"][()])
    config_variants = {
        "number": 5, "not JSON": "{grid", "trailing text": json.dumps(cfg) + "x",
        "duplicate key": '{"orbits": 5, ' + json.dumps(cfg)[1:], "array": "[1]", "empty": "",
        "overflow": json.dumps(cfg).replace('"orbits": 5.0', '"orbits": 1e400'),
        "wrong schema": json.dumps({"td": 75}), "other grid": json.dumps({**cfg, "grid": {**cfg["grid"], "td": [75]}}),
        "other bands": json.dumps({**cfg, "bands": {"band_km": [40, 30]}}),
        "bad value": json.dumps({**cfg, "orbits": -5}),
        "a list of strings": [json.dumps(cfg)] * 2,
    }
    for what, value in config_variants.items():
        def set_config(h, v=value):
            del h["run_config"]
            h["run_config"] = v
        damaged(f"run_config {what}", set_config)

    def old_layout(h):  # as orbmaint wrote catalogues before the grid dimensions
        h.attrs["config_json"] = json.dumps(cfg)
        del h["run_config"]
    damaged("the old layout (config_json, dimensions config and band)", old_layout)
    raw = open(good, "rb").read()
    damaged("empty file", raw=b"")
    damaged("a text file", raw=b"not an HDF5 file\n")
    damaged("a JSON file", raw=json.dumps(spec).encode())
    damaged("only the superblock", raw=raw[:512])
    for frac in [0.25, 0.5, 0.75, 0.9, 0.99]:
        damaged(f"truncated to {frac}", raw=raw[:int(len(raw) * frac)])
    for n in [64, 1024, 4096, len(raw) // 2]:
        damaged(f"last {n} bytes zeroed", raw=raw[:-n] + b"\0" * n)
    damaged("first 8 bytes zeroed", raw=b"\0" * 8 + raw[8:])
    damaged("all zeros", raw=b"\0" * len(raw))


def deep_nesting():
    for n in [1000, 100000]:
        refused_text('{"name": ' + "[" * n + "]" * n + "}", simulate_with, f"nesting {n} deep")


mutate_run_files()
bad_flags()
bad_lookups()
deep_nesting()
run_all()
print("bad inputs per command:", counts, "total", sum(counts.values()))
check(sum(counts.values()) >= 400, f"several hundred bad inputs ran: {sum(counts.values())}")
shutil.rmtree(tmp)
finish()
