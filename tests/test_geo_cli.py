#!/usr/bin/python3
"""tests/test_geo_cli.py: orbmaint geo and scripts/geo_figures.py as a user runs them.

Usage: test_geo_cli.py ORBMAINT_BINARY SOURCE_DIR
"""
import json
import os
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import xarray as xr

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]




def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=300)


tmp = tempfile.mkdtemp()
run_a = os.path.join(SRC, "configs/chouw-2013-run-a.json")
out1 = os.path.join(tmp, "a1.h5")
p = run("geo", "--config", run_a, "--out", out1, "--threads", "1", "--json")
check(p.returncode == 0, f"geo exit {p.returncode}: {p.stderr}")
summary = json.loads(p.stdout)
check(summary["points"] == 24 * 25 * 101, f"points {summary['points']}")
check(abs(summary["initial_drift_deg_day"] - 1.0039) < 1e-4, "Run A drifts 1 deg/day east")
check(len(summary["starts"]) == 24, "one summary row per first-burn time")
# The document's qualitative claims (decoded section 2.6): the targeted split goes to 0 % when the
# burns start too early and to 100 % when they start too late.
ratios = [s["target"]["ratio"] for s in summary["starts"]]
check(ratios[0] == 0.0 and ratios[-1] == 1.0 and all(b >= a for a, b in zip(ratios, ratios[1:])),
      f"targeted split rises from 0 to 100 %: {ratios}")
check(all(0.45 <= s["min_ecc"]["ratio"] <= 0.55 for s in summary["starts"]),
      "untargeted optimum near equal halves 12 h (about half an orbit) apart")

ds = xr.open_dataset(out1, engine="h5netcdf")
check(dict(ds.sizes)["start"] == 24 and dict(ds.sizes)["separation"] == 25 and dict(ds.sizes)["split"] == 101,
      f"dims {dict(ds.sizes)}")
for v in ["final_ecc", "final_drift", "final_longitude", "dv1", "dv2"]:
    check(ds[v].dims == ("start", "separation", "split") and "units" in ds[v].attrs, f"{v} dims/units")
for v in ["best_ratio", "best_ecc", "target_ratio", "target_ecc", "target_longitude"]:
    check(ds[v].dims == ("start", "separation"), f"{v} dims")
check(ds.final_longitude.attrs["units"] == "degrees_east" and ds.final_drift.attrs["units"] == "deg/day", "units")
check(float(ds.final_longitude.max()) <= 180 and float(ds.final_longitude.min()) > -180, "longitude wrapped")
check(np.allclose(ds.dv1 + ds.dv2, ds.dv_total.values[:, None, None], rtol=1e-12), "dv1 + dv2 = total")
check("config_json" in ds.attrs and "decoding" in json.loads(ds.attrs["config_json"]), "resolved config with decoding")
ds.close()

out2 = os.path.join(tmp, "a2.h5")
p = run("geo", "--config", run_a, "--out", out2, "--threads", "2")
with h5py.File(out1) as a, h5py.File(out2) as b:
    same = all(np.array_equal(a[k][()], b[k][()], equal_nan=a[k].dtype.kind == "f") for k in a.keys())
check(p.returncode == 0 and same, "1 and 2 threads give identical datasets")

# The RK4 propagator at 10 s gives the same selections as Kepler on a small grid.
cfg = json.load(open(run_a))
cfg["first_burn"] = "2012-03-29T16:00:00"
cfg["separation_h"] = 12.0
cfg["ratio"] = {"start": 0.4, "stop": 0.6, "step": 0.01}
results = {}
for prop in ("kepler", "rk4"):
    cfg["propagator"] = prop
    path = os.path.join(tmp, f"{prop}.json")
    json.dump(cfg, open(path, "w"))
    p = run("geo", "--config", path, "--out", os.path.join(tmp, f"{prop}.h5"), "--json")
    check(p.returncode == 0, f"{prop}: {p.stderr}")
    results[prop] = json.loads(p.stdout)["starts"][0]
check(results["kepler"]["min_ecc"]["ratio"] == results["rk4"]["min_ecc"]["ratio"], "same min-e split, kepler vs rk4")
check(abs(results["kepler"]["min_ecc"]["ecc"] - results["rk4"]["min_ecc"]["ecc"]) < 1e-9, "same eccentricity")

# Bad input: status 2, one line naming the key, nothing written.
def bad(change, expected):
    c = json.load(open(run_a))
    change(c)
    path = os.path.join(tmp, "bad.json")
    json.dump(c, open(path, "w"))
    out = os.path.join(tmp, "bad.h5")
    p = run("geo", "--config", path, "--out", out)
    check(p.returncode == 2 and p.stderr == expected + "\n", f"{expected!r}: got {p.returncode} {p.stderr!r}")
    check(not os.path.exists(out), f"{expected}: nothing written")


bad(lambda c: c["elements"].__setitem__("e", 1.0), "orbmaint: config.elements.e: must be in [0, 1) (elliptic orbit)")
bad(lambda c: c["elements"].__setitem__("a_km", -42086.0), "orbmaint: config.elements.a_km: must be > 0")
bad(lambda c: c.__setitem__("first_burn", "2012-03-28T00:00:00"),
    "orbmaint: config.first_burn: is before the epoch: the epoch must not be after the burn")
bad(lambda c: c.__setitem__("ratio", {"start": 0.0, "stop": 1.5, "step": 0.5}),
    "orbmaint: config.ratio: must lie within 0..1 (share of the delta-V in burn 1)")
bad(lambda c: c["elements"].pop("i_deg"), "orbmaint: config.elements.i_deg: give exactly one of i_deg and i_rad")
bad(lambda c: c.__setitem__("epoch", "yesterday"), "orbmaint: config.epoch: 'yesterday' is not a date-time YYYY-MM-DDTHH:MM:SS")
bad(lambda c: c.__setitem__("propagatr", "rk4"), "orbmaint: config.propagatr: unknown key (allowed: decoding, description, "
    "dv_reference, elements, epoch, first_burn, history_step_s, name, nominal_separation_h, propagate_after_h, propagator, "
    "ratio, rk4_step_s, separation_h, target_longitude_deg)")
p = run("geo", "--config", run_a, "--out", out1)
check(p.returncode == 2 and "exists: use --force" in p.stderr, f"existing output refused: {p.stderr!r}")

# Figures: valid PNGs, captions naming the document's figures, data equal to the HDF5 file's.
figdir = os.path.join(tmp, "fig")
os.mkdir(figdir)
p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts/geo_figures.py"), "--study", out1, "--out", figdir],
                   capture_output=True, text=True)
check(p.returncode == 0, f"geo_figures: {p.stderr}")
index = open(os.path.join(figdir, "index.md")).read()
pngs = sorted(f for f in os.listdir(figdir) if f.endswith(".png"))
check(pngs == ["geo01.png", "geo02.png", "geo03.png", "geo04.png", "geo05.png", "geo06.png", "geo07.png", "geo11.png",
               "geo12.png"], f"figures {pngs}")
for f in pngs:
    with open(os.path.join(figdir, f), "rb") as fh:
        head = fh.read(24)
    check(head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (800, 450), f"{f} is an 800x450 PNG")
    check(f"({f})" in index and "Document Figure" in index.split(f"({f})")[1].split("\n")[0], f"{f} captioned")
with h5py.File(out1) as h:
    g1 = json.load(open(os.path.join(figdir, "geo01.json")))
    check(g1["y"] == h["final_ecc"][0, 12, :].tolist(), "geo01 plots final_ecc of start 0 at 12 h")
    g11 = json.load(open(os.path.join(figdir, "geo11.json")))
    check(g11["@ nominal"] == (100 * h["target_ratio"][:, 12]).tolist(), "geo11 plots the targeted split at 12 h")

finish()
