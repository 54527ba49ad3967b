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
# The document's qualitative claims (docs/geo-study.md section 7): the targeted split goes to 0 % when the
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
check(ds.final_longitude.attrs["units"] == "degrees_east" and ds.final_drift.attrs["units"] == "degree/day", "units (UDUNITS spellings)")
# The dimensions carry no index variables (an index would let sel(separation=10) pick the 11th
# separation silently); selecting by value goes through the coordinates, as the README shows. The
# ranges of short decimals hold the decimals themselves, so 0.57 and 12.25 select exactly.
check("separation" not in ds.variables and "split" not in ds.variables and "start" not in ds.variables,
      "no index variables for start, separation, split")
by_value = ds.swap_dims(start="start_h", separation="separation_h", split="ratio")
check(by_value.final_ecc.sel(separation_h=12.25, ratio=0.57).dims == ("start_h",)
      and float(by_value.final_ecc.sel(separation_h=12.25, ratio=0.57, start_h=by_value.start_h[3]))
      == float(ds.final_ecc[3, 13, 57]), "sel by separation_h and ratio after swap_dims")
# The histories say which case they are of: the first start at the nominal separation, the split
# the selections chose there.
nominal = list(ds.separation_h.values).index(12.0)
for tag in ("best", "target"):
    t = ds[f"history_{tag}_t_h"]
    check(t.attrs["case_start_utc"] == str(ds.start_utc.values[0]) and t.attrs["case_separation_h"] == 12.0
          and t.attrs["case_ratio"] == float(ds[f"{tag}_ratio"].values[0, nominal]), f"history_{tag}: its case")
p = subprocess.run(["ncdump", "-h", out1], capture_output=True, text=True)
check(p.returncode == 0 and "double final_ecc(start, separation, split) ;" in p.stdout
      and "int separation(separation)" not in p.stdout, f"ncdump -h reads the GEO file: {p.returncode} {p.stderr}")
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

# Time models. The default is the document's chain, and the file and the summary say so.
def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


with h5py.File(out1) as h:
    check(text(h.attrs["time_model"]) == "document" and text(h.attrs["frame"]) == "tod" and "dut1_s" not in h.attrs,
          "document time model recorded")

check(summary["time_model"] == "document" and summary["frame"] == "tod", "summary names the time model")

# erfa: the final states are the same, only the inertial-to-Earth-fixed rotation changes. Expected
# longitude shifts computed here with python3-erfa, and the document's chain written out again.
import erfa  # noqa: E402

DUT1 = -0.5051893  # UT1 - UTC on 2012-03-29 0h UTC (IERS Bulletin B 291)
small = json.load(open(run_a))
small["separation_h"] = [11.0, 12.0]
small["ratio"] = {"start": 0.45, "stop": 0.55, "step": 0.05}
lon = {}
for model, frame in (("document", "tod"), ("erfa", "tod"), ("erfa", "gcrs")):
    c = dict(small)
    if model == "erfa":
        c.update(time_model=model, frame=frame, dut1_s=DUT1)
    path = os.path.join(tmp, f"{model}-{frame}.json")
    json.dump(c, open(path, "w"))
    h5 = os.path.join(tmp, f"{model}-{frame}.h5")
    p = run("geo", "--config", path, "--out", h5, "--json")
    check(p.returncode == 0, f"{model}/{frame}: {p.stderr}")
    js = json.loads(p.stdout)
    with h5py.File(h5) as h:
        lon[frame if model == "erfa" else model] = h["final_longitude"][()]
        start_h, sep_h, after_h = h["start_h"][()], h["separation_h"][()], json.loads(h.attrs["config_json"])["propagate_after_h"]
        check(text(h.attrs["time_model"]) == model and text(h.attrs["frame"]) == frame, f"{model}/{frame} in the attributes")
        if model == "erfa":
            check(h.attrs["dut1_s"] == DUT1 and js["dut1_s"] == DUT1, "dut1_s recorded")
    check(js["time_model"] == model and js["frame"] == frame, f"{model}/{frame} in the summary")


def doc_jd(y, mo, d, hh, mi, s):
    return (367 * y - (7 * (y + (mo + 9) // 12)) // 4 + (275 * mo) // 9 + d + 1721013.5
            + ((s / 60 + mi) / 60 + hh) / 24)


def doc_eqeq_arcsec(jd):
    t = (jd - 2451545.0) / 36525.0
    L, Lp, Om = (np.radians(280.4665 + 36000.7698 * t), np.radians(218.3165 + 481267.8813 * t),
                 np.radians(125.04452 - 1934.136261 * t))
    dpsi = -17.20 * np.sin(Om) - 1.32 * np.sin(2 * L) - 0.23 * np.sin(2 * Lp) + 0.21 * np.sin(2 * Om)
    deps = 9.20 * np.cos(Om) + 0.57 * np.cos(2 * L) + 0.10 * np.cos(2 * Lp) - 0.09 * np.cos(2 * Om)
    eps = 23 + 26 / 60 + 21.448 / 3600 + (-46.815 * t - 0.00059 * t * t + 0.001813 * t ** 3) / 3600 + deps / 3600
    return dpsi * np.cos(np.radians(eps))


jd0 = doc_jd(2012, 3, 28, 12, 13, 31.0)
worst_tod = worst_gcrs = 0.0
for i, t1 in enumerate(start_h):
    for j, sep in enumerate(sep_h):
        jd = jd0 + (t1 + sep + after_h) / 24.0
        utc2 = jd - 2400000.5
        tt2 = utc2 + (erfa.dat(2012, 3, 30, 0.0) + 32.184) / 86400
        ut12 = utc2 + DUT1 / 86400
        gast_erfa = erfa.gst06a(2400000.5, ut12, 2400000.5, tt2)
        t = (jd - 2451545) / 36525
        gmst_s = 67310.54841 + (876600 * 3600 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t ** 3
        gast_doc = np.radians((gmst_s / 240 + doc_eqeq_arcsec(jd) / 3600) % 360)
        # tod: the same inertial vector turned by another sidereal angle.
        d = (lon["document"][i, j] - lon["tod"][i, j]) * 3600 - np.degrees(erfa.anpm(gast_erfa - gast_doc)) * 3600
        worst_tod = max(worst_tod, float(np.max(np.abs(d))))
        # gcrs: the equatorial direction of the tod reading, moved by ERFA's bias-precession-nutation
        # matrix (the satellite is 0.11 deg from the equator: a 1e-4 deg effect at most).
        for k in range(lon["tod"].shape[2]):
            ra = np.radians(lon["tod"][i, j, k]) + gast_erfa
            u = erfa.pnm06a(2400000.5, tt2) @ np.array([np.cos(ra), np.sin(ra), 0.0])
            expect = np.degrees(np.arctan2(u[1], u[0]) - gast_erfa)
            worst_gcrs = max(worst_gcrs, abs((lon["gcrs"][i, j, k] - expect + 180) % 360 - 180))
check(worst_tod < 1e-3, f"erfa/tod longitudes = document's minus ERFA's GAST change: worst {worst_tod:.2g} arcsec")
check(worst_gcrs < 1e-3, f"erfa/gcrs longitudes follow ERFA's precession-nutation: worst {worst_gcrs:.2g} deg")
shift = float(np.mean(lon["gcrs"] - lon["tod"]))
check(0.16 < shift < 0.17, f"reading the elements in the GCRS moves Run A's longitudes by {shift:.4f} deg")

# Whole hours make whole steps, wherever the range starts (a Julian-date difference is not exact).
cfg = json.load(open(run_a))
cfg.update(separation_h=12.0, ratio=0.5)
refused = []
for start in range(0, 23):
    for length in (1, 2, 5):
        if start + length > 23:
            continue
        cfg["first_burn"] = {"start": f"2012-03-29T{start:02d}:00:00", "stop": f"2012-03-29T{start + length:02d}:00:00",
                             "step_h": 1}
        path = os.path.join(tmp, "hours.json")
        json.dump(cfg, open(path, "w"))
        p = run("geo", "--config", path, "--out", os.path.join(tmp, "hours.h5"), "--force")
        if p.returncode != 0:
            refused.append((start, length, p.stderr.strip()))
check(not refused, f"hourly first-burn ranges are accepted: {refused[:3]}")
# The burns of Run A are whole hours after an epoch of whole seconds: exact (Python's datetime is the
# independent count), also with a fraction of a second in the epoch.
import datetime
for epoch, frac in (("2012-03-28T12:13:31", 0.0), ("2012-03-28T12:13:31.0004", 0.0004)):
    cfg = json.load(open(run_a))
    cfg.update(epoch=epoch, separation_h=12.0, ratio=0.5)
    path = os.path.join(tmp, "exact.json")
    json.dump(cfg, open(path, "w"))
    p = run("geo", "--config", path, "--out", os.path.join(tmp, "exact.h5"), "--force")
    e = datetime.datetime(2012, 3, 28, 12, 13, 31)
    want = np.array([(datetime.datetime(2012, 3, 29, h) - e).total_seconds() - frac for h in range(24)])
    with h5py.File(os.path.join(tmp, "exact.h5")) as f:
        got = f["start_h"][()] * 3600.0
    check(p.returncode == 0 and np.max(np.abs(got - want)) < 1e-6, f"burn times after {epoch}: {np.max(np.abs(got - want))} s")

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


bad(lambda c: c["first_burn"].update(start="2012-03-29T13:00:00", stop="2012-03-29T14:00:00", step_h=0.7),
    "orbmaint: config.first_burn.step_h: must divide stop - start into whole steps")
bad(lambda c: c["elements"].__setitem__("e", 1.0), "orbmaint: config.elements.e: must be in [0, 1) (elliptic orbit)")
bad(lambda c: c["elements"].__setitem__("i_deg", 500.0), "orbmaint: config.elements.i_deg: must be in [0, 180] degrees")
# A first burn with a fraction of a second: computed with it, and written back with it, so the
# stored run file reproduces the study.
c = json.load(open(run_a))
c.update(first_burn="2012-03-29T00:00:00.25", separation_h=12.0, ratio=0.5)
json.dump(c, open(os.path.join(tmp, "frac.json"), "w"))
p = run("geo", "--config", os.path.join(tmp, "frac.json"), "--out", os.path.join(tmp, "frac.h5"), "--json")
d = json.loads(p.stdout) if p.returncode == 0 else {}
check(d.get("inputs", {}).get("first_burn") == ["2012-03-29T00:00:00.25"] and
      d["starts"][0]["first_burn_utc"] == "2012-03-29T00:00:00.25", f"a first burn's fraction of a second is kept: {p.stderr}")
# A sweep too long for the file's config_json attribute (64 KiB): refused before any work, not an
# HDF5 failure at the end.
c = json.load(open(run_a))
c.update(ratio={"start": 0.0, "stop": 1.0, "step": 1e-5}, first_burn="2012-03-29T12:00:00", separation_h=12.0)
json.dump(c, open(os.path.join(tmp, "long-sweep.json"), "w"))
p = run("geo", "--config", os.path.join(tmp, "long-sweep.json"), "--out", os.path.join(tmp, "long-sweep.h5"))
check(p.returncode == 2 and p.stderr.startswith("orbmaint: config.ratio: the resolved run file lists 100003 sweep values (")
      and p.stderr.endswith("bytes): at most 60000 bytes fit the file's config_json attribute; use fewer values\n")
      and not os.path.exists(os.path.join(tmp, "long-sweep.h5")), f"a sweep too long for the file: {p.stderr!r}")
c.update(ratio=0.5, separation_h={"start": 1.0, "stop": 10000.0, "step": 0.25})
json.dump(c, open(os.path.join(tmp, "long-sweep.json"), "w"))
p = run("geo", "--config", os.path.join(tmp, "long-sweep.json"), "--out", os.path.join(tmp, "long-sweep.h5"))
check(p.returncode == 2 and p.stderr.startswith("orbmaint: config.separation_h: the resolved run file lists"),
      f"the longest sweep is named: {p.stderr!r}")
bad(lambda c: c.__setitem__("separation_h", [12, 9, 12]), "orbmaint: config.separation_h[2]: repeats separation_h[0] (12): give each value once")
bad(lambda c: c.__setitem__("nominal_separation_h", 11.1),
    "orbmaint: config.nominal_separation_h: must be one of separation_h (9, 9.25, 9.5, 9.75, 10, 10.25, 10.5, 10.75, ...)")
bad(lambda c: c["elements"].__setitem__("a_km", -42086.0), "orbmaint: config.elements.a_km: must be > 0")
bad(lambda c: c.__setitem__("first_burn", "2012-03-28T00:00:00"),
    "orbmaint: config.first_burn: is before the epoch: the epoch must not be after the burn")
bad(lambda c: c.__setitem__("ratio", {"start": 0.0, "stop": 1.5, "step": 0.5}),
    "orbmaint: config.ratio: must lie within 0..1 (share of the delta-V in burn 1)")
bad(lambda c: c["elements"].pop("i_deg"), "orbmaint: config.elements.i_deg: give exactly one of i_deg and i_rad")
bad(lambda c: c.__setitem__("epoch", "yesterday"), "orbmaint: config.epoch: 'yesterday' is not a date-time YYYY-MM-DDTHH:MM:SS")
bad(lambda c: c.__setitem__("propagatr", "rk4"), "orbmaint: config.propagatr: unknown key (allowed: decoding, description, "
    "dut1_s, dv_reference, elements, epoch, first_burn, frame, history_step_s, name, nominal_separation_h, propagate_after_h, "
    "propagator, ratio, rk4_step_s, separation_h, target_longitude_deg, time_model)")
bad(lambda c: c.__setitem__("time_model", "iers"), "orbmaint: config.time_model: must be document or erfa")
bad(lambda c: c.update(time_model="erfa", frame="j2000", dut1_s=0.0), "orbmaint: config.frame: must be tod or gcrs")
bad(lambda c: c.__setitem__("frame", "gcrs"),
    "orbmaint: config.frame: gcrs needs time_model erfa (the document's chain is true-of-date)")
bad(lambda c: c.__setitem__("dut1_s", 0.3),
    "orbmaint: config.dut1_s: only with time_model erfa (the document's chain takes UT1 = UTC)")
bad(lambda c: c.__setitem__("time_model", "erfa"),
    "orbmaint: config.dut1_s: is required with time_model erfa (UT1 - UTC in seconds, |dut1_s| <= 0.9)")
for value in (0.95, -1.2, "0.5", None):
    bad(lambda c: c.update(time_model="erfa", dut1_s=value),
        "orbmaint: config.dut1_s: must be a finite number of seconds with |dut1_s| <= 0.9 (UT1 - UTC)")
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
check(pngs == [f"geo{n:02d}.png" for n in range(1, 13)], f"every figure the README lists (geo01-geo12): {pngs}")
for f in pngs:
    with open(os.path.join(figdir, f), "rb") as fh:
        head = fh.read(24)
    width, height = struct.unpack(">II", head[16:24])
    check(head[:8] == b"\x89PNG\r\n\x1a\n" and width >= 1200, f"{f} is a PNG at least 1200 px wide ({width}x{height})")
    line = index.split(f"({f})")[1].split("\n")[0]
    check(f"Document Figure {int(f[3:5])}." in line and "Reader should see:" in line, f"{f}: index names its figure and numbers")
with h5py.File(out1) as h:
    g1 = json.load(open(os.path.join(figdir, "geo01.json")))
    check(g1["y"] == h["final_ecc"][0, 12, :].tolist(), "geo01 plots final_ecc of start 0 at 12 h")
    g11 = json.load(open(os.path.join(figdir, "geo11.json")))
    check(g11["@ nominal"] == (100 * h["target_ratio"][:, 12]).tolist(), "geo11 plots the targeted split at 12 h")

finish()
