#!/usr/bin/python3
"""tests/test_mission_lookup.py: lookup on a mission catalogue (horizons and settle values).

Builds the small mission catalogue (tests/data/mission-catalogue.json) and checks:
- every grid solution lists its band at each horizon and its settle values; the bands are those
  of `orbmaint simulate --horizons` for the solution's dr (an independent run of the same setting);
- a 50-orbit answer whose band grows at a later horizon is flagged in JSON ("grows") and text
  ("!! grows to ... by orbit ..."), and `--mission-orbits 100` drops it;
- `--settled` answers from settled_actband: asked for a point's settled band exactly, it returns
  that point's dr, and simulating it gives that settled band;
- bad values of the new flags exit 2 with one line and print nothing on stdout.

Usage: test_mission_lookup.py ORBMAINT_BINARY SOURCE_DIR
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import xarray as xr

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
MISSION = os.path.join(SRC, "tests", "data", "mission-catalogue.json")
tmp = tempfile.mkdtemp()
cfg = json.load(open(MISSION))


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=600)


def lookup(*args):
    p = run("lookup", "--catalogue", out, *args, "--json")
    check(p.returncode == 0, f"lookup {args} exit {p.returncode}: {p.stderr}")
    return json.loads(p.stdout) if p.returncode == 0 else {"solutions": []}


out = os.path.join(tmp, "mission.h5")
p = run("catalogue", "--config", MISSION, "--out", out, "--threads", "2", "--quiet")
check(p.returncode == 0, f"mission catalogue exit {p.returncode}: {p.stderr}")
# Configurations in label order: the grid dimensions stacked as the labels run.
ds = xr.open_dataset(out, engine="h5netcdf").stack(config=("td", "bbar", "pbar")).transpose("config", ...)
labels = [x.decode() for x in ds["label"].values]
rb = cfg["rb_km"]


def simulate_horizons(c, dr):
    args = ["simulate", "--td", repr(float(ds.td[c])), "--bbar", repr(float(ds.bbar[c])),
            "--pbar", repr(float(ds.pbar[c])), "--dr", repr(dr), "--eth", repr(-1.0 / (2.0 * (1.0 + dr))),
            "--alpha-deg", repr(cfg["alpha_deg"]), "--beta-bar", repr(cfg["beta_bar"]), "--tol", repr(cfg["tol"]),
            "--orbits", repr(float(cfg["horizons"][-1])), "--horizons", ",".join(str(h) for h in cfg["horizons"]),
            "--settle-window", repr(float(cfg["settle_window"])), "--dry-mass", repr(cfg["dry_mass"]), "--json"]
    q = run(*args)
    check(q.returncode == 0, f"simulate exit {q.returncode}: {q.stderr}")
    return json.loads(q.stdout) if q.returncode == 0 else None


# --- a 50-orbit answer that grows later: configuration 112, 40 km ordered band (57.1 km at 50
# orbits, 95.0 km at 100) -----------------------------------------------------------------------
c = labels.index("112")
band50 = float(ds.actband[c, 0, 0])
check(float(ds.actband[c, 0, 1]) > band50 * 1.5, "the test point's band grows from 50 to 100 orbits")
ans = lookup("--label", "112", "--band", repr(band50))
hit = [s for s in ans["solutions"] if abs(s["dr"] - float(ds.dr[0])) <= 1e-12 * float(ds.dr[0])]
check(len(hit) == 1, f"the 40 km setting answers its own 50-orbit band: {[s['dr'] for s in ans['solutions']]}")
for s in ans["solutions"]:
    check([h["orbits"] for h in s.get("bands_by_horizon", [])] == cfg["horizons"], "a band per horizon")
    check("settled" in s and "exhausted_orbit" in s, "settle values and propellant per solution")
if hit:
    s = hit[0]
    sim = simulate_horizons(c, s["dr"])
    if sim:
        for h, ref in zip(s["bands_by_horizon"], sim["horizons"]):
            check(h["actband"] == ref["actband"], f"band at {h['orbits']} orbits {h['actband']} == simulate {ref['actband']}")
    check(s["bands_by_horizon"][0]["actband"] == band50, "at the grid point the 50-orbit band is the catalogue's")
    check("grows" in s and s["grows"]["actband"] > band50 * 1.001, f"flagged as growing: {s.get('grows')}")
    text = run("lookup", "--catalogue", out, "--label", "112", "--band", repr(band50))
    check(text.returncode == 0 and "!! grows to" in text.stdout and "by orbit 200" in text.stdout,
          f"text flags the growth: {text.stdout}")
kept = lookup("--label", "112", "--band", repr(band50), "--mission-orbits", "100")
check(all(abs(s["dr"] - float(ds.dr[0])) > 1e-12 for s in kept["solutions"]), "--mission-orbits 100 drops it")
check(kept["dropped_for_mission"] >= 1 and kept["mission_orbits"] == 100, "the drop is counted")
for s in kept["solutions"]:
    b100 = s["bands_by_horizon"][1]["actband"]
    check(b100 <= band50 * 1.001, f"a kept setting holds the band through 100 orbits: {b100} vs {band50}")
    check(s["exhausted_orbit"] is None or s["exhausted_orbit"] > 100, "a kept setting's propellant lasts")
# A setting that keeps its band and whose propellant lasts is kept: configuration 212 (all settled).
c2 = labels.index("212")
band_ok = float(ds.actband[c2, 1, 0])
kept2 = lookup("--label", "212", "--band", repr(band_ok), "--mission-orbits", "200")
check(any(abs(s["dr"] - float(ds.dr[1])) <= 1e-12 * float(ds.dr[1]) for s in kept2["solutions"]),
      "a setting that holds its band through 200 orbits is kept")

# --- the re-simulation verifies each interpolated setting; --refine's mission values are the refined setting's --
# Between grid bands (a request between configuration 212's first two bands) the setting is interpolated.
between = 0.5 * (float(ds.actband[c2, 0, 0]) + float(ds.actband[c2, 1, 0]))
plain_ans = lookup("--label", "212", "--band", repr(between))
check(len(plain_ans["solutions"]) >= 1, f"an answer between grid bands: {plain_ans}")
for s in plain_ans["solutions"]:
    check(s["verified_actband"] == s["bands_by_horizon"][0]["actband"]
          and s["verified_rel_error"] == (s["verified_actband"] - between) / between,
          f"verified by the mission re-simulation at the horizon asked: {s.get('verified_actband')}")
refined = lookup("--label", "212", "--band", repr(between), "--refine")
for s in refined["solutions"]:
    check(s["refine_converged"] and abs(s["refined_actband"] / between - 1.0) <= 1e-9, f"refined: {s.get('refine_status')}")
    sim = simulate_horizons(c2, s["refined_dr"])
    if sim:
        check([h["actband"] for h in s["bands_by_horizon"]] == [h["actband"] for h in sim["horizons"]],
              "with --refine the bands by horizon are the refined setting's (simulate at refined_dr)")
        check(s["settled"]["actband"] == sim["settled_actband"], "and so is the settled band")
    check("verified_actband" not in s, "a refined setting is not 'verified' at the interpolated dr")
fuels = [s["refined_fuel"] for s in refined["solutions"]]
check(fuels == sorted(fuels) and [s["most_fuel_efficient"] for s in refined["solutions"]][:1] == [True],
      f"with --refine the settings are ranked by their refined fuel: {fuels}")

# --- a spacecraft file with less propellant than the catalogue's runs ------------------------------
# Configuration 212's 22.5 km setting, with propellant between what it burns by orbit 50 and by 200:
# not short over 50 orbits, short over 200, and dropped by --mission-orbits 200 (it would run out).
kept_sol = [s for s in kept2["solutions"] if abs(s["dr"] - float(ds.dr[1])) <= 1e-12 * float(ds.dr[1])]
sim212 = simulate_horizons(c2, kept_sol[0]["dr"]) if kept_sol else None
check(sim212 is not None, "the 212 22.5 km setting is answered and simulated")
if sim212:
    f50, f200 = sim212["horizons"][0]["fuel"], sim212["horizons"][2]["fuel"]
    propellant = 0.5 * (f50 + f200)
    own = os.path.join(tmp, "own-propellant.json")
    json.dump({"td": float(ds.td[c2]), "bbar": float(ds.bbar[c2]), "pbar": float(ds.pbar[c2]),
               "dry_mass": 1.0 - propellant}, open(own, "w"))
    def own_setting(*args):
        a = lookup("--spacecraft", own, "--band", repr(band_ok), *args)
        return a, [s for s in a["solutions"] if abs(s["dr"] - float(ds.dr[1])) <= 1e-12 * float(ds.dr[1])]
    a50, s50 = own_setting()
    check(abs(a50.get("propellant", 0) - propellant) < 1e-15 and len(s50) == 1 and s50[0]["propellant_short"] is False
          and s50[0]["verified_fuel"] == f50, f"over 50 orbits it lasts: {s50}")
    a200, s200 = own_setting("--horizon", "200")
    check(len(s200) == 1 and s200[0]["propellant_short"] is True, f"over 200 orbits it is short: {s200}")
    a_m, s_m = own_setting("--mission-orbits", "200")
    check(s_m == [] and a_m.get("dropped_for_mission", 0) >= 1, f"--mission-orbits 200 drops it: {a_m.get('solutions')}")

# A spacecraft with more propellant than the catalogue's runs (here: no dry mass, the catalogue's 0.5)
# would thrust after they stopped: refused.
more = os.path.join(tmp, "more-propellant.json")
json.dump({"td": float(ds.td[c2]), "bbar": float(ds.bbar[c2]), "pbar": float(ds.pbar[c2])}, open(more, "w"))
q = run("lookup", "--catalogue", out, "--spacecraft", more, "--band", repr(band_ok))
check(q.returncode == 2 and q.stderr == "orbmaint: --spacecraft: carries more propellant (dry mass 0 m_b) than the "
      "catalogue's runs (dry mass 0.5): build a catalogue with its dry mass\n", f"more propellant refused: {q.stderr!r}")

# --- --settled ----------------------------------------------------------------------------------
settled_band = float(ds.settled_actband[c2, 1])
check(math.isfinite(settled_band), "the 212 22.5 km point settled")
st = lookup("--label", "212", "--band", repr(settled_band), "--settled")
check(st.get("settled") is True and len(st["solutions"]) >= 1, f"a settled answer: {st.get('solutions')}")
for s in st["solutions"]:
    sim = simulate_horizons(c2, s["dr"])
    if sim:
        check(abs(sim["settled_actband"] / settled_band - 1.0) <= 1e-9,
              f"re-simulated settled band {sim['settled_actband']} is the request {settled_band}")
        check(s["settled"]["actband"] == sim["settled_actband"], "the answer's settled band is the simulation's")
# Configuration 112's 40 km point never settles: asked for its 50-orbit band, --settled does not return it.
st2 = lookup("--label", "112", "--band", repr(band50), "--settled")
check(all(abs(s["dr"] - float(ds.dr[0])) > 1e-12 for s in st2["solutions"]), "an unsettled setting is not answered")

# --- bad values ---------------------------------------------------------------------------------
plain_cfg = {k: v for k, v in cfg.items() if k not in ("horizons", "settle_window")}
plain_path = os.path.join(tmp, "plain.json")
json.dump(plain_cfg, open(plain_path, "w"))
plain = os.path.join(tmp, "plain.h5")
p = run("catalogue", "--config", plain_path, "--out", plain, "--threads", "2", "--quiet")
check(p.returncode == 0, f"catalogue without settle values exit {p.returncode}: {p.stderr}")
bad = [
    ([out, "--mission-orbits", "0"], "mission-orbits"),
    ([out, "--mission-orbits", "-5"], "mission-orbits"),
    ([out, "--mission-orbits", "nan"], "mission-orbits"),
    ([out, "--mission-orbits", "201"], "mission-orbits"),
    ([out, "--settled", "--horizon", "100"], "settled"),
    ([out, "--settled", "--verify"], "settled"),
    ([plain, "--settled"], "settled"),
    ([plain, "--mission-orbits", "50"], "mission-orbits"),
]
for args, name in bad:
    q = run("lookup", "--catalogue", args[0], "--label", "212", "--band", repr(band_ok), *args[1:])
    check(q.returncode == 2 and q.stdout == "" and len(q.stderr.strip().splitlines()) == 1 and name in q.stderr,
          f"{args[1:]}: exit {q.returncode}, stderr {q.stderr!r}")
q = run("lookup", "--catalogue", out, "--td", "80", "--bbar", "24039.01513", "--pbar", "0.79", "--band",
        repr(band_ok), "--settled")
check(q.returncode == 2 and len(q.stderr.strip().splitlines()) == 1, f"off the grid --settled: {q.stderr!r}")
# The message names the nearest configuration: T/D 80 is 6.7 % from 75, p_bar 0.79 is 0.03 % from 0.7902309754.
near = [lab for i, lab in enumerate(labels) if float(ds.td[i]) == 75.0 and abs(float(ds.pbar[i]) - 0.7902309754) < 1e-9]
check(len(near) == 1 and f"the nearest, {near[0]} (T/D 75, B_bar 24039.01513, p_bar 0.7902309754), differs by up to 0.067 relative"
      in q.stderr, f"off the grid --settled names the nearest configuration: {q.stderr!r}")

finish()
