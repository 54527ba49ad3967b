#!/usr/bin/python3
"""tests/test_figures.py: scripts/figures.py on a small catalogue and short runs.

Every figure is a valid PNG of the expected size, index.md lists each with a caption naming its
thesis figure, and the plotted data (exported beside each figure) equal the catalogue's and the
series' own values.

Usage: test_figures.py ORBMAINT_BINARY SOURCE_DIR
"""
import csv
import json
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "scripts"))
from figlib import read_catalogue  # noqa: E402  (the scripts' own reader: one row per configuration)




def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


tmp = tempfile.mkdtemp()
cat = os.path.join(tmp, "small.h5")
p = subprocess.run([BIN, "catalogue", "--config", os.path.join(SRC, "tests/data/small-catalogue.json"), "--out", cat,
                    "--quiet"], capture_output=True, text=True)
check(p.returncode == 0, f"catalogue: {p.stderr}")
runs = []
for name, band in (("Traj. A", "30"), ("Traj. B", "20")):
    prefix = os.path.join(tmp, name.replace(". ", ""))
    p = subprocess.run([BIN, "simulate", "--td", "75", "--band-km", band, "--orbits", "6", "--series", prefix + ".csv",
                        "--print-interval", "0.1", "--arcs", prefix + ".arcs.csv", "--json"], capture_output=True, text=True)
    check(p.returncode == 0, f"simulate: {p.stderr}")
    open(prefix + ".json", "w").write(p.stdout)
    runs.append((name, prefix))
out = os.path.join(tmp, "fig")
os.mkdir(out)
args = ["/usr/bin/python3", os.path.join(SRC, "scripts/figures.py"), "--catalogue", cat, "--out", out, "--label", "111",
        "--band", "0.006", "--orbmaint", BIN]
for name, prefix in runs:
    args += ["--run50", f"{name}={prefix}"]
p = subprocess.run(args, capture_output=True, text=True)
check(p.returncode == 0, f"figures.py: {p.stderr}")

index = open(os.path.join(out, "index.md")).read()
pngs = sorted(f for f in os.listdir(out) if f.endswith(".png"))
# Maps: families of Isp, B and T/D (2x2 fixed pairs each on a 2x2x2 grid: 3 figures each), Figure 13,
# then 2 single-run radius figures (14, 15: the thesis's 16 is its third run's) and the 4 combined
# trajectory figures, numbered as the thesis numbers them (17-20) whatever the number of runs.
expected = [f"fig{n:02d}.png" for n in [1, 2, 3, 5, 6, 7, 9, 10, 11, 13, 14, 15, 17, 18, 19, 20]]
check(pngs == expected, f"figures {pngs}")
for f in pngs:
    size = png_size(os.path.join(out, f))
    check(size is not None and size[0] >= 1200, f"{f}: a PNG at least 1200 px wide, got {size}")
    line = index.split(f"({f})")[1].split("\n")[0] if f"({f})" in index else ""
    check(f"Thesis Figure {int(f[3:5])}" in line and "Reader should see:" in line,
          f"{f}: index.md names its thesis figure and the numbers to read")

# The plotted map data are the catalogue's.
c = read_catalogue(cat, ["actband", "dr", "eth", "status"])
actband, dr, eth, status, labels = c["actband"], c["dr"], c["eth"], c["status"], c["label"]
for f in [x for x in pngs if int(x[3:5]) <= 13]:
    data = json.load(open(os.path.join(out, f.replace(".png", ".json"))))
    for cv in data["curves"]:
        k = cv["config"]
        order = np.argsort(dr)
        ok = status[k, order] == 0
        check(labels[k] == cv["label"], f"{f}: label")
        check(cv["actband"] == actband[k, order][ok].tolist(), f"{f}: ACTBAND of {cv['label']} equals the catalogue")
        check(cv["dr"] == dr[order][ok].tolist() and cv["eth"] == eth[order][ok].tolist(), f"{f}: dr/eth")
# Legends give values, not labels: fig01 varies Isp at fixed T/D and B (in the title).
fig01 = json.load(open(os.path.join(out, "fig01.json")))
check([c["legend"].split(" (")[0] for c in fig01["curves"]] == ["Isp 500 s", "Isp 1000 s"], "fig01 legend in Isp (s)")
check("dr = 0" in fig01["dr0_note"], "fig01 says what happened to the dr = 0 column")
fig13 = json.load(open(os.path.join(out, "fig13.json")))
check("0.006 r_b (39.83 km)" in index, "Figure 13's request in r_b and km")
check(len(fig13["solutions"]) >= 1 and all(abs(s["actband"] - 0.006) < 1e-12 for s in fig13["solutions"]),
      f"fig13 marks the solutions: {len(fig13['solutions'])}")

# The plotted trajectory data are the series'.
series = list(csv.DictReader(open(runs[0][1] + ".csv")))
fig14 = json.load(open(os.path.join(out, "fig14.json")))
check(fig14["curves"][0]["y"] == [float(r["radius"]) for r in series], "fig14 radius equals the series")
check(fig14["arcs"] == list(csv.DictReader(open(runs[0][1] + ".arcs.csv"))), "fig14 shades the run's arcs")
fig19 = json.load(open(os.path.join(out, "fig19.json")))
check([c["label"] for c in fig19["curves"]] == ["Traj. A", "Traj. B", "FKT"], "fig19 (fuel) has the FKT line")
check(fig19["curves"][2]["y"] == [float(r["fkt_fuel"]) for r in series], "fig19 FKT equals the series")
check("Thesis Figure 18" in index.split("(fig18.png)")[1].split("\n")[0] and "ccentricity" in index.split("(fig18.png)")[1].split("\n")[0],
      "fig18 is the thesis's eccentricity figure")
# The eccentricity, fuel and energy figures key each run by its ordered band, ACTBAND and spacecraft.
for f in ("fig18", "fig19", "fig20"):
    keys = [cv.get("run", "") for cv in json.load(open(os.path.join(out, f + ".json")))["curves"][:2]]
    for key, (name, band) in zip(keys, (("Traj. A", "30.0"), ("Traj. B", "20.0"))):
        check(key.startswith(f"{name}: ordered band {band} km") and "ACTBAND" in key and "T/D 75" in key
              and "Isp 1000 s" in key, f"{f} key of {name}: {key!r}")

# The titles give the span the runs were asked for (6 orbits here, not the thesis's 50).
fig17 = index.split("(fig17.png)")[1].split("\n")[0]
check("over 6 orbits" in fig17 and "50 orbits" not in fig17, f"fig17 says the runs' span: {fig17!r}")

# Bad input: one line, status 2.
p = subprocess.run(args[:3] + [os.path.join(tmp, "none.h5"), "--out", out], capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.startswith("figures.py: catalogue: cannot read"), f"missing catalogue: {p.stderr!r}")

# A run that does not exist is refused before any figure is drawn; the missing --out directory is
# then not even created (it would be, with its parents, by a run that draws).
fresh = os.path.join(tmp, "fresh", "figs")
p = subprocess.run(args[:5] + [fresh] + args[6:] + ["--run50", "C=" + os.path.join(tmp, "no-such-run")],
                   capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.startswith("figures.py: run: ") and "no-such-run.csv' does not exist" in p.stderr
      and not os.path.exists(fresh), f"missing run: {p.stderr!r}, {os.path.exists(fresh)}")
# Files that are not a simulate run: one line each, nothing written.
import shutil
bad_runs = {"notjson": ("x", None), "lookup": ('{"solutions": []}', None), "arcs": (None, "arcs")}
for tag, (json_text, series_from) in bad_runs.items():
    prefix = os.path.join(tmp, "bad-" + tag)
    shutil.copy(runs[0][1] + (".arcs.csv" if series_from == "arcs" else ".csv"), prefix + ".csv")
    if json_text is None:
        shutil.copy(runs[0][1] + ".json", prefix + ".json")
    else:
        open(prefix + ".json", "w").write(json_text)
    p = subprocess.run(args[:5] + [fresh] + args[6:] + ["--run50", "B=" + prefix], capture_output=True, text=True)
    check(p.returncode == 2 and p.stderr.startswith("figures.py: run: 'B': ") and p.stderr.count("\n") == 1
          and not os.path.exists(fresh), f"a bad run ({tag}): {p.returncode} {p.stderr!r}")
# Runs of one set with different spans share their plots: refused, nothing written.
short = os.path.join(tmp, "short")
p = subprocess.run([BIN, "simulate", "--td", "75", "--band-km", "30", "--orbits", "3", "--series", short + ".csv",
                    "--print-interval", "0.1", "--json"], capture_output=True, text=True)
open(short + ".json", "w").write(p.stdout)
p = subprocess.run(args[:5] + [fresh] + args[6:] + ["--run100", "A=" + runs[0][1], "--run100", "S=" + short],
                   capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.startswith("figures.py: --run100: its runs cover different spans (3, 6 orbits)")
      and p.stderr.count("\n") == 1 and not os.path.exists(fresh), f"mixed spans: {p.returncode} {p.stderr!r}")
# Input that only orbmaint can refuse (the lookup of Figure 13, drawn after the maps), and an
# orbmaint that cannot be run: one line, status 2, and still nothing written.
for extra, said in ((["--band", "-1"], "figures.py: orbmaint lookup failed: orbmaint: --band: "),
                    (["--orbmaint", os.path.join(tmp, "no-such-binary")], "figures.py: orbmaint: cannot run ")):
    p = subprocess.run(args[:5] + [fresh] + args[6:] + extra, capture_output=True, text=True)
    check(p.returncode == 2 and p.stderr.startswith(said) and p.stderr.count("\n") == 1 and not os.path.exists(fresh),
          f"{extra}: {p.returncode} {p.stderr!r}, {os.path.exists(fresh)}")

p = subprocess.run(args[:2] + ["--out", out], capture_output=True, text=True)
check(p.returncode == 2 and p.stderr == "figures.py: the following arguments are required: --catalogue\n",
      f"missing flag: {p.stderr!r}")

# Mission figures (scripts/mission_figures.py) from the small mission catalogue (horizons 50/100/200,
# dry mass 0.5, settle window 60). Their numbers are checked against the catalogue, which computes
# each point on its own path (one run seen at every horizon), not against the script's simulate calls.
mcat = os.path.join(tmp, "mission.h5")
p = subprocess.run([BIN, "catalogue", "--config", os.path.join(SRC, "tests/data/mission-catalogue.json"), "--out", mcat,
                    "--quiet"], capture_output=True, text=True)
check(p.returncode == 0, f"mission catalogue: {p.stderr}")
m = read_catalogue(mcat, ["actband", "status", "settled_actband", "exhausted_orbit", "band_km", "dr", "horizon"])
mlabels = m["label"]
mission = {}
for label in ("112", "111"):  # 112 (Isp 1000 s) settles at one band; 111 (Isp 100 s) spends its propellant
    mout = os.path.join(tmp, "mission" + label)
    os.mkdir(mout)
    margs = ["/usr/bin/python3", os.path.join(SRC, "scripts/mission_figures.py"), "--catalogue", mcat, "--out", mout,
             "--label", label, "--band", "0.006", "--orbmaint", BIN]
    p = subprocess.run(margs, capture_output=True, text=True)
    check(p.returncode == 0, f"mission_figures.py: {p.stderr}")
    mindex = open(os.path.join(mout, "index.md")).read()
    for f in ("mission01", "mission02", "mission03"):
        size = png_size(os.path.join(mout, f + ".png"))
        check(size is not None and size[0] >= 1280, f"{f}: a PNG at least 1280 px wide, got {size}")
        check(f"({f}.png): Mission figure" in mindex and mindex.split(f"({f}.png)")[1].split("\n")[0].count(
            "Reader should see:") == 1, f"{f}: index entry with the numbers to read")
    mission[label] = {f: json.load(open(os.path.join(mout, f + ".json"))) for f in ("mission01", "mission02", "mission03")}

k = mlabels.index("112")
order = np.argsort(m["band_km"])
d = mission["112"]["mission02"]
check(d["ordered_band_km"] == m["band_km"][order].tolist(), "mission02 ordered bands")
check(d["first_actband"] == [float(v) if s == 0 else None for v, s in zip(m["actband"][k, order, 0], m["status"][k, order, 0])],
      "mission02 (a) is the catalogue's first-horizon ACTBAND")
late = [float(st) if np.isfinite(st) else (float(v) if s == 0 else None)
        for st, v, s in zip(m["settled_actband"][k, order], m["actband"][k, order, -1], m["status"][k, order, -1])]
check(d["late_actband"] == late and sum(d["settled"]) == int(np.isfinite(m["settled_actband"][k]).sum()) >= 1,
      f"mission02 (b) is the catalogue's settled band, else its last-horizon band: {d['late_actband']}")
d = mission["112"]["mission01"]
lk = subprocess.run([BIN, "lookup", "--catalogue", mcat, "--label", "112", "--band", "0.006", "--json"],
                    capture_output=True, text=True)
sols = json.loads(lk.stdout)["solutions"]
check(len(d["solutions"]) == len(sols) >= 1 and [s["dr"] for s in d["solutions"]] == [s["dr"] for s in sols],
      "mission01 draws the lookup's solutions")
check(d["horizons"] == m["horizon"].tolist() and all(
    len(s["actband"]) == 3 and s["actband"] == sorted(s["actband"]) for s in d["solutions"]),
      "mission01: one band per horizon, never decreasing with the horizon")
k = mlabels.index("111")
d = mission["111"]["mission03"]
pos = [j for j in np.argsort(m["dr"]) if m["dr"][j] > 0]
check([r["dr"] for r in d["points"]] == [float(m["dr"][j]) for j in pos], "mission03: one point per dr > 0")
check([r["exhausted_orbit"] for r in d["points"]] == [float(m["exhausted_orbit"][k, j]) for j in pos]
      and all(np.isfinite(m["exhausted_orbit"][k, j]) for j in pos),
      f"mission03 exhaustion orbits equal the catalogue's: {[r['exhausted_orbit'] for r in d['points']]}")
check(all(r["lifetime_orbits"] == r["exhausted_orbit"] and r["status"] == "propellant_exhausted" for r in d["points"]),
      "mission03: an exhausted run's lifetime is its exhaustion orbit")

p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts/mission_figures.py"), "--catalogue", cat, "--out",
                    tmp, "--orbmaint", BIN], capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.count("\n") == 1 and "has no horizon dimension" in p.stderr,
      f"a catalogue without horizons: {p.stderr!r}")
p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts/mission_figures.py"), "--catalogue", mcat, "--out",
                    tmp, "--label", "111", "--dry-mass", "1.5", "--orbmaint", BIN], capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.startswith("mission_figures.py: dry-mass:") and not os.path.exists(
    os.path.join(tmp, "mission01.png")), f"a dry mass >= m0: {p.stderr!r}")
# A settle window that only simulate refuses, for the last figure: the first two are not written either.
mfresh = os.path.join(tmp, "mfresh")
p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts/mission_figures.py"), "--catalogue", mcat, "--out",
                    mfresh, "--label", "111", "--settle-window", "1e9", "--orbmaint", BIN], capture_output=True, text=True)
check(p.returncode == 2 and p.stderr.startswith("mission_figures.py: orbmaint simulate failed: ") and
      not os.path.exists(mfresh), f"a settle window simulate refuses: {p.stderr!r}")

finish()
