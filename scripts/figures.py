#!/usr/bin/python3
"""Figures of Gardner (1994) Appendix E from orbmaint's own outputs.

    figures.py --catalogue CAT.h5 --out DIR [--label 234] [--band 0.0086]
               [--run50 "Traj. 1=PREFIX" ...] [--run100 "Traj. 1=PREFIX" ...]

From the catalogue: the map families (thesis Figures 1-12: ACTBAND versus dr (a) and versus E_th (b),
varying Isp, B or T/D with the other two fixed) and the map of one configuration with the
requested band's solutions marked (Figure 13). From `orbmaint simulate --series PREFIX.csv --arcs
PREFIX.arcs.csv` runs: radius per trajectory and combined, eccentricity, fuel against the FKT and
specific energy over 50 orbits (Figures 14-20) and over 100 orbits (21-24), with burn and slide
arcs shaded. Every figure's plotted data are written beside it as JSON (figNN.json), and
index.md lists the figures with captions. Uses matplotlib and h5py from Debian.
"""
import argparse
import csv
import json
import os
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "legend.fontsize": 8})


def fail(msg):
    print(f"figures.py: {msg}", file=sys.stderr)
    sys.exit(2)


def load_catalogue(path):
    try:
        f = h5py.File(path, "r")
    except OSError:
        fail(f"catalogue: cannot read '{path}' as HDF5")
    with f:
        c = {k: f[k][()] for k in ["td", "bbar", "pbar", "band_km", "dr", "eth", "actband", "fuel", "status"]}
        c["label"] = [x.decode() if isinstance(x, bytes) else str(x) for x in f["label"][()]]
        c["r_b_km"] = float(f.attrs["r_b_km"])
        c["config_json"] = json.loads(f.attrs["config_json"])
    grid = c["config_json"]["grid"]
    c["n"] = (len(grid["td"]), len(grid["bbar"]), len(grid["pbar"]))
    return c


def index_of(c, i, j, k):
    return (i * c["n"][1] + j) * c["n"][2] + k


def curve(c, config):
    """ACTBAND along the band axis, ok points only, sorted by dr."""
    order = np.argsort(c["dr"])
    ok = c["status"][config, order] == 0
    return {"dr": c["dr"][order][ok].tolist(), "eth": c["eth"][order][ok].tolist(),
            "actband": c["actband"][config, order][ok].tolist()}


def secondary_km(ax, r_b_km):
    sec = ax.secondary_yaxis("right", functions=(lambda y: y * r_b_km, lambda k: k / r_b_km))
    sec.set_ylabel("actual band (km)")


def save(fig, out, name, data, caption, index):
    png = os.path.join(out, name + ".png")
    fig.savefig(png)
    plt.close(fig)
    with open(os.path.join(out, name + ".json"), "w") as fh:
        json.dump(data, fh)
    index.append((name, caption))


def map_pair(c, configs, title, out, name, caption, index, marks=None, band=None):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=100)
    data = {"figure": name, "curves": []}
    for config in configs:
        cv = curve(c, config)
        lab = c["label"][config]
        a.plot(cv["dr"], cv["actband"], "o-", ms=3, label=lab)
        b.plot(cv["eth"], cv["actband"], "o-", ms=3, label=lab)
        data["curves"].append({"label": lab, "config": int(config), **cv})
    if band is not None:
        for ax in (a, b):
            ax.axhline(band, color="grey", ls=":", lw=1, label=f"requested {band:g}")
    if marks:
        a.plot([m["dr"] for m in marks], [m["actband"] for m in marks], "r*", ms=11, label="solutions")
        b.plot([m["eth"] for m in marks], [m["actband"] for m in marks], "r*", ms=11)
        best = [m for m in marks if m.get("most_fuel_efficient")]
        for m in best:
            a.annotate("least fuel", (m["dr"], m["actband"]), textcoords="offset points", xytext=(6, -12), fontsize=8)
        data["solutions"] = marks
    a.set_xlabel("orbital decay dr (r_b)")
    b.set_xlabel("thrust cut-off energy E_th (mu/r_b)")
    b.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))  # E_th labels are long
    for ax, tag in ((a, "a"), (b, "b")):
        ax.set_ylabel("actual band ACTBAND (r_b)")
        ax.set_title(f"{title} ({tag})")
        ax.grid(True, alpha=0.3)
        secondary_km(ax, c["r_b_km"])
    a.legend(title="configuration")
    fig.tight_layout()
    save(fig, out, name, data, caption, index)


def families(c, out, index):
    """Figures 1-12: vary one of Isp, B, T/D; the other two fixed at up to four index pairs."""
    nt, nb, npb = c["n"]

    def pairs(n1, n2):
        cand = [((n1 - 1) // 2, (n2 - 1) // 2), (0, 0), (n1 - 1, n2 - 1), (0, n2 - 1)]
        seen = []
        for p in cand:
            if p not in seen:
                seen.append(p)
        return seen[:4]

    fig_no = 1
    specs = [("Isp", lambda p, v: index_of(c, p[0], p[1], v), pairs(nt, nb), npb, "T/D index %d, B index %d"),
             ("B", lambda p, v: index_of(c, p[0], v, p[1]), pairs(nt, npb), nb, "T/D index %d, Isp index %d"),
             ("T/D", lambda p, v: index_of(c, v, p[0], p[1]), pairs(nb, npb), nt, "B index %d, Isp index %d")]
    first = {"Isp": 1, "B": 5, "T/D": 9}
    for varied, idx, fixed_pairs, n_var, fixed_text in specs:
        fig_no = first[varied]
        for p in fixed_pairs:
            configs = [idx(p, v) for v in range(n_var)]
            fixed = fixed_text % (p[0] + 1, p[1] + 1)
            name = f"fig{fig_no:02d}"
            map_pair(c, configs, f"Varying {varied}, {fixed}", out, name,
                     f"Thesis Figure {fig_no}a/b: ACTBAND versus dr (a) and E_th (b), {varied} varied, {fixed} "
                     f"(configurations {', '.join(c['label'][k] for k in configs)}).", index)
            fig_no += 1


def lookup_marks(binary, catalogue, label, band):
    import subprocess
    p = subprocess.run([binary, "lookup", "--catalogue", catalogue, "--label", label, "--band", repr(band), "--json"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"lookup failed: {p.stderr.strip()}")
    return json.loads(p.stdout)["solutions"]


def read_run(prefix):
    series = list(csv.DictReader(open(prefix + ".csv")))
    arcs = list(csv.DictReader(open(prefix + ".arcs.csv"))) if os.path.exists(prefix + ".arcs.csv") else []
    col = {k: [float(r[k]) for r in series] for k in series[0]}
    return col, arcs


def shade(ax, arcs):
    for a in arcs:
        ax.axvspan(float(a["orbit_begin"]), float(a["orbit_end"]),
                   color="tab:red" if a["mode"] == "burn" else "tab:orange", alpha=0.15, lw=0)


def trajectory_figures(runs, first_fig, out, index, orbits_text):
    """Radius per run and combined, eccentricity, fuel vs FKT, energy (50 orbits: Figures 14-20)."""
    loaded = [(name, *read_run(prefix)) for name, prefix in runs]
    n = first_fig
    if first_fig == 14:  # one radius figure per trajectory, then combined
        for name, col, arcs in loaded:
            fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
            shade(ax, arcs)
            ax.plot(col["orbit"], col["radius"], lw=0.8, label=name)
            ax.set(xlabel="orbit", ylabel="radius (r_b)", title=f"{name}: radius ({orbits_text}; burns red, slides orange)")
            ax.grid(True, alpha=0.3)
            fig.tight_layout()
            save(fig, out, f"fig{n:02d}", {"figure": f"fig{n:02d}", "curves": [
                {"label": name, "x": col["orbit"], "y": col["radius"]}], "arcs": arcs},
                f"Thesis Figure {n}: orbit radius of {name} over {orbits_text}, thrusting arcs shaded.", index)
            n += 1
    plots = [("radius", "radius (r_b)", "orbit radius"), ("ecc", "eccentricity", "eccentricity"),
             ("fuel", "fuel burned (m_b)", "fuel burned, with the forced Keplerian trajectory"),
             ("energy", "specific energy (mu/r_b)", "specific energy")]
    if first_fig == 21:
        plots = [plots[0], plots[3], plots[1], plots[2]]  # the thesis's order for the 100-orbit set
    for key, ylabel, what in plots:
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
        curves = []
        for name, col, arcs in loaded:
            ax.plot(col["orbit"], col[key], lw=0.8, label=name)
            curves.append({"label": name, "x": col["orbit"], "y": col[key]})
        if key == "fuel":
            name, col, _ = loaded[0]
            ax.plot(col["orbit"], col["fkt_fuel"], "k--", lw=1, label="FKT")
            curves.append({"label": "FKT", "x": col["orbit"], "y": col["fkt_fuel"]})
        ax.set(xlabel="orbit", ylabel=ylabel, title=f"{what} ({orbits_text})")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        save(fig, out, f"fig{n:02d}", {"figure": f"fig{n:02d}", "curves": curves},
             f"Thesis Figure {n}: {what} of {', '.join(r[0] for r in runs)} over {orbits_text}.", index)
        n += 1


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):  # one line and status 2, like orbmaint itself
        fail(message)


def main():
    ap = OneLineParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--catalogue", required=True, help="catalogue HDF5 from orbmaint catalogue")
    ap.add_argument("--out", required=True, help="directory for the PNG, JSON and index.md files")
    ap.add_argument("--label", default="234", help="configuration of the Figure 13 map [234]")
    ap.add_argument("--band", type=float, default=0.0086, help="requested band marked on Figure 13, r_b [0.0086]")
    ap.add_argument("--orbmaint", default="build/release/orbmaint", help="orbmaint binary (for the lookup)")
    ap.add_argument("--run50", action="append", default=[], help="NAME=PREFIX of a 50-orbit simulate series")
    ap.add_argument("--run100", action="append", default=[], help="NAME=PREFIX of a 100-orbit simulate series")
    a = ap.parse_args()
    if not os.path.isdir(a.out):
        fail(f"out: '{a.out}' is not a directory")
    c = load_catalogue(a.catalogue)
    if a.label not in c["label"]:
        fail(f"label: '{a.label}' is not a configuration of the catalogue")
    index = []
    families(c, a.out, index)
    marks = lookup_marks(a.orbmaint, a.catalogue, a.label, a.band)
    map_pair(c, [c["label"].index(a.label)], f"Configuration {a.label}", a.out, "fig13",
             f"Thesis Figure 13a/b: the multi-valued map of configuration {a.label}; the requested band "
             f"{a.band:g} r_b and its {len(marks)} solutions (red stars) are marked.", index, marks=marks, band=a.band)
    for opt, first, text in ((a.run50, 14, "50 orbits"), (a.run100, 21, "100 orbits")):
        runs = []
        for item in opt:
            if "=" not in item:
                fail(f"run: '{item}' must be NAME=PREFIX")
            runs.append(tuple(item.split("=", 1)))
        if runs:
            trajectory_figures(runs, first, a.out, index, text)
    with open(os.path.join(a.out, "index.md"), "w") as fh:
        fh.write(f"# orbmaint figures\n\nFrom `{a.catalogue}`. Each PNG has its plotted data beside it as JSON. "
                 "The thesis does not print which fixed T/D, B or Isp its Figures 1-12 use; orbmaint draws the "
                 "centre of the grid and three corners for each family.\n\n")
        for name, caption in index:
            fh.write(f"- [{name}.png]({name}.png): {caption}\n")
    print(f"figures.py: wrote {len(index)} figures and index.md to {a.out}")


if __name__ == "__main__":
    main()
