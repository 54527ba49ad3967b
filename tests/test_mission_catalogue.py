#!/usr/bin/python3
"""tests/test_mission_catalogue.py: the catalogue with a `horizons` list (a mission catalogue).

Checks the layout through xarray (a `horizon` dimension with its coordinate in orbits), that every
horizon's values are those of `orbmaint simulate --horizons` for the same point to the last bit and
agree with a separate simulate run of that length to 1e-8, that a horizon after the propellant ran
out carries propellant_exhausted, that horizons do not change the trajectory (the last horizon
equals a catalogue without mission keys, which has no horizon dimension), 1 vs 2 threads,
kill -9 + --resume, Catalogue loading through lookup, and bad values of the new keys.

Usage: test_mission_catalogue.py ORBMAINT_BINARY SOURCE_DIR
"""
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import xarray as xr

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
from h5compare import datasets, same_datasets  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
MISSION = os.path.join(SRC, "tests", "data", "mission-catalogue.json")
tmp = tempfile.mkdtemp()


def run(*args, **kw):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=600, **kw)


def write_json(name, obj):
    path = os.path.join(tmp, name)
    json.dump(obj, open(path, "w"))
    return path


cfg = json.load(open(MISSION))
horizons = cfg["horizons"]

# --- layout --------------------------------------------------------------------------------------
out = os.path.join(tmp, "mission.h5")
p = run("catalogue", "--config", MISSION, "--out", out, "--threads", "1", "--quiet")
check(p.returncode == 0, f"mission catalogue exit {p.returncode}: {p.stderr}")
ds = xr.open_dataset(out, engine="h5netcdf")
check(dict(ds.sizes) == {"td": 2, "bbar": 1, "pbar": 2, "band": 3, "horizon": 3}, f"dims {dict(ds.sizes)}")
check(list(ds["horizon"].values) == horizons and ds["horizon"].attrs.get("units") == "1"
      and "in orbits" in ds["horizon"].attrs.get("long_name", ""), "coordinate horizon holds the horizons, in orbits")
for name in ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "err_est", "status"]:
    check(ds[name].dims == ("td", "bbar", "pbar", "band", "horizon"), f"{name} along the grid, band, horizon")
for name in ["thrust_time", "settle_orbit", "settled_actband", "fuel_per_orbit", "exhausted_orbit"]:
    check(name in ds and ds[name].dims == ("td", "bbar", "pbar", "band"), f"{name} per point")
for name in ["err_est", "settle_orbit", "settled_actband", "fuel_per_orbit", "exhausted_orbit"]:
    check(ds[name].encoding.get("_FillValue") is not None and np.isnan(ds[name].encoding["_FillValue"]),
          f"{name} has _FillValue NaN")
check(ds["actband"].sel(td=75, horizon=horizons[0]).dims == ("bbar", "pbar", "band"), "actband.sel(td=75, horizon)")
# The rest indexes configurations in label order: the grid flattened, as the labels run.
ds = ds.stack(config=("td", "bbar", "pbar")).transpose("config", ...)
check(ds.attrs["orbits"] == horizons[-1], "orbits defaults to the last horizon")
check(ds.attrs["dry_mass"] == cfg["dry_mass"] and ds.attrs["settle_window"] == cfg["settle_window"],
      "root attributes dry_mass and settle_window")
check("propellant_exhausted" in ds["status"].attrs["flag_meanings"], "status names propellant_exhausted")
status = ds["status"].values
exhausted = ds["exhausted_orbit"].values

# --- each point against simulate --------------------------------------------------------------------
def simulate(c, b, *extra):
    args = ["simulate", "--td", repr(float(ds.td[c])), "--bbar", repr(float(ds.bbar[c])),
            "--pbar", repr(float(ds.pbar[c])), "--dr", repr(float(ds.dr[b])), "--eth", repr(float(ds.eth[b])),
            "--alpha-deg", repr(cfg["alpha_deg"]), "--beta-bar", repr(cfg["beta_bar"]), "--tol", repr(cfg["tol"]),
            "--dry-mass", repr(cfg["dry_mass"]), "--json", *extra]
    q = run(*args)
    check(q.returncode == 0, f"simulate {args}: {q.stderr}")
    return json.loads(q.stdout)


names = {0: "ok", 1: "ill_conditioned", 2: "budget_exhausted", 3: "decayed", 4: "propellant_exhausted"}
saw_exhausted_horizon = False
for c in range(4):
    for b in range(3):
        at = f"config {c} band {b}"
        s = simulate(c, b, "--orbits", repr(float(horizons[-1])), "--settle-window", repr(cfg["settle_window"]),
                     "--horizons", ",".join(repr(float(h)) for h in horizons))
        for h, hs in enumerate(s["horizons"]):
            for key in ["actband", "r_min", "r_max", "fuel", "burns", "slides"]:
                check(float(ds[key][c, b, h]) == hs[key], f"{at} horizon {hs['orbits']}: {key} is simulate's to the bit")
            if names[int(status[c, b, h])] != "ill_conditioned":
                check(names[int(status[c, b, h])] == hs["status"], f"{at} horizon {hs['orbits']}: status {hs['status']}")
            saw_exhausted_horizon = saw_exhausted_horizon or hs["status"] == "propellant_exhausted"
            # The run over [0, h] on its own: the same trajectory up to h, to the integrator's accuracy.
            alone = simulate(c, b, "--orbits", repr(float(hs["orbits"])))
            rel = abs(alone["actband"] - hs["actband"]) / abs(alone["actband"])
            check(rel <= 1e-8, f"{at} horizon {hs['orbits']}: ACTBAND {hs['actband']} vs a run of that length "
                               f"{alone['actband']} (relative {rel:.1e})")
        for key in ["settle_orbit", "settled_actband", "fuel_per_orbit", "exhausted_orbit"]:
            want = s[key]
            got = float(ds[key][c, b])
            check((want is None and math.isnan(got)) or got == want, f"{at}: {key} {got} vs simulate {want}")
        if s["status"] == "propellant_exhausted":
            later = [h for h, v in enumerate(horizons) if v >= s["exhausted_orbit"]]
            check(all(int(status[c, b, h]) == 4 for h in later),
                  f"{at}: every horizon after the propellant ran out (orbit {s['exhausted_orbit']}) says so")
check(saw_exhausted_horizon, "the test file has horizons after propellant exhaustion")

# --- horizons leave the trajectory alone; without mission keys the layout is as before ------------
plain_cfg = {k: v for k, v in cfg.items() if k not in ("horizons", "settle_window", "dry_mass")}
plain_cfg["orbits"] = float(horizons[-1])
plain = os.path.join(tmp, "plain.h5")
p = run("catalogue", "--config", write_json("plain.json", plain_cfg), "--out", plain, "--quiet")
check(p.returncode == 0, f"plain catalogue: {p.stderr}")
only_h = os.path.join(tmp, "horizons-only.h5")
p = run("catalogue", "--config", write_json("horizons-only.json", {**plain_cfg, "horizons": horizons}), "--out", only_h,
        "--quiet")
check(p.returncode == 0, f"horizons-only catalogue: {p.stderr}")
dp, dh = datasets(plain), datasets(only_h)
check(dp["actband"].shape == (2, 1, 2, 3) and "horizon" not in dp and "settle_orbit" not in dp,
      "without horizons: [td, bbar, pbar, band] and no mission datasets")
with h5py.File(plain, "r") as f:
    check(f["status"].attrs["flag_meanings"] == b"ok ill_conditioned budget_exhausted decayed"
          or f["status"].attrs["flag_meanings"] == "ok ill_conditioned budget_exhausted decayed",
          "without horizons the status keeps its four flags")
    check("horizons" not in json.loads(f["run_config"][()]), "run_config without mission keys")
for key in ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "err_est", "status"]:
    check(np.array_equal(dh[key][..., -1], dp[key], equal_nan=True), f"last horizon's {key} equals the plain run's")
check(np.array_equal(dh["thrust_time"], dp["thrust_time"]), "thrust_time equals the plain run's")

# --- threads, lookup ------------------------------------------------------------------------------
out2 = os.path.join(tmp, "mission2.h5")
p = run("catalogue", "--config", MISSION, "--out", out2, "--threads", "2", "--quiet")
check(p.returncode == 0 and same_datasets(out, out2), "1 and 2 threads give identical mission files")
p = run("lookup", "--catalogue", out, "--label", "212", "--band", "0.005")
check(p.returncode == 0 and "configuration 212" in p.stdout, f"lookup reads a mission catalogue: {p.stderr}")
# lookup --horizon: the band asked for is between the grid values of band 1 and 2 of configuration 212 at
# that horizon, so every horizon has a solution there, from that horizon's ACTBAND.
for h, orbits in enumerate(horizons):
    row = ds["actband"].values[3, :, h]
    want = 0.5 * (row[1] + row[2])
    q = run("lookup", "--catalogue", out, "--label", "212", "--band", repr(float(want)), "--horizon", str(orbits),
            "--json")
    check(q.returncode == 0, f"lookup --horizon {orbits}: {q.stderr}")
    if q.returncode == 0:
        sols = json.loads(q.stdout)["solutions"]
        lo, hi = sorted([float(ds.dr[1]), float(ds.dr[2])])
        check(any(lo <= s_["dr"] <= hi for s_ in sols), f"lookup --horizon {orbits} answers from that horizon: {sols}")
q = run("lookup", "--catalogue", out, "--label", "212", "--band", "0.005", "--horizon", "70")
check(q.returncode == 2 and q.stderr == "orbmaint: --horizon: must be one of the catalogue's horizons (50, 100, 200 orbits)\n",
      f"lookup --horizon not in the catalogue: {q.stderr!r}")
for bad_h in ["-1", "0", "abc"]:
    q = run("lookup", "--catalogue", out, "--label", "212", "--band", "0.005", "--horizon", bad_h)
    check(q.returncode == 2 and q.stderr.count("\n") == 1 and "horizon" in q.stderr and not q.stdout,
          f"lookup --horizon {bad_h}: exit 2 with one line: {q.returncode} {q.stderr!r}")
q = run("lookup", "--catalogue", plain, "--label", "212", "--band", "0.005", "--horizon", "200")
check(q.returncode == 0, f"lookup --horizon equal to orbits on a catalogue without horizons: {q.stderr}")

# --- kill -9, then --resume: identical ---------------------------------------------------------------
big_cfg = {**cfg, "grid": {"td": [50, 75, 100, 250], "b_kg_m2": [150, 300], "isp_s": [100, 500, 1000]},
           "bands": {"band_km": [40, 30, 22.5, 15, 10]}}
big = write_json("big.json", big_cfg)
ref = os.path.join(tmp, "ref.h5")
p = run("catalogue", "--config", big, "--out", ref, "--quiet")
check(p.returncode == 0, f"reference run: {p.stderr}")
record = 8 * (10 * (1 + len(horizons)) + 4 + 2)  # index, the values, checksum


def kill_after(out, records):
    """Runs the big catalogue into `out` and kills it (SIGKILL) once its checkpoint holds `records` records."""
    proc = subprocess.Popen([BIN, "catalogue", "--config", big, "--out", out, "--quiet", "--threads", "1",
                             "--checkpoint-every", "2"])
    deadline = time.time() + 60
    while time.time() < deadline and (not os.path.exists(out + ".checkpoint")
                                      or os.path.getsize(out + ".checkpoint") < 40 + records * record):
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()


killed = os.path.join(tmp, "killed.h5")
kill_after(killed, 4)
check(not os.path.exists(killed) and os.path.exists(killed + ".checkpoint"), "kill -9 left only the checkpoint")
p = run("catalogue", "--config", big, "--out", killed, "--resume", "--quiet")
check(p.returncode == 0, f"resume exit {p.returncode}: {p.stderr}")
check(same_datasets(ref, killed), "kill -9 + --resume gives the identical mission file")

# A checkpoint of other horizons (another record width and resolved run file) is refused.
other = os.path.join(tmp, "other.h5")
kill_after(other, 2)
check(os.path.exists(other + ".checkpoint") and not os.path.exists(other), "second kill -9 left a checkpoint")
p = run("catalogue", "--config", write_json("big-other.json", {**big_cfg, "horizons": [50, 200]}), "--out", other,
        "--resume", "--quiet")
check(p.returncode == 2 and "different configuration" in p.stderr and p.stderr.count("\n") == 1,
      f"a checkpoint of other horizons is refused: {p.stderr!r}")

# --- bad values of the new keys --------------------------------------------------------------------------
def bad(obj, expected):
    path = write_json("bad.json", obj)
    dest = os.path.join(tmp, "bad.h5")
    q = run("catalogue", "--config", path, "--out", dest, "--quiet")
    check(q.returncode == 2, f"{expected}: exit {q.returncode} ({q.stderr!r})")
    check(q.stderr == expected + "\n", f"stderr {q.stderr!r}, expected {expected!r}")
    check(not os.path.exists(dest) and not os.path.exists(dest + ".checkpoint"), f"{expected}: nothing written")


above = "must be a number of orbits > 0 and above the one before"
bad({**cfg, "horizons": [100, 50]}, f"orbmaint: config.horizons[1]: {above}")
bad({**cfg, "horizons": [50, 50]}, f"orbmaint: config.horizons[1]: {above}")
bad({**cfg, "horizons": [0, 50]}, f"orbmaint: config.horizons[0]: {above}")
bad({**cfg, "horizons": [-5]}, f"orbmaint: config.horizons[0]: {above}")
bad({**cfg, "horizons": []}, "orbmaint: config.horizons: must be a list of 1 to 1000 increasing numbers of orbits")
bad({**cfg, "horizons": 50}, "orbmaint: config.horizons: must be a list of 1 to 1000 increasing numbers of orbits")
bad({**cfg, "orbits": 100}, "orbmaint: config.horizons: must not go beyond orbits (100)")
bad({**cfg, "dry_mass": -0.1}, "orbmaint: config.dry_mass: must be a finite mass with 0 <= dry_mass < m0 (0 = no dry mass)")
bad({**cfg, "dry_mass": 1.0}, "orbmaint: config.dry_mass: must be a finite mass with 0 <= dry_mass < m0 (0 = no dry mass)")
bad({**cfg, "settle_window": 500}, "orbmaint: config.settle_window: must be a number of orbits in [0, orbits] (0 = no settle detection)")
bad({**cfg, "settle_window": -1}, "orbmaint: config.settle_window: must be a number of orbits in [0, orbits] (0 = no settle detection)")
bad({**cfg, "horizons": list(range(1, 1001)), "grid": {"td": {"start": 1, "stop": 1000, "step": 1},
                                                    "b_kg_m2": {"start": 100, "stop": 1000, "step": 100},
                                                    "isp_s": {"start": 100, "stop": 1000, "step": 100}},
     "bands": {"band_km": {"start": 50, "stop": 0, "step": 0.25}}},
    "orbmaint: config.horizons: gives 20100000 points x 1000 horizons: at most 1e10 points x (1 + horizons) in one catalogue")
bad({**cfg, "law": "legacy"}, "orbmaint: config.law: must be sliding for horizons, settle_window, until_settled or dry_mass")

finish()
