#!/usr/bin/python3
"""Figures of a long mission from a catalogue with horizons and orbmaint simulate runs.

    mission_figures.py --catalogue MISSION.h5 --out DIR [--label 234] [--band 0.0086]
                       [--lookup-catalogue F.h5] [--dry-mass M] [--settle-window W]

mission01: the band against the horizon for the lookup's solutions of one configuration at one
requested band (the lookup answers from the 50-orbit map; `simulate --horizons` gives each
solution's band at every horizon of the catalogue). mission02: the configuration's map (ACTBAND
against the ordered band) at the first horizon beside the settled map (the settled band where the
band settled, else the band at the last horizon). mission03: the propellant lifetime against dr for
the configuration with a dry mass (`simulate --dry-mass`: `lifetime_orbits`, or `exhausted_orbit`
where the propellant ran out). Each PNG has its plotted data beside it as JSON and index.md says
what each shows and the numbers to read on it. Uses matplotlib and h5py from Debian.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figlib  # noqa: E402
from figlib import plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

S = figlib.Script("mission_figures.py")
fail = S.fail
MARKERS = ("tab:red", "tab:purple", "tab:brown", "k", "tab:olive", "tab:cyan")


def load_mission(path):
    try:
        c = figlib.read_catalogue(path, ["td", "bbar", "pbar", "band_km", "dr", "eth", "horizon", "actband", "status",
                                         "settled_actband"])
    except (OSError, KeyError):
        fail(f"catalogue: cannot read '{path}' as an orbmaint catalogue")
    if "horizon" not in c:
        fail(f"catalogue: '{path}' has no horizon dimension (make it from a run file with horizons)")
    c["r_b_km"] = float(c["attrs"]["r_b_km"])
    c["bbar_per_b"] = c["run_config"].get("bbar_per_b_kg_m2", 2.403901513e4 / 150.0)
    c["pbar_isp"] = c["run_config"].get("pbar_times_isp_s", 790.2309754)
    return c


def text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def run(binary, args):
    return S.orbmaint_json(binary, args)


def spacecraft_args(c, k):
    """The configuration and the catalogue's physics, so each run is the catalogue's own point."""
    a = c["attrs"]
    return ["--td", repr(float(c["td"][k])), "--bbar", repr(float(c["bbar"][k])), "--pbar", repr(float(c["pbar"][k])),
            "--alpha-deg", repr(float(a["alpha_deg"])), "--beta-bar", repr(float(a["beta_bar"])),
            "--tol", repr(float(a["tolerance"])), "--law", text(a["law"]), "--integrator", text(a["integrator"])]


def config_text(c, k):
    return (f"configuration {c['label'][k]}: T/D {c['td'][k]:g}, B {c['bbar'][k] / c['bbar_per_b']:.0f} kg/m$^2$, "
            f"Isp {c['pbar_isp'] / c['pbar'][k]:.0f} s")


def km_axis(ax, rb):
    ax.secondary_yaxis("right", functions=(lambda y: y * rb, lambda km: km / rb)).set_ylabel("actual band (km)")


def horizon_figure(c, k, binary, lookup_cat, band):
    """mission01: each 50-orbit solution's band at every horizon."""
    rb = c["r_b_km"]
    horizons = [float(h) for h in c["horizon"]]
    args = ["lookup", "--catalogue", lookup_cat, "--label", c["label"][k], "--band", repr(band), "--json"]
    if lookup_cat == S.mission_path:
        args += ["--horizon", repr(horizons[0])]
    sols = run(binary, args)["solutions"]
    fig, ax = plt.subplots(figsize=(8, 5.6))
    data = {"figure": "mission01", "label": c["label"][k], "band": band, "horizons": horizons, "solutions": []}
    see = []
    for s, color in zip(sols, MARKERS):
        out = run(binary, ["simulate"] + spacecraft_args(c, k) + [
            "--dr", repr(s["dr"]), "--eth", repr(s["eth"]), "--orbits", repr(horizons[-1]),
            "--horizons", ",".join(repr(h) for h in horizons), "--json"])
        bands = [h["actband"] for h in out["horizons"]]
        status = [h["status"] for h in out["horizons"]]
        ordered = 2 * s["dr"] * rb
        ax.plot(horizons, bands, "o-", color=color, ms=4,
                label=f"dr {s['dr']:.6f} (ordered band {ordered:.1f} km), 50-orbit fuel {s['fuel']:.5f} m_b"
                + (" (least fuel)" if s.get("most_fuel_efficient") else ""))
        data["solutions"].append({"dr": s["dr"], "eth": s["eth"], "ordered_band_km": ordered, "actband": bands,
                                  "status": status})
        see.append(f"ordered band {ordered:.1f} km: {bands[0]:.5f} r_b at {horizons[0]:g} orbits, "
                   f"{bands[-1]:.5f} r_b ({bands[-1] * rb:.1f} km) at {horizons[-1]:g}")
    ax.axhline(band, color="grey", ls=":", lw=1.2, label=f"requested {band:g} r_b = {band * rb:.2f} km")
    ax.set_xscale("log")
    ax.set_xticks(horizons)
    ax.set_xticklabels([f"{h:g}" for h in horizons])
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())  # the horizons are the only ticks
    ax.set(xlabel="horizon (orbits, log scale)", ylabel="ACTBAND over [0, horizon] (r_b)",
           title=f"Band against horizon of the {horizons[0]:g}-orbit solutions for {band:g} r_b\n{config_text(c, k)}")
    ax.grid(True, alpha=0.3)
    km_axis(ax, rb)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.045 * len(labels) + 0.02, 1, 1))
    S.save(fig, "mission01", data, "Mission figure 1",
           f"ACTBAND over [0, h] against the horizon h for the {len(sols)} settings that the {horizons[0]:g}-orbit "
           f"map gives for {band:g} r_b ({band * rb:.2f} km) in {config_text(c, k)}.",
           ("; ".join(see) if see else "no solution") + ": a setting that meets the request at the first horizon "
           "need not meet it later.")


def settled_map(c, k, band):
    """mission02: the first-horizon map beside the settled (or last-horizon) map."""
    rb = c["r_b_km"]
    order = np.argsort(c["band_km"])
    x = c["band_km"][order]
    first_ok = c["status"][k, order, 0] == 0
    first = c["actband"][k, order, 0]
    settled = c["settled_actband"][k, order] if "settled_actband" in c else np.full(len(order), np.nan)
    last_ok = c["status"][k, order, -1] == 0
    last = c["actband"][k, order, -1]
    is_settled = np.isfinite(settled)
    late = np.where(is_settled, settled, np.where(last_ok, last, np.nan))
    h0, h1 = float(c["horizon"][0]), float(c["horizon"][-1])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5.2), sharey=True)
    a.plot(x[first_ok], first[first_ok], "o-", ms=4, color="tab:blue", label=f"ACTBAND over {h0:g} orbits")
    b.plot(x[np.isfinite(late)], late[np.isfinite(late)], "-", color="tab:green", lw=1)
    b.plot(x[is_settled], late[is_settled], "o", ms=5, color="tab:green", label="settled band")
    lastonly = ~is_settled & np.isfinite(late)
    if lastonly.any():
        b.plot(x[lastonly], late[lastonly], "o", ms=5, mfc="white", color="tab:green",
               label=f"not settled: band over {h1:g} orbits")
    for ax, tag in ((a, f"(a) {h0:g} orbits"), (b, f"(b) settled, else {h1:g} orbits")):
        ax.axhline(band, color="grey", ls=":", lw=1.2, label=f"requested {band:g} r_b = {band * rb:.2f} km")
        ax.set_xlabel("ordered band b = 2 dr r_b (km)")
        ax.set_title(tag, loc="left")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=8)
    a.set_ylabel("actual band ACTBAND (r_b)")
    km_axis(b, rb)
    def km_list(mask):
        return ", ".join(f"{v:g}" for v in x[mask]) or "none"

    note = (f"not drawn (status not ok: ill-conditioned, propellant exhausted, ...): ordered bands (km) {km_list(~first_ok)} in (a), "
            f"{km_list(~np.isfinite(late))} in (b)")
    fig.suptitle(f"Mission map of {config_text(c, k)}: the first horizon beside the settled band\n{note}",
                 fontsize=11)
    fig.tight_layout()
    data = {"figure": "mission02", "label": c["label"][k], "ordered_band_km": x.tolist(),
            "first_horizon": h0, "first_actband": [float(v) if ok else None for v, ok in zip(first, first_ok)],
            "last_horizon": h1, "late_actband": [float(v) if np.isfinite(v) else None for v in late],
            "settled": is_settled.tolist()}
    widest = np.nanargmax(np.where(np.isfinite(late), late, -1.0)) if np.isfinite(late).any() else None
    see = (f"{int(is_settled.sum())} of {len(x)} ordered bands settled; the widest late band "
           f"{late[widest]:.5f} r_b ({late[widest] * rb:.1f} km) at ordered band {x[widest]:.1f} km, against "
           f"{np.nanmax(np.where(first_ok, first, np.nan)):.5f} r_b at most over {h0:g} orbits"
           if widest is not None else "no ordered band has a late band")
    S.save(fig, "mission02", data, "Mission figure 2 (thesis Figure 13 style)",
           f"ACTBAND against the ordered band of {config_text(c, k)} over {h0:g} orbits (a) and the settled band, "
           f"or the band over {h1:g} orbits where it did not settle (open circles) (b); {note}.", see + ".")


def lifetime_figure(c, k, binary, dry_mass, window):
    """mission03: orbits until the propellant is spent, per ordered band, from simulate --dry-mass."""
    rb = c["r_b_km"]
    orbits = float(c["horizon"][-1])
    order = np.argsort(c["dr"])
    rows = []
    for j in order:
        if c["dr"][j] <= 0.0:
            continue  # the FKT circle: no band to hold
        out = run(binary, ["simulate"] + spacecraft_args(c, k) + [
            "--dr", repr(float(c["dr"][j])), "--eth", repr(float(c["eth"][j])), "--orbits", repr(orbits),
            "--dry-mass", repr(dry_mass), "--settle-window", repr(window), "--json"])
        life = out.get("lifetime_orbits")
        rows.append({"dr": float(c["dr"][j]), "ordered_band_km": 2 * float(c["dr"][j]) * rb, "lifetime_orbits": life,
                     "exhausted_orbit": out.get("exhausted_orbit"), "status": out["status"],
                     "fuel_per_orbit": out.get("fuel_per_orbit")})
    fig, ax = plt.subplots(figsize=(8, 5.2))
    ex = [r for r in rows if r["exhausted_orbit"] is not None]
    est = [r for r in rows if r["exhausted_orbit"] is None and r["lifetime_orbits"] is not None]
    none = [r for r in rows if r["lifetime_orbits"] is None and r["exhausted_orbit"] is None]
    if ex:
        ax.plot([r["dr"] for r in ex], [r["exhausted_orbit"] for r in ex], "o", color="tab:red",
                label=f"propellant exhausted within {orbits:g} orbits (exhausted_orbit)")
    if est:
        ax.plot([r["dr"] for r in est], [r["lifetime_orbits"] for r in est], "s", color="tab:blue",
                label="settled: lifetime at the settled fuel rate (lifetime_orbits)")
    if none:
        ax.plot([r["dr"] for r in none], [orbits] * len(none), "^", color="grey",
                label=f"neither settled nor exhausted by {orbits:g} orbits (lifetime beyond)")
    ys = [v for r in rows for v in (r["exhausted_orbit"] or r["lifetime_orbits"],) if v] + ([orbits] if none else [])
    wide = bool(ys) and max(ys) > 10 * min(ys)  # a log axis only where the lifetimes span a decade
    if wide:
        ax.set_yscale("log")
    ax.set(xlabel="orbital decay dr (r_b)", ylabel="propellant lifetime (orbits" + (", log scale)" if wide else ")"),
           title=f"Propellant lifetime against dr, dry mass {dry_mass:g} m_b, settle window {window:g} orbits\n"
           f"{config_text(c, k)}")
    ax.secondary_xaxis("top", functions=(lambda d: 2 * d * rb, lambda km: km / (2 * rb))).set_xlabel(
        "ordered band b = 2 dr r_b (km)")
    ax.grid(True, alpha=0.3, which="both")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.045 * len(labels) + 0.02, 1, 1))
    life = [(r["lifetime_orbits"], r["ordered_band_km"]) for r in rows if r["lifetime_orbits"] is not None]
    see = (f"{len(ex)} of {len(rows)} ordered bands exhaust their propellant within {orbits:g} orbits, {len(est)} "
           f"settle and are extrapolated, {len(none)} neither")
    if life:
        see += (f"; shortest lifetime {min(life)[0]:.1f} orbits (ordered band {min(life)[1]:.1f} km), longest "
                f"{max(life)[0]:.1f} orbits (ordered band {max(life)[1]:.1f} km)")
    S.save(fig, "mission03", {"figure": "mission03", "label": c["label"][k], "dry_mass": dry_mass,
                              "settle_window": window, "orbits": orbits, "points": rows},
           "Mission figure 3",
           f"Orbits until the propellant is spent (dry mass {dry_mass:g} m_b) against dr for {config_text(c, k)}, "
           "from the settled fuel rate or the orbit at which it ran out.", see + ".")


def main():
    ap = S.parser(__doc__.split("\n\n")[0])
    ap.add_argument("--catalogue", required=True, help="catalogue HDF5 with horizons (orbmaint catalogue)")
    ap.add_argument("--out", required=True, help="directory for the PNG, JSON and index.md files (created if missing)")
    ap.add_argument("--label", default="234", help="configuration [234]")
    ap.add_argument("--band", type=float, default=0.0086, help="requested band, r_b [0.0086]")
    ap.add_argument("--lookup-catalogue", help="50-orbit catalogue for the lookup [the mission catalogue's first "
                    "horizon, the same values]")
    ap.add_argument("--dry-mass", type=float, help="dry mass for the lifetime figure, m_b [the catalogue's]")
    ap.add_argument("--settle-window", type=float, help="settle window for the lifetime figure, orbits "
                    "[the catalogue's, else 500]")
    ap.add_argument("--orbmaint", default="build/release/orbmaint", help="orbmaint binary [build/release/orbmaint]")
    a = ap.parse_args()
    if not (math.isfinite(a.band) and a.band > 0):
        fail(f"band: {a.band!r} must be a finite band > 0 (r_b)")
    S.set_out(a.out)
    S.mission_path = a.catalogue
    c = load_mission(a.catalogue)
    if a.label not in c["label"]:
        fail(f"label: '{a.label}' is not a configuration of the catalogue")
    dry = a.dry_mass if a.dry_mass is not None else c["run_config"].get("dry_mass")
    if dry is None or not (math.isfinite(dry) and 0 < dry < 1):
        fail("dry-mass: the lifetime figure needs a dry mass 0 < M < m0 = 1 (m_b): give --dry-mass or a catalogue "
             "with dry_mass")
    window = a.settle_window if a.settle_window is not None else c["run_config"].get("settle_window", 500.0)
    if not (math.isfinite(window) and window > 0):
        fail(f"settle-window: {window!r} must be a finite number of orbits > 0")
    k = c["label"].index(a.label)
    horizon_figure(c, k, a.orbmaint, a.lookup_catalogue or a.catalogue, a.band)
    settled_map(c, k, a.band)
    lifetime_figure(c, k, a.orbmaint, dry, window)
    S.write_index("orbmaint mission figures",
                  f"From `{a.catalogue}` (horizons {', '.join(f'{h:g}' for h in c['horizon'])} orbits) and "
                  "`orbmaint simulate` runs of its configuration. Each PNG has its plotted data beside it as JSON.")


if __name__ == "__main__":
    main()
