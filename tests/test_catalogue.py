#!/usr/bin/python3
"""tests/test_catalogue.py: orbmaint catalogue and lookup as a user runs them.

Checks the HDF5 layout through xarray (h5netcdf) and h5py, bit-identical results for 1 and 2
threads and after kill -9 + --resume, refusal of a foreign checkpoint, bad-input exits, the
multi-valued lookup of configuration 234 (thesis section V.D, Figure 13), and the off-grid lookup
by simulation (its solutions re-run through `simulate`), no-solution answers, marks and units.

Usage: test_catalogue.py ORBMAINT_BINARY SOURCE_DIR
"""
import json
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
from h5compare import same_datasets  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
DATA = os.path.join(SRC, "tests", "data")




def run(*args, **kw):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=600, **kw)


tmp = tempfile.mkdtemp()
small = os.path.join(DATA, "small-catalogue.json")

# --- layout ---------------------------------------------------------------------------------
out1 = os.path.join(tmp, "one.h5")
p = run("catalogue", "--config", small, "--out", out1, "--threads", "1", "--quiet")
check(p.returncode == 0, f"catalogue exit {p.returncode}: {p.stderr}")
check(os.path.exists(out1) and not os.path.exists(out1 + ".checkpoint") and not os.path.exists(out1 + ".tmp"),
      "only the final file remains")
ds = xr.open_dataset(out1, engine="h5netcdf")
check(dict(ds.sizes) == {"td": 2, "bbar": 2, "pbar": 2, "band": 9}, f"dims {dict(ds.sizes)}")
for name in ["td", "bbar", "pbar", "band"]:
    check(name in ds.coords and ds[name].dims == (name,) and name in ds.indexes, f"dimension coordinate {name}")
check("label" in ds.coords and ds.label.dims == ("td", "bbar", "pbar"), "coordinate label along td, bbar, pbar")
for name in ["dr", "eth"]:
    check(name in ds.coords and ds[name].dims == ("band",), f"coordinate {name} along band")
for name in ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "thrust_time", "err_est", "status"]:
    check(name in ds.data_vars and ds[name].dims == ("td", "bbar", "pbar", "band"), f"variable {name} on the grid")
    check("units" in ds[name].attrs and "long_name" in ds[name].attrs, f"{name} has units and long_name")
    check(ds[name].encoding.get("chunksizes") == (1, 1, 1, 9) and not ds[name].encoding.get("zlib")
          and not ds[name].encoding.get("shuffle"), f"{name}: one configuration per chunk, of 9 values: not deflated")
for name in ["burns", "slides", "status"]:
    check(ds[name].dtype == np.int32, f"{name} stored as int32")
check(np.isnan(ds.err_est.encoding.get("_FillValue", 0.0)), "err_est: _FillValue NaN")
check(ds.band.attrs["units"] == "km" and ds.r_min.attrs["units"] == "1" and "in units of r_b" in ds.r_min.long_name,
      "units: km for the band, 1 with the scale in long_name for nondimensional values")
for name in ["Conventions", "title", "history", "source", "alpha_deg", "beta_bar", "orbits", "r_b_km", "law",
             "integrator", "tolerance", "orbmaint_version"]:
    check(name in ds.attrs, f"root attribute {name}")
check(ds.attrs["Conventions"].startswith("CF-"), "CF conventions")
check([x.decode() for x in ds.label.values.reshape(-1)[:3]] == ["111", "112", "121"],
      f"labels {ds.label.values.reshape(-1)[:3]}")
# netCDF-C reads the file too (ncdump, and so NCO, CDO, R and MATLAB): it cannot read fixed-length
# HDF5 strings, so the labels are netCDF characters; the dimensions carry no index variables.
p = subprocess.run(["ncdump", "-v", "label", out1], capture_output=True, text=True)
check(p.returncode == 0 and '"111",' in p.stdout and '"222" ;' in p.stdout and "label_length = 3 ;" in p.stdout,
      f"ncdump -v label: exit {p.returncode}: {p.stderr.strip()} {p.stdout[-200:]!r}")
check("char label(td, bbar, pbar, label_length) ;" in p.stdout, "label is a netCDF char array")
# A run file's name in any script reaches the title as UTF-8 text (attributes tagged ASCII held
# the bytes, which xarray returned as lone surrogates).
named = os.path.join(tmp, "named.json")
with open(named, "w", encoding="utf-8") as f:
    json.dump({"name": "Prüfung — µ", "grid": {"td": [75], "b_kg_m2": [150], "isp_s": [1000]},
               "bands": {"band_km": [40, 20]}, "orbits": 1, "trust": {"error_estimate": False, "conditioning": False}},
              f, ensure_ascii=False)
p = run("catalogue", "--config", named, "--out", os.path.join(tmp, "named.h5"), "--quiet")
check(p.returncode == 0, f"catalogue of a non-ASCII name: {p.stderr}")
with xr.open_dataset(os.path.join(tmp, "named.h5"), engine="h5netcdf") as named_ds:
    check(named_ds.attrs["title"] == "orbmaint LEO band-map catalogue: Prüfung — µ", f"title {named_ds.attrs['title']!r}")
# Table 1 conversions: B 150 kg/m^2 -> 2.403901513e4, Isp 1000 s -> 0.7902309754.
check(abs(float(ds.bbar.values[0]) - 2.403901513e4) < 1e-9 and abs(float(ds.pbar.values[1]) - 0.7902309754) < 1e-15,
      "Table 1 conversions")
check(np.allclose(ds.dr.values, ds.band.values / 2 / 6638.137, rtol=1e-15), "dr = (b/2)/r_b")
check(np.allclose(ds.actband.values, ds.r_max.values - ds.r_min.values, rtol=0, atol=1e-15), "actband = r_max - r_min")
check(bool((ds.status.values[..., -1] == 1).all()), "dr = 0 is flagged ill_conditioned")
check(ds.status.attrs.get("flag_meanings") == "ok ill_conditioned budget_exhausted decayed", "status flag_meanings")
check(json.loads(ds.run_config.values.item())["orbits"] == 20.0, "run_config holds the resolved run file")
# Selection and interpolation by value, as xarray users expect.
one = ds.actband.sel(td=75, bbar=ds.bbar.values[0], pbar=ds.pbar.values[1])
check(one.dims == ("band",) and one.label.values.item() == b"112", f"sel(td, bbar, pbar) gives configuration 112")
check(ds.actband.sel(td=75).dims == ("bbar", "pbar", "band"), "actband.sel(td=75)")
mid = ds.interp(td=87.5).actband
check(mid.dims == ("bbar", "pbar", "band") and np.allclose(
    mid.values[..., :-1], 0.5 * (ds.actband.values[0, ..., :-1] + ds.actband.values[1, ..., :-1])),
      "interp(td=87.5) is halfway between the two T/D planes")
ds.close()
with h5py.File(out1) as f:
    check(f["run_config"].shape == () and "config_json" not in f.attrs, "run_config: a scalar string dataset")
# Chunks of at least 512 values are shuffled and deflated: one configuration of 600 bands.
wide_cfg = os.path.join(tmp, "wide.json")
with open(wide_cfg, "w") as fh:
    json.dump({"grid": {"td": [75], "b_kg_m2": [150], "isp_s": [1000]},
               "bands": {"band_km": {"start": 0.05, "stop": 30, "step": 0.05}}, "orbits": 0.5,
               "trust": {"error_estimate": False, "conditioning": False}}, fh)
wide = os.path.join(tmp, "wide.h5")
p = run("catalogue", "--config", wide_cfg, "--out", wide, "--quiet")
check(p.returncode == 0, f"600-band catalogue exit {p.returncode}: {p.stderr}")
with xr.open_dataset(wide, engine="h5netcdf") as w:
    check(w.sizes["band"] == 600 and w.actband.encoding.get("chunksizes") == (1, 1, 1, 600)
          and w.actband.encoding.get("zlib") and w.actband.encoding.get("shuffle")
          and w.status.encoding.get("zlib"), "600-value chunks: shuffled and deflated")
    check(bool(np.all(w.status.values == 0)) and bool(np.all(w.actband.values > 0)), "600-band catalogue: all ok")

# --- thread count does not change a bit ----------------------------------------------------------
out2 = os.path.join(tmp, "two.h5")
p = run("catalogue", "--config", small, "--out", out2, "--threads", "2", "--quiet")
check(p.returncode == 0 and same_datasets(out1, out2), "1 and 2 threads give identical datasets")
# Every SIMD lane width this CPU has (ORBMAINT_LANES; 1: no lanes) gives the same datasets; a
# width the CPU lacks falls back to its widest.
for lanes in ("1", "2", "4", "8"):
    out_l = os.path.join(tmp, f"lanes{lanes}.h5")
    p = run("catalogue", "--config", small, "--out", out_l, "--threads", "2", "--quiet",
            env={**os.environ, "ORBMAINT_LANES": lanes})
    check(p.returncode == 0 and same_datasets(out1, out_l), f"ORBMAINT_LANES={lanes} gives identical datasets")
out_l = os.path.join(tmp, "lanes3.h5")
p = run("catalogue", "--config", small, "--out", out_l, "--quiet", env={**os.environ, "ORBMAINT_LANES": "3"})
check(p.returncode == 2 and p.stderr.startswith("orbmaint: ORBMAINT_LANES: must be 1, 2, 4 or 8") and
      not os.path.exists(out_l), f"ORBMAINT_LANES=3 is refused: {p.stderr!r}")

# --- kill -9, then --resume: identical -----------------------------------------------------------
big = os.path.join(tmp, "big.json")
cfg = json.load(open(small))
cfg["grid"]["td"] = [50, 75, 100, 250]
cfg["orbits"] = 30.0
json.dump(cfg, open(big, "w"))
# The resume below reads the run file with its name and description edited after the kill: they
# label the file and are no part of the checkpoint's configuration, so it continues, and its
# datasets (the new description's run_config too) are those of an uninterrupted run of that file.
relabelled = os.path.join(tmp, "relabelled.json")
json.dump({**cfg, "name": "renamed after the kill", "description": "edited after the kill"}, open(relabelled, "w"))
ref = os.path.join(tmp, "ref.h5")
p = run("catalogue", "--config", relabelled, "--out", ref, "--quiet")
check(p.returncode == 0, f"reference run: {p.stderr}")
killed = os.path.join(tmp, "killed.h5")
proc = subprocess.Popen([BIN, "catalogue", "--config", big, "--out", killed, "--quiet", "--threads", "1",
                         "--checkpoint-every", "4"])
deadline = time.time() + 60
while time.time() < deadline and (not os.path.exists(killed + ".checkpoint")
                                  or os.path.getsize(killed + ".checkpoint") < 32 + 5 * 88):
    time.sleep(0.02)
proc.send_signal(signal.SIGKILL)
proc.wait()
check(not os.path.exists(killed), "no destination file after kill -9")
check(os.path.exists(killed + ".checkpoint"), "checkpoint left after kill -9")
p = run("catalogue", "--config", big, "--out", killed, "--quiet")
check(p.returncode == 2 and "--resume" in p.stderr, f"existing checkpoint without --resume refused: {p.stderr!r}")
p = run("catalogue", "--config", small, "--out", killed, "--resume", "--quiet")
check(p.returncode == 2 and p.stderr.startswith("orbmaint: --resume: checkpoint") and "different configuration" in p.stderr,
      f"foreign checkpoint refused: {p.stderr!r}")
p = run("catalogue", "--config", relabelled, "--out", killed, "--resume", "--quiet")
check(p.returncode == 0, f"resume with the name and description edited: exit {p.returncode}: {p.stderr}")
check(same_datasets(ref, killed), "kill -9 + --resume gives datasets identical to an uninterrupted run")

# --- the legacy law -------------------------------------------------------------------------------
# Its stored run file leaves out what the law ignores (integrator, tol, decay_floor), so it runs again
# as it stands; a file listing them, as earlier versions wrote, still opens for lookup.
leg_cfg = {"grid": {"td": [75], "b_kg_m2": [150], "isp_s": [500]}, "bands": {"band_km": [10, 5]}, "law": "legacy",
           "orbits": 2, "steps_per_orbit": 1000}
leg_in, leg_out, leg_again = (os.path.join(tmp, n) for n in ("legacy.json", "legacy.h5", "legacy-again.h5"))
json.dump(leg_cfg, open(leg_in, "w"))
p = run("catalogue", "--config", leg_in, "--out", leg_out, "--quiet")
check(p.returncode == 0, f"legacy catalogue: {p.stderr}")
with h5py.File(leg_out, "r") as f:
    stored = json.loads(f["run_config"][()])
check(not {"integrator", "tol", "decay_floor"} & set(stored), f"legacy run_config lists {sorted(stored)}")
with h5py.File(leg_out, "r") as f:
    check(bytes(f.attrs["integrator"]) == b"rk4 (the 1994 program's)" and f.attrs["tolerance"] == 1e-3,
          f"a legacy catalogue's attributes name its integrator: {dict(f.attrs)}")
json.dump(stored, open(leg_in, "w"))
p = run("catalogue", "--config", leg_in, "--out", leg_again, "--quiet")
check(p.returncode == 0 and same_datasets(leg_out, leg_again), f"the stored legacy run file runs again: {p.stderr}")
p = run("lookup", "--catalogue", leg_out, "--label", "111", "--band", "0.001")
check(p.returncode == 0 and "from configuration 111" in p.stdout, f"lookup on a legacy catalogue: {p.stderr}")
with h5py.File(leg_again, "r+") as f:  # as earlier versions stored it
    del f["run_config"]
    f["run_config"] = json.dumps({**stored, "integrator": "taylor", "tol": 1e-12, "decay_floor": 0.985})
p = run("lookup", "--catalogue", leg_again, "--label", "111", "--band", "0.001")
check(p.returncode == 0, f"lookup on a legacy catalogue of an earlier version: {p.stderr}")

# --- bad input -------------------------------------------------------------------------------------
def bad(cfg_obj, expected, extra=()):
    path = os.path.join(tmp, "bad.json")
    json.dump(cfg_obj, open(path, "w"))
    out = os.path.join(tmp, "bad.h5")
    p = run("catalogue", "--config", path, "--out", out, "--quiet", *extra)
    check(p.returncode == 2, f"{expected}: exit {p.returncode}")
    check(p.stderr == expected + "\n", f"stderr {p.stderr!r}, expected {expected!r}")
    check(not os.path.exists(out) and not os.path.exists(out + ".checkpoint"), f"{expected}: nothing written")


base = json.load(open(small))
bad({**base, "orbitz": 5}, "orbmaint: config.orbitz: unknown key (allowed: alpha_deg, bands, bbar_per_b_kg_m2, beta_bar, "
                          "decay_floor, description, dry_mass, grid, horizons, integrator, law, m0, max_events, max_steps, name, "
                          "orbits, pbar_times_isp_s, r0, rb_km, settle_window, steps_per_orbit, tol, trust, until_settled)")
bad({**base, "orbits": "many"}, "orbmaint: config.orbits: must be a number")
bad({**base, "law": "legacy", "integrator": "taylor"}, "orbmaint: config.integrator: applies to the sliding law only "
    "(the legacy law takes the 1994 program's fixed RK4 steps, steps_per_orbit)")
bad({**base, "grid": {**base["grid"], "td": []}}, "orbmaint: config.grid.td: must not be empty")
bad({**base, "grid": {**base["grid"], "b_kg_m2": [150, -3]}}, "orbmaint: config.grid.b_kg_m2[1]: must be > 0")
bad({**base, "alpha_deg": 95}, "orbmaint: config.alpha_deg: must be a finite angle with |alpha| < 90 degrees")
bad({**base, "orbits": -5}, "orbmaint: config.orbits: must be a number in (0, 1e5]")
bad({**base, "bands": {"band_km": {"start": 40, "stop": 0, "step": 3}}},
    "orbmaint: config.bands.band_km.step: must divide stop - start into whole steps")
p = run("catalogue", "--config", small, "--out", out1, "--quiet")
check(p.returncode == 2 and p.stderr == f"orbmaint: --out: '{out1}' exists: use --force to replace it\n",
      f"existing output refused: {p.stderr!r}")
p = run("catalogue", "--config", small, "--out", "/nonexistent-dir/x.h5", "--quiet")
check(p.returncode == 2 and "does not exist or is not writable" in p.stderr, f"unwritable: {p.stderr!r}")

# --- lookup: configuration 234 is multi-valued (thesis Figure 13) ------------------------------------
c234 = os.path.join(tmp, "c234.h5")
p = run("catalogue", "--config", os.path.join(DATA, "catalogue-234.json"), "--out", c234, "--quiet")
check(p.returncode == 0, f"catalogue 234: {p.stderr}")
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.0086", "--verify", "--json")
check(p.returncode == 0, f"lookup exit {p.returncode}: {p.stderr}")
ans = json.loads(p.stdout)
sols = ans["solutions"]
check(len(sols) == 3, f"three solutions at band 0.0086, got {len(sols)}")
check([s["fuel"] for s in sols] == sorted(s["fuel"] for s in sols), "sorted by fuel")
check(sols and sols[0]["most_fuel_efficient"] and not any(s["most_fuel_efficient"] for s in sols[1:]), "best marked")
for s in sols:
    check(abs(s["actband"] - 0.0086) < 1e-12, f"predicted ACTBAND {s['actband']}")
    check(abs(s["eth"] + 1 / (2 * (1 + s["dr"]))) < 1e-15, "E_th on the ordered-band line")
    check(min(s["grid_dr"]) <= s["dr"] <= max(s["grid_dr"]), "solution inside its grid interval")
    check(abs(s["verified_rel_error"]) < 2e-3, f"verified band within interpolation error: {s['verified_rel_error']}")
# Every solution lies in an interval where the catalogue's own values straddle the request.
with h5py.File(c234) as f:
    a, dr = f["actband"][0, 0, 0, :], f["dr"][()]
order = np.argsort(dr)
a, dr = a[order], dr[order]
straddles = sum(1 for k in range(len(a) - 2) if (a[k] - 0.0086) * (a[k + 1] - 0.0086) <= 0)  # last point: dr = 0
check(straddles == len(sols), f"one solution per straddling interval ({straddles})")
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.0086", "--refine", "--json")
ref_sols = json.loads(p.stdout)["solutions"]
check(all(s.get("refine_status") == "converged" and abs(s["refined_rel_error"]) <= 1e-9 for s in ref_sols),
      f"refine converges to 1e-9: {[s.get('refine_status') for s in ref_sols]}")
# Refined, the settings are ranked (and the least marked) by their refined fuel, not the interpolated one.
ref_fuels = [s["refined_fuel"] for s in ref_sols]
check(ref_fuels == sorted(ref_fuels) and [s["most_fuel_efficient"] for s in ref_sols] == [True] + [False] * (len(ref_sols) - 1),
      f"ranked by refined fuel: {ref_fuels}")
# Without --verify or --refine the text says the settings are interpolated, not simulated.
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.0086")
check(p.returncode == 0 and "settings interpolated between the catalogue's bands, not simulated" in p.stdout,
      f"interpolated settings are said to be: {p.stdout}")
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.0086", "--verify")
check(p.returncode == 0 and "not simulated" not in p.stdout, "verified settings are not called unsimulated")
p = run("lookup", "--catalogue", c234, "--label", "999", "--band", "0.0086")
check(p.returncode == 2 and p.stderr == "orbmaint: --label: '999' is not a configuration of this catalogue\n",
      f"unknown label: {p.stderr!r}")
p = run("lookup", "--catalogue", os.path.join(tmp, "none.h5"), "--label", "111", "--band", "0.0086")
check(p.returncode == 2 and "cannot read" in p.stderr, f"missing catalogue: {p.stderr!r}")

# Off-grid: between the small catalogue's configurations; outside it refused.
p = run("lookup", "--catalogue", out1, "--td", "85", "--bbar", "30000", "--pbar", "1.2", "--band", "0.005", "--json")
check(p.returncode == 0, f"off-grid lookup: {p.stderr}")
ans = json.loads(p.stdout)
check(len(ans["cells"]) == 8 and abs(sum(ans["weights"]) - 1) < 1e-12, f"8 cells, weights sum to 1: {ans['cells']}")
check(ans["method"] == "simulation" and ans["scan"]["points"] >= 800, f"off-grid answered by simulation: {ans.get('scan')}")
p = run("lookup", "--catalogue", out1, "--td", "600", "--bbar", "30000", "--pbar", "1.2", "--band", "0.005")
check(p.returncode == 2 and p.stderr.startswith("orbmaint: --td: outside the catalogue's grid"), f"outside: {p.stderr!r}")

# Off-grid solutions checked through `simulate` itself with the small catalogue's settings.
small_cfg = json.load(open(small))
sim_common = ["--alpha-deg", str(small_cfg["alpha_deg"]), "--beta-bar", str(small_cfg["beta_bar"]),
              "--orbits", str(small_cfg["orbits"]), "--tol", str(small_cfg["tol"]), "--json"]
p = run("lookup", "--catalogue", out1, "--td", "90", "--bbar", "40000", "--pbar", "1.0", "--band", "0.006",
        "--refine", "--json")
ans = json.loads(p.stdout)
check(p.returncode == 0 and len(ans["solutions"]) >= 1, f"off-grid solutions: {p.stderr} {len(ans['solutions'])}")
for s in ans["solutions"]:
    check(s["refine_converged"] and abs(s["rel_error"]) <= 1e-9, f"refined to 1e-9: {s['refine_status']}")
    q = run("simulate", "--td", "90", "--bbar", "40000", "--pbar", "1.0", "--dr", repr(s["dr"]), "--eth", repr(s["eth"]),
            *sim_common)
    got = json.loads(q.stdout)["actband"]
    check(abs(got / 0.006 - 1) <= 1e-6, f"simulate at the lookup's dr gives the band: {got}")
check(sum(s["most_fuel_efficient"] for s in ans["solutions"]) == 1, "one solution marked most fuel-efficient")

# tests/h5compare.py is also the README's command for comparing two files.
for other, status, said in ((out1, 0, "identical datasets"), (c234, 1, "")):
    q = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests", "h5compare.py"), out1, other],
                       capture_output=True, text=True)
    check(q.returncode == status and said in q.stdout and q.stdout.count("\n") == 1, f"h5compare.py: {q.returncode} {q.stdout!r}")

# No solution is an answer: exit 0, empty list, the reachable range, said in text.
p = run("lookup", "--catalogue", out1, "--td", "90", "--bbar", "40000", "--pbar", "1.0", "--band", "0.5", "--json")
ans = json.loads(p.stdout) if p.returncode == 0 else {}
check(p.returncode == 0 and ans.get("solutions") == [] and 0 < ans["reachable_band"][0] < ans["reachable_band"][1] < 0.5,
      f"no solution: {p.returncode} {ans.get('reachable_band')}")
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.5")
check(p.returncode == 0 and "no control setting gives that band: reachable bands" in p.stdout, f"no solution text: {p.stdout!r}")
# Lookup flags that contradict or mean nothing: one line, status 2.
for args, expected in (
        (["--label", "", "--band", "0.0086"], "orbmaint: --label: must be a configuration of the catalogue (such as 234), not empty"),
        (["--label", "111", "--band-km", "57", "--band-units", "nondim"],
         "orbmaint: --band-units: is for --band; --band-km is in km already"),
        (["--label", "111", "--band", "0.0086", "--scan-points", "1.5"],
         "orbmaint: --scan-points: must be a whole number from 2 to 1000000 (got '1.5')")):
    p = run("lookup", "--catalogue", c234, *args)
    check(p.returncode == 2 and p.stderr == expected + "\n" and p.stdout == "", f"lookup {args}: {p.returncode} {p.stderr!r}")
# A run file's dry mass given twice: refused.
sc = {"mass_kg": 20000, "area_m2": 10, "cd": 2.2, "thrust_to_drag": 75, "isp_s": 1000, "altitude_km": 260,
      "rho_b_kg_m3": 1e-10, "scale_height_km": 47, "dry_mass_kg": 10000}
twice = os.path.join(tmp, "twice.json")
json.dump({"dry_mass": 0.9, "spacecraft": sc}, open(twice, "w"))
p = run("simulate", "--config", twice)
check(p.returncode == 2 and p.stderr == "orbmaint: config.dry_mass: conflicts with spacecraft.dry_mass_kg: give one or the other\n",
      f"dry mass twice: {p.stderr!r}")

# A configuration without one ok point (no thrust: every band decays) has no reachable range at all.
dead_json, dead = os.path.join(tmp, "dead.json"), os.path.join(tmp, "dead.h5")
json.dump({**json.load(open(small)), "grid": {"td": [0], "b_kg_m2": [50], "isp_s": [1000]}, "orbits": 400}, open(dead_json, "w"))
p = run("catalogue", "--config", dead_json, "--out", dead)
check(p.returncode == 0 and "9 decayed" in p.stdout and "err_est among ok points: none (no point is ok)" in p.stdout,
      f"all decayed: {p.stdout!r}")
p = run("lookup", "--catalogue", dead, "--label", "111", "--band", "0.0086", "--json")
ans = json.loads(p.stdout) if p.returncode == 0 else {}
check(ans.get("solutions") == [] and ans["reachable_band"] is None, f"nothing reachable: {ans.get('reachable_band')}")
p = run("lookup", "--catalogue", dead, "--label", "111", "--band", "0.0086")
check(p.returncode == 0 and "no point of this configuration's map is ok" in p.stdout, f"said in text: {p.stdout!r}")

# --band-km is the actual band too: 57.088 km is 0.0086 r_b to the digits given (0.0086 r_b = 57.08798 km).
pa = json.loads(run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.0086", "--json").stdout)
pk = json.loads(run("lookup", "--catalogue", c234, "--label", "111", "--band-km", "57.088", "--json").stdout)
check(len(pa["solutions"]) == len(pk["solutions"]) == 3 and abs(pk["band"] / 0.0086 - 1) < 1e-6 and
      all(abs(x["dr"] / y["dr"] - 1) < 1e-5 for x, y in zip(pa["solutions"], pk["solutions"])),
      "--band-km 57.088 gives the solutions of --band 0.0086")

# Text output marks what must not be trusted: a verified miss above 1e-3 and a refinement that did not converge.
p = run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.009", "--verify", "--refine")
j = json.loads(run("lookup", "--catalogue", c234, "--label", "111", "--band", "0.009", "--verify", "--refine",
                   "--json").stdout)
doubtful = [s for s in j["solutions"] if not s["refine_converged"] or abs(s["verified_rel_error"]) > 1e-3]
lines = [ln for ln in p.stdout.splitlines() if " dr " in ln and "E_th" in ln]
check(len(doubtful) >= 1 and sum("!!" in ln for ln in lines) == len(doubtful),
      f"every doubtful solution marked in text ({len(doubtful)}): {p.stdout!r}")
check(all(("refine: " in p.stdout) for s in j["solutions"] if not s["refine_converged"]), "refine status printed")

# Bad input: one line, exit 2.
sc_dir = os.path.join(tmp, "sc")
os.makedirs(sc_dir, exist_ok=True)
def sc_file(name, obj):
    path = os.path.join(sc_dir, name)
    json.dump(obj, open(path, "w"))
    return path
platform = json.load(open(os.path.join(SRC, "configs", "platform-20t.json")))
no_mass = {k: v for k, v in platform["spacecraft"].items() if k != "mass_kg"}
platform.pop("band_km")
twice = os.path.join(sc_dir, "twice.json")  # a key given twice (json.dump cannot write one)
open(twice, "w").write('{"td": 75, "td": 80, "bbar": 30000, "pbar": 0.8}')
inside = {**platform["spacecraft"], "thrust_to_drag": 80.0, "isp_s": 700.0}  # inside the small grid
for args, what in [(["--label", "111", "--band", "0"], "band"), (["--label", "111", "--band", "-1"], "band"),
                   (["--label", "111", "--band", "nan"], "band"), (["--label", "111", "--band", "inf"], "band"),
                   (["--label", "111", "--band", "1e306"], "--band: must be below r_b (6638.137 km), not 1e+306 r_b"),
                   (["--label", "111", "--band-km", "7000"], "--band-km: must be below r_b"),
                   (["--label", "111", "--band-km", "0"], "band-km"),
                   (["--label", "111", "--band", "0.1", "--band-km", "5"], "band"),
                   (["--label", "111"], "band"),
                   (["--spacecraft", sc_file("empty.json", {}), "--band", "0.0086"], "--spacecraft: td: is required"),
                   (["--spacecraft", sc_file("no-mass.json", {"spacecraft": no_mass}), "--band", "0.0086"],
                    "--spacecraft: spacecraft.mass_kg: is required"),
                   (["--spacecraft", sc_file("neg.json", {"spacecraft": {**platform["spacecraft"], "mass_kg": -5}}),
                     "--band", "0.0086"], "--spacecraft: spacecraft.mass_kg: must be > 0"),
                   (["--spacecraft", sc_file("neg-td.json", {"td": -75, "bbar": 3e4, "pbar": 0.8}), "--band", "0.0086"],
                    "--spacecraft: td: must be"),
                   (["--spacecraft", twice, "--band", "0.0086"], "--spacecraft: td: appears twice"),
                   # Settings the catalogue fixes, given otherwise: the answer would be another spacecraft's.
                   (["--spacecraft", sc_file("h60.json", {"spacecraft": {**inside, "scale_height_km": 60.0}}),
                     "--band", "0.005"], "--spacecraft: its beta_bar (r_b / scale height) 110.6"),
                   (["--spacecraft", sc_file("a30.json", {**platform, "spacecraft": inside, "alpha_deg": 30.0}), "--band", "0.005"],
                    "--spacecraft: its alpha_deg 30 is not the catalogue's 70"),
                   (["--spacecraft", sc_file("o100.json", {**platform, "spacecraft": inside, "orbits": 100.0}), "--band", "0.005"],
                    "--spacecraft: its orbits 100 are not the span answered"),
                   (["--spacecraft", sc_file("legacy.json", {**platform, "spacecraft": inside, "law": "legacy"}), "--band", "0.005"],
                    "--spacecraft: its law legacy is not the catalogue's sliding"),
                   (["--spacecraft", sc_file("alt400.json", {"spacecraft": {**inside, "altitude_km": 400.0}}),
                     "--band", "0.005"], "--spacecraft: its beta_bar")]:
    p = run("lookup", "--catalogue", out1, *args)
    check(p.returncode == 2 and p.stderr.count("\n") == 1 and p.stdout == "", f"{args}: exit {p.returncode} {p.stderr!r}")
    check(what in p.stderr, f"{args}: names {what}: {p.stderr!r}")

# A dimensional spacecraft (the 20 t platform with T/D 80 and Isp 700 s, inside the small grid):
# results also in km, kg and days.
dim = sc_file("platform.json", {"spacecraft": {**platform["spacecraft"], "thrust_to_drag": 80.0, "isp_s": 700.0}})
p = run("lookup", "--catalogue", out1, "--spacecraft", dim, "--band", "0.005", "--json")
ans = json.loads(p.stdout) if p.returncode == 0 else {}
check(p.returncode == 0 and ans["units"]["m_b_kg"] == 20000.0, f"dimensional lookup: {p.stderr}")
for s in ans.get("solutions", []):
    check(abs(s["fuel_kg"] - 20000.0 * s["fuel"]) < 1e-9 and abs(s["actband_km"] - s["actband"] * 6638.137) < 1e-9 and
          s["thrust_time_days"] > 0 and s["r_min_km"] < s["r_max_km"], f"km/kg/days keys: {sorted(s)}")
p = run("lookup", "--catalogue", out1, "--spacecraft", dim, "--band", "0.005")
check(p.returncode == 0 and " kg" in p.stdout and " days" in p.stdout, f"dimensional text: {p.stdout!r}")
check("propellant" not in ans and not any("propellant_short" in s for s in ans.get("solutions", [])),
      "no propellant marks for a spacecraft without a dry mass")
# Its own propellant: a setting that burns more over the span is marked (JSON, and !! in the text).
fuels = [s["fuel"] for s in ans.get("solutions", [])]
check(len(fuels) >= 1, f"a setting to mark: {fuels}")
for share, short_of in ((0.5, True), (2.0, False)):
    propellant = share * max(fuels + [0.0])
    short = sc_file("short.json", {"spacecraft": {**inside, "propellant_kg": propellant * 20000.0}})
    p = run("lookup", "--catalogue", out1, "--spacecraft", short, "--band", "0.005", "--json")
    marked = json.loads(p.stdout) if p.returncode == 0 else {}
    check(p.returncode == 0 and abs(marked["propellant"] - propellant) < 1e-12
          and abs(marked["propellant_kg"] - propellant * 20000.0) < 1e-6, f"the spacecraft's propellant: {p.stderr}")
    check([s.get("propellant_short") for s in marked.get("solutions", [])] == [f > propellant for f in fuels]
          and any(f > propellant for f in fuels) == short_of, f"marked where the fuel exceeds {propellant}")
    p = run("lookup", "--catalogue", out1, "--spacecraft", short, "--band", "0.005")
    check(p.stdout.count("!! burns more propellant than the spacecraft carries") == sum(f > propellant for f in fuels)
          and "the spacecraft carries" in p.stdout, f"text marks them: {p.stdout!r}")

# CVODE with the conditioning test and the dr = 0 band: the perturbed run starts 1e-12 above r_th,
# crosses it at t ~ 1e-8 with the radius nearly flat, and CVODE refused to go on past that root
# (CV_ILL_INPUT), which ended the whole catalogue with exit 1.
cv = sc_file("cvode-cat.json", {**json.load(open(os.path.join(DATA, "catalogue-234.json"))), "integrator": "cvode",
                                "tol": 1e-10, "bands": {"band_km": [20.0, 0.0]}})
p = run("catalogue", "--config", cv, "--out", os.path.join(tmp, "cvode.h5"), "--quiet", "--json")
check(p.returncode == 0 and json.loads(p.stdout)["status"]["ill_conditioned"] >= 1,
      f"a CVODE catalogue with the dr = 0 band completes: {p.returncode} {p.stderr!r}")

# A catalogue with its own thrust angle and atmosphere: a nondimensional spacecraft file that gives
# neither is answered with them (only what a file gives is compared).
own = sc_file("own-cat.json", {**json.load(open(os.path.join(DATA, "catalogue-234.json"))), "alpha_deg": 60.0,
                               "beta_bar": 120.0, "orbits": 5.0})
own_h5 = os.path.join(tmp, "own.h5")
p = run("catalogue", "--config", own, "--out", own_h5, "--quiet")
check(p.returncode == 0, f"a catalogue with alpha 60 and beta_bar 120: {p.stderr}")
with h5py.File(own_h5) as f:
    td0, bbar0, pbar0 = (float(np.ravel(f[k][()])[0]) for k in ("td", "bbar", "pbar"))
bare = sc_file("bare.json", {"td": td0, "bbar": bbar0, "pbar": pbar0})
p = run("lookup", "--catalogue", own_h5, "--spacecraft", bare, "--band", "0.003")
check(p.returncode == 0, f"a file without alpha_deg or beta_bar is not compared with defaults: {p.stderr!r}")
p = run("lookup", "--catalogue", own_h5, "--spacecraft", sc_file("bare70.json", {"td": td0, "bbar": bbar0, "pbar": pbar0,
                                                                               "alpha_deg": 70.0}), "--band", "0.003")
check(p.returncode == 2 and "its alpha_deg 70 is not the catalogue's 60" in p.stderr, f"one that gives 70: {p.stderr!r}")

# simulate --label: a Table 1 configuration by its T/D, B and Isp indices (234 = T/D 75, B 150 kg/m^2, Isp 1000 s).
p = run("simulate", "--label", "234", "--band-km", "40", "--orbits", "5", "--json")
r = json.loads(p.stdout)["resolved"] if p.returncode == 0 else {}
check(p.returncode == 0 and r["td"] == 75 and r["bbar"] == 2.403901513e4 and r["pbar"] == 0.7902309754,
      f"simulate --label 234: {p.stderr} {r}")
for args, what in [(["--label", "264"], "--label"), (["--label", "23"], "--label"), (["--label", "234", "--td", "80"], "--label")]:
    p = run("simulate", *args, "--orbits", "5")
    check(p.returncode == 2 and p.stderr.startswith(f"orbmaint: {what}: ") and p.stderr.count("\n") == 1,
          f"simulate {args}: {p.stderr!r}")

# simulate with a dimensional spacecraft: results also in km, kg and days.
p = run("simulate", "--config", os.path.join(SRC, "configs", "platform-20t.json"), "--orbits", "5", "--json")
r = json.loads(p.stdout) if p.returncode == 0 else {}
tb = (6638.137 ** 3 / 398600.4418) ** 0.5
check(p.returncode == 0 and abs(r["fuel_kg"] - 20000 * r["fuel"]) < 1e-9 and abs(r["actband_km"] - 6638.137 * r["actband"]) < 1e-9
      and abs(r["thrust_time_days"] - r["thrust_time"] * tb / 86400) < 1e-12, f"simulate physical units: {p.stderr}")

finish()
