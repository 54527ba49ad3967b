#!/usr/bin/python3
"""Figures of Gardner (1994) Appendix E from orbmaint's own outputs.

    figures.py --catalogue CAT.h5 --out DIR [--label 234] [--band 0.0086]
               [--run50 "Traj. 1=PREFIX" ...] [--run100 "Traj. 1=PREFIX" ...]

From the catalogue: the map families (thesis Figures 1-12: ACTBAND versus dr (a) and versus E_th (b),
varying Isp, B or T/D with the other two fixed) and the map of one configuration with the
requested band's solutions marked (Figure 13). From `orbmaint simulate --series PREFIX.csv --arcs
PREFIX.arcs.csv` runs: radius per trajectory and combined, eccentricity, fuel against the FKT and
specific energy of the --run50 set (Figures 14-20; the thesis's runs are 50 orbits) and of the
--run100 set (21-24; 100 orbits), titled with the span the runs were asked for, with burn and slide
arcs shaded. A run PREFIX also needs PREFIX.json (`simulate --json`) for its ordered band, r_th and
spacecraft. Every figure's plotted data are written beside it as JSON (figNN.json), and index.md
says for each figure which thesis figure it reproduces, what it shows and the numbers to read on it.
Uses matplotlib and h5py from Debian.
"""
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figlib  # noqa: E402
from figlib import plt  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.ticker  # noqa: E402

S = figlib.Script("figures.py")
fail = S.fail


def load_catalogue(path):
    try:
        c = figlib.read_catalogue(path, ["td", "bbar", "pbar", "band_km", "dr", "eth", "actband", "fuel", "status"])
    except (OSError, KeyError):
        fail(f"catalogue: cannot read '{path}' as an orbmaint catalogue")
    c["r_b_km"] = float(c["attrs"]["r_b_km"])
    # Physical values of each configuration, with the catalogue's own conversions.
    c["bbar_per_b"] = c["run_config"].get("bbar_per_b_kg_m2", 2.403901513e4 / 150.0)
    c["pbar_isp"] = c["run_config"].get("pbar_times_isp_s", 790.2309754)
    c["b_kg_m2"] = c["bbar"] / c["bbar_per_b"]
    c["isp_s"] = c["pbar_isp"] / c["pbar"]
    return c


def index_of(c, i, j, k):
    return (i * c["n"][1] + j) * c["n"][2] + k


def values_text(td=None, b=None, isp=None):
    parts = []
    if td is not None:
        parts.append(f"T/D {td:g}")
    if b is not None:
        parts.append(f"B {b:.0f} kg/m$^2$")
    if isp is not None:
        parts.append(f"Isp {isp:.0f} s")
    return ", ".join(parts)


def config_text(c, k, skip=None):
    v = {"T/D": c["td"][k], "B": c["b_kg_m2"][k], "Isp": c["isp_s"][k]}
    return values_text(*(None if name == skip else v[name] for name in ("T/D", "B", "Isp")))


def curve(c, config):
    """ACTBAND along the band axis, ok points only, sorted by dr."""
    order = np.argsort(c["dr"])
    ok = c["status"][config, order] == 0
    return {"dr": c["dr"][order][ok].tolist(), "eth": c["eth"][order][ok].tolist(),
            "actband": c["actband"][config, order][ok].tolist()}


def km_axes(ax, c, dr_axis):
    """km on the right (actual band) and, on a dr axis, the ordered band b = 2 dr r_b in km on top."""
    rb = c["r_b_km"]
    sec = ax.secondary_yaxis("right", functions=(lambda y: y * rb, lambda k: k / rb))
    sec.set_ylabel("actual band (km)")
    if dr_axis:
        top = ax.secondary_xaxis("top", functions=(lambda d: 2 * d * rb, lambda b: b / (2 * rb)))
        top.set_xlabel("ordered band b = 2 dr r_b (km)")


def dr0_note(c, configs):
    """The dr = 0 column (ordered band 0 km) is the FKT circle: ill-conditioned, so not a map value."""
    zero = np.where(c["dr"] == 0.0)[0]
    if len(zero) == 0:
        return ""
    bad = sum(int(c["status"][k, zero[0]] != 0) for k in configs)
    if bad == len(configs):
        return "dr = 0 (ordered band 0 km) not drawn: ill-conditioned there (the FKT circle)"
    return f"dr = 0 drawn where well-conditioned ({len(configs) - bad} of {len(configs)} curves)"


def map_pair(c, configs, title, label_of, name, source, shows, see, marks=None, band=None):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5.0))
    data = {"figure": name, "curves": []}
    for config in configs:
        cv = curve(c, config)
        lab = label_of(config)
        a.plot(cv["dr"], cv["actband"], "o-", ms=3, label=lab)
        b.plot(cv["eth"], cv["actband"], "o-", ms=3, label=lab)
        data["curves"].append({"label": c["label"][config], "legend": lab, "config": int(config), **cv})
    if band is not None:
        for ax in (a, b):
            ax.axhline(band, color="grey", ls=":", lw=1.2,
                       label=f"requested {band:g} r_b = {band * c['r_b_km']:.2f} km")
    if marks:
        for m, color in zip(marks, ("tab:red", "tab:purple", "tab:brown", "k", "tab:olive")):
            lab = (f"dr {m['dr']:.6f}: ordered band {2 * m['dr'] * c['r_b_km']:.1f} km, fuel {m['fuel']:.5f} m_b"
                   + (" (least fuel)" if m.get("most_fuel_efficient") else ""))
            a.plot([m["dr"]], [m["actband"]], "*", color=color, ms=13, mec="k", mew=0.5, label=lab, zorder=5)
            b.plot([m["eth"]], [m["actband"]], "*", color=color, ms=13, mec="k", mew=0.5, zorder=5)
        data["solutions"] = marks
    a.set_xlabel("orbital decay dr (r_b)")
    b.set_xlabel("thrust cut-off energy E_th (mu/r_b)")
    for ax in (a, b):  # long tick labels
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
    for ax, tag in ((a, "a"), (b, "b")):
        ax.set_ylabel("actual band ACTBAND (r_b)")
        ax.set_title(f"({tag})", loc="left")
        ax.grid(True, alpha=0.3)
        km_axes(ax, c, ax is a)
    note = dr0_note(c, configs)
    fig.suptitle(f"{source}: {title}" + (f"\n{note}" if note else ""), fontsize=11)
    if marks:
        fig.legend(*a.get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=8, frameon=False)
        fig.tight_layout(rect=(0, 0.14, 1, 1))
    else:
        a.legend(loc="upper left")
        fig.tight_layout()
    data["dr0_note"] = note
    S.save(fig, name, data, source, shows + (f" {note}." if note else ""), see)


def families(c):
    """Figures 1-12: vary one of Isp, B, T/D; the other two fixed at up to four index pairs."""
    nt, nb, npb = c["n"]

    def pairs(n1, n2):
        cand = [((n1 - 1) // 2, (n2 - 1) // 2), (0, 0), (n1 - 1, n2 - 1), (0, n2 - 1)]
        seen = []
        for p in cand:
            if p not in seen:
                seen.append(p)
        return seen[:4]

    specs = [("Isp", lambda p, v: index_of(c, p[0], p[1], v), pairs(nt, nb), npb, 1),
             ("B", lambda p, v: index_of(c, p[0], v, p[1]), pairs(nt, npb), nb, 5),
             ("T/D", lambda p, v: index_of(c, v, p[0], p[1]), pairs(nb, npb), nt, 9)]
    for varied, idx, fixed_pairs, n_var, fig_no in specs:
        for p in fixed_pairs:
            configs = [idx(p, v) for v in range(n_var)]
            fixed = config_text(c, configs[0], skip=varied)
            label_of = (lambda k, varied=varied: f"{config_text(c, k).split(', ')[('T/D', 'B', 'Isp').index(varied)]}"
                        f" ({c['label'][k]})")
            largest = max((max(curve(c, k)["actband"], default=0.0), k) for k in configs)
            map_pair(c, configs, f"{varied} varied; {fixed}", label_of, f"fig{fig_no:02d}",
                     f"Thesis Figure {fig_no}a/b",
                     f"ACTBAND against dr (a) and E_th (b) for {varied} varied at {fixed} (configurations "
                     f"{', '.join(c['label'][k] for k in configs)}).",
                     f"one curve per {varied} value, ACTBAND rising with dr; the widest band on the figure is "
                     f"{largest[0]:.5f} r_b ({largest[0] * c['r_b_km']:.1f} km, {label_of(largest[1])}).")
            fig_no += 1


def lookup_marks(binary, catalogue, label, band):
    return S.orbmaint_json(binary, ["lookup", "--catalogue", catalogue, "--label", label, "--band", repr(band),
                                    "--json"])["solutions"]


# What the figures read of a run: its series' columns, its arcs' columns, its JSON's keys.
SERIES_COLUMNS = ("orbit", "radius", "ecc", "fuel", "fkt_fuel", "energy")
ARCS_COLUMNS = ("orbit_begin", "orbit_end", "mode")
RUN_KEYS = ("inputs", "resolved", "actband", "r_min", "r_max", "burns", "slides", "fuel", "fuel_over_fkt")


def read_run(name, prefix):
    """A simulate run, PREFIX.csv (--series), PREFIX.json (--json) and PREFIX.arcs.csv (--arcs, if
    there), checked to be one: anything else is a one-line error before any figure is drawn."""
    for ext in (".csv", ".json"):
        if not os.path.exists(prefix + ext):
            fail(f"run: '{prefix}{ext}' does not exist (a run needs --series PREFIX.csv and --json > PREFIX.json)")
    try:
        with open(prefix + ".csv") as fh:
            series = list(csv.DictReader(fh))
        missing = [k for k in SERIES_COLUMNS if not series or k not in series[0]]
        if missing:
            raise ValueError(f"{prefix}.csv has no {', '.join(missing)} column (not a --series file?)")
        try:
            col = {k: [float(r[k]) for r in series] for k in series[0]}
        except (TypeError, ValueError):
            raise ValueError(f"{prefix}.csv has a row that is not numbers (cut short?)") from None
        arcs = []
        if os.path.exists(prefix + ".arcs.csv"):
            with open(prefix + ".arcs.csv") as fh:
                arcs = list(csv.DictReader(fh))
            for a in arcs:
                if any(k not in a for k in ARCS_COLUMNS) or a["mode"] not in ("burn", "slide"):
                    raise ValueError(f"{prefix}.arcs.csv is not an --arcs file (columns {', '.join(ARCS_COLUMNS)}; "
                                     "mode burn or slide)")
                try:
                    float(a["orbit_begin"]), float(a["orbit_end"])
                except (TypeError, ValueError):
                    raise ValueError(f"{prefix}.arcs.csv has a row whose orbits are not numbers") from None
        with open(prefix + ".json") as fh:
            try:
                run = json.load(fh)
            except json.JSONDecodeError as e:
                raise ValueError(f"{prefix}.json is not JSON ({e})") from None
        if (not isinstance(run, dict) or any(k not in run for k in RUN_KEYS) or not isinstance(run["inputs"], dict)
                or not isinstance(run["inputs"].get("orbits"), (int, float))):
            raise ValueError(f"{prefix}.json is not the --json output of orbmaint simulate")
    except (OSError, ValueError, TypeError) as e:  # json.JSONDecodeError is a ValueError
        fail(f"run: '{name}': {e}")
    return {"name": name, "col": col, "arcs": arcs, "run": run}


BURN, SLIDE = "tab:red", "tab:orange"


def shade(ax, arcs):
    """Burn and slide arcs as spans, each also as a solid strip along the bottom so short slides show."""
    for a in arcs:
        color = BURN if a["mode"] == "burn" else SLIDE
        x0, x1 = float(a["orbit_begin"]), float(a["orbit_end"])
        ax.axvspan(x0, x1, color=color, alpha=0.18 if a["mode"] == "burn" else 0.35, lw=0)
        ax.axvspan(x0, x1, ymin=0.0, ymax=0.035, color=color, alpha=0.9, lw=0)


def shading_handles(arcs):
    modes = sorted({a["mode"] for a in arcs})
    return [matplotlib.patches.Patch(color=BURN if m == "burn" else SLIDE, alpha=0.5, label=f"{m} arcs") for m in modes]


def run_text(c, r, sep=" "):
    inp, res = r["run"]["inputs"], r["run"]["resolved"]
    b = inp["bbar"] / c["bbar_per_b"]
    isp = c["pbar_isp"] / inp["pbar"]
    band_km = 2 * res["dr"] * res["rb_km"]
    act_km = r["run"]["actband"] * res["rb_km"]
    return (f"{r['name']}: ordered band {band_km:.1f} km (dr {res['dr']:.6f}), ACTBAND {act_km:.1f} km;"
            f"{sep}{values_text(inp['td'], b, isp)}")


def radius_panel(ax, c, r):
    res = r["run"]["resolved"]
    rb = res["rb_km"]
    shade(ax, r["arcs"])
    ax.plot(r["col"]["orbit"], r["col"]["radius"], lw=0.8, color="tab:blue", label="radius")
    r0 = res.get("r0", 1.0)
    ax.axhline(res["r_th"], color="tab:red", ls="--", lw=1, label=f"r_th = r_0 - dr = {res['r_th']:.6f} r_b")
    ax.axhline(r0 + res["dr"], color="grey", ls=":", lw=1.2, label="ordered band limits r_0 -/+ dr")
    ax.axhline(r0 - res["dr"], color="grey", ls=":", lw=1.2)
    ax.set_ylabel("radius (r_b)")
    sec = ax.secondary_yaxis("right", functions=(lambda y: (y - 1.0) * rb, lambda k: 1.0 + k / rb))
    sec.set_ylabel("r - r_b (km)")
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    handles += shading_handles(r["arcs"])
    return handles, labels + [h.get_label() for h in shading_handles(r["arcs"])]


def bottom_legend(fig, handles, labels, rect_top=1.0):
    """The key below the plot, where it hides no part of the trajectory."""
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.09, 1, rect_top))


def trajectory_figures(c, runs, first_fig, orbits_text):
    """Radius per run and per panel, eccentricity, fuel vs FKT, energy (first_fig 14: Figures 14-20)."""
    # The thesis draws three trajectories: Figures 14-16 one radius each, 17-20 all of them (21-24 for
    # 100 orbits). The numbers follow the thesis whatever the number of runs: a fourth run's own
    # radius figure is fig16a, and the combined figures always start at 17.
    n = first_fig
    if first_fig == 14:  # one radius figure per trajectory, then all of them
        for i, r in enumerate(runs):
            name = f"fig{14 + i:02d}" if i < 3 else f"fig16{chr(ord('a') + i - 3)}"
            source = f"Thesis Figure {14 + i}" if i < 3 else "Thesis Figures 14-16 (one per trajectory; the thesis has three)"
            fig, ax = plt.subplots(figsize=(8, 5.2))
            handles, labels = radius_panel(ax, c, r)
            ax.set(xlabel="orbit", title=f"{source.split(' (')[0]}: radius over {orbits_text}, " + run_text(c, r, "\n"))
            bottom_legend(fig, handles, labels)
            res = r["run"]["resolved"]
            S.save(fig, name, {"figure": name, "curves": [
                {"label": r["name"], "x": r["col"]["orbit"], "y": r["col"]["radius"]}], "arcs": r["arcs"],
                "r_th": res["r_th"], "dr": res["dr"]},
                source, f"Orbit radius of {r['name']} over {orbits_text} with r_th, the ordered band "
                "limits and the burn and slide arcs shaded.",
                f"{run_text(c, r)}; {r['run']['burns']} burns, {r['run']['slides']} slides; the radius stays between "
                f"{r['run']['r_min']:.6f} and {r['run']['r_max']:.6f} r_b.")
        n = 17
    plots = [("radius", "radius (r_b)", "orbit radius"), ("ecc", "eccentricity", "eccentricity"),
             ("fuel", "fuel burned (m_b)", "fuel burned, with the forced Keplerian trajectory"),
             ("energy", "specific energy (mu/r_b)", "specific energy")]
    if first_fig == 21:
        plots = [plots[0], plots[3], plots[1], plots[2]]  # the thesis's order for the 100-orbit set
    names = ", ".join(r["name"] for r in runs)
    for key, ylabel, what in plots:
        curves = [{"label": r["name"], "x": r["col"]["orbit"], "y": r["col"][key]} for r in runs]
        if key == "radius":  # overlaid radii are unreadable: one panel per trajectory
            fig, axes = plt.subplots(len(runs), 1, figsize=(8, 2.4 * len(runs) + 1.2), sharex=True, squeeze=False)
            handles, labels = [], []
            for ax, r in zip(axes[:, 0], runs):
                h, lab = radius_panel(ax, c, r)
                handles, labels = (handles, labels) if len(handles) >= len(h) else (h, lab)
                ax.set_title(run_text(c, r), fontsize=8.5)
            axes[-1, 0].set_xlabel("orbit")
            fig.suptitle(f"Thesis Figure {n}: orbit radius of {names} over {orbits_text}, one panel each", fontsize=11)
            labels = [x.split(" = 0.")[0] if x.startswith("r_th") else x for x in labels]  # r_th differs per panel
            see = "; ".join(f"{r['name']} between {r['run']['r_min']:.5f} and {r['run']['r_max']:.5f} r_b" for r in runs)
        else:
            fig, ax = plt.subplots(figsize=(8, 4.6 + 0.22 * len(runs)))
            for cv, r in zip(curves, runs):
                ax.plot(cv["x"], cv["y"], lw=0.9, label=run_text(c, r))
                cv["run"] = run_text(c, r)
            if key == "fuel":
                col = runs[0]["col"]
                ax.plot(col["orbit"], col["fkt_fuel"], "k--", lw=1, label="FKT (forced Keplerian trajectory)")
                curves.append({"label": "FKT", "x": col["orbit"], "y": col["fkt_fuel"]})
                see = "; ".join(f"{r['name']} {r['run']['fuel']:.5f} m_b ({r['run']['fuel_over_fkt']:.2f} x FKT)"
                                for r in runs) + f" after {orbits_text}"
            else:
                see = "; ".join(f"{r['name']} ends at {r['col'][key][-1]:.6g}" for r in runs)
            see = "; ".join(run_text(c, r) for r in runs) + "; " + see
            ax.set(xlabel="orbit", ylabel=ylabel, title=f"Thesis Figure {n}: {what} over {orbits_text}")
            ax.grid(True, alpha=0.3)
            handles, labels = ax.get_legend_handles_labels()
        if key == "radius":
            bottom_legend(fig, handles, labels, rect_top=0.97)
        else:  # one run per key line, below the axes, where it covers no curve
            fig.legend(handles, labels, loc="lower center", ncol=1, fontsize=8, frameon=False)
            fig.tight_layout(rect=(0, 0.045 * len(labels) + 0.02, 1, 1))
        S.save(fig, f"fig{n:02d}", {"figure": f"fig{n:02d}", "curves": curves}, f"Thesis Figure {n}",
               f"{what[0].upper() + what[1:]} of {names} over {orbits_text}.", see + ".")
        n += 1


def main():
    ap = S.parser(__doc__.split("\n\n")[0])
    ap.add_argument("--catalogue", required=True, help="catalogue HDF5 from orbmaint catalogue")
    ap.add_argument("--out", required=True, help="directory for the PNG, JSON and index.md files (created if missing)")
    ap.add_argument("--label", default="234", help="configuration of the Figure 13 map [234]")
    ap.add_argument("--band", type=float, default=0.0086, help="requested band marked on Figure 13, r_b [0.0086]")
    ap.add_argument("--orbmaint", default="build/release/orbmaint", help="orbmaint binary, for the lookup [build/release/orbmaint]")
    ap.add_argument("--run50", action="append", default=[],
                    help="NAME=PREFIX of a simulate run for Figures 14-20 (the thesis's: 50 orbits)")
    ap.add_argument("--run100", action="append", default=[],
                    help="NAME=PREFIX of a simulate run for Figures 21-24 (the thesis's: 100 orbits)")
    a = ap.parse_args()
    S.set_out(a.out)
    c = load_catalogue(a.catalogue)
    if a.label not in c["label"]:
        fail(f"label: '{a.label}' is not a configuration of the catalogue")
    run_sets = []  # every input is read before the first figure is drawn, so bad input draws none
    for flag, opt, first in (("--run50", a.run50, 14), ("--run100", a.run100, 21)):
        runs = []
        for item in opt:
            if "=" not in item:
                fail(f"run: '{item}' must be NAME=PREFIX")
            runs.append(read_run(*item.split("=", 1)))
        # The titles say the span the runs were asked for (the thesis's are 50 and 100 orbits); the
        # runs of one set share their plots, so they must share their span.
        spans = sorted({float(r["run"]["inputs"].get("orbits", float("nan"))) for r in runs})
        if len(spans) > 1:
            fail(f"{flag}: its runs cover different spans ({', '.join(f'{x:g}' for x in spans)} orbits); "
                 "the runs of one set are plotted together: give them one span")
        run_sets.append((runs, first, f"{spans[0]:g} orbits" if spans else ""))
    families(c)
    marks = lookup_marks(a.orbmaint, a.catalogue, a.label, a.band)
    k = c["label"].index(a.label)
    least = [m for m in marks if m.get("most_fuel_efficient")]
    map_pair(c, [k], f"the map of configuration {a.label} ({config_text(c, k)}) and the request "
             f"{a.band:g} r_b = {a.band * c['r_b_km']:.2f} km", lambda j: f"configuration {c['label'][j]}", "fig13",
             "Thesis Figure 13a/b",
             f"The multi-valued map of configuration {a.label} with the requested band {a.band:g} r_b "
             f"({a.band * c['r_b_km']:.2f} km) and its {len(marks)} solutions (stars, each with its ordered band and fuel).",
             "; ".join(f"dr {m['dr']:.6f} (ordered band {2 * m['dr'] * c['r_b_km']:.1f} km), fuel {m['fuel']:.5f} m_b"
                       for m in marks)
             + (f"; the least fuel at ordered band {2 * least[0]['dr'] * c['r_b_km']:.1f} km" if least else ""),
             marks=marks, band=a.band)
    for runs, first, text in run_sets:
        if runs:
            trajectory_figures(c, runs, first, text)
    S.write_index("orbmaint figures",
                  f"From `{a.catalogue}` and the simulate runs. Each PNG has its plotted data beside it as JSON. "
                  "The thesis does not print which fixed T/D, B or Isp its Figures 1-12 use; orbmaint draws the "
                  "centre of the grid and three corners for each family. Every figure names the thesis figure it "
                  "reproduces in its title.")


if __name__ == "__main__":
    main()
