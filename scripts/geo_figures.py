#!/usr/bin/python3
"""Figures of the GEO two-burn study (Chouw 2013) from `orbmaint geo` output.

    geo_figures.py --study STUDY.h5 --out DIR

Writes geo01-geo12, named after the document's Figures 1-12, with their plotted data as JSON beside
them, and index.md saying for each what it shows and the numbers to read on it: final eccentricity
and drift against the split (Figures 1-2); drift and eccentricity profiles of the minimum-
eccentricity split (3-4) and of the target-longitude split (5-6); the selected split's longitude
(7) and longitude with drift (8); its eccentricity and split against the second burn's time (9-10)
and against the first burn's time (11-12, "@ 12", "Min", "Max"). Times are UTC.
"""
import datetime as dt
import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figlib  # noqa: E402
from figlib import plt  # noqa: E402
import matplotlib.dates as mdates  # noqa: E402

S = figlib.Script("geo_figures.py")


def utc(iso):
    return dt.datetime.fromisoformat(iso)


def utc_axis(ax, label="UTC"):
    ax.xaxis.set_major_formatter(mdates.DateFormatter("%m-%d %H:%M"))
    ax.set_xlabel(label)
    for t in ax.get_xticklabels():
        t.set_rotation(20)
        t.set_ha("right")


def main():
    ap = S.parser(__doc__.split("\n\n")[0])
    ap.add_argument("--study", required=True, help="HDF5 file from orbmaint geo")
    ap.add_argument("--out", required=True, help="directory for the PNG, JSON and index.md files (created if missing)")
    a = ap.parse_args()
    S.set_out(a.out)
    try:
        f = h5py.File(a.study, "r")
    except OSError:
        S.fail(f"study: cannot read '{a.study}' as HDF5")
    with f:
        if "config_json" not in f.attrs or "ratio" not in f:
            S.fail(f"study: '{a.study}' is not a study file of orbmaint geo (no config_json attribute or ratio dataset)")
        d = {k: f[k][()] for k in f.keys()}
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    cfg = json.loads(attrs["config_json"])
    case = cfg.get("name", "GEO study").split(":")[0]
    model = f"time model {attrs.get('time_model', 'document')}, frame {attrs.get('frame', 'tod')}"
    ratio, sep, start_h = d["ratio"], d["separation_h"], d["start_h"]
    p = int(np.argmin(np.abs(sep - cfg["nominal_separation_h"])))
    starts = [x.decode() if isinstance(x, bytes) else str(x) for x in d["start_utc"]]
    start_t = [utc(s) for s in starts]
    has_target = "target_longitude_deg" in attrs
    target = float(attrs["target_longitude_deg"]) if has_target else None
    pct = (100 * ratio).tolist()
    where = f"burn 1 at {starts[0]} UTC, burn 2 {sep[p]:g} h later"
    sel = "target" if has_target else "best"
    sel_what = f"split closest to {target:g} deg E" if has_target else "minimum-eccentricity split"
    sel_short = f"split targeting {target:g} deg E" if has_target else "minimum-e split"  # for titles

    # Figures 1-2: final eccentricity and drift against the split, both selections marked.
    i_best, i_tgt = int(np.argmin(d["final_ecc"][0, p, :])), None
    if has_target:
        i_tgt = int(np.argmin(np.abs((d["final_longitude"][0, p, :] - target + 180) % 360 - 180)))
    for name, var, ylabel, doc in (("geo01", "final_ecc", "final eccentricity", 1),
                                   ("geo02", "final_drift", "final drift rate (deg/day)", 2)):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        y = d[var][0, p, :].tolist()
        ax.plot(pct, y, "-", label=ylabel)
        ax.axvline(pct[i_best], color="tab:green", ls="--", lw=1,
                   label=f"minimum e: x = {pct[i_best]:.0f} %, e = {y[i_best] if var == 'final_ecc' else d['final_ecc'][0, p, i_best]:.3g}")
        if i_tgt is not None:
            ax.axvline(pct[i_tgt], color="tab:red", ls=":", lw=1.3,
                       label=f"closest to {target:g} deg E: x = {pct[i_tgt]:.0f} %")
        ax.set(xlabel="burn 1 share of the delta-V (%)", ylabel=ylabel,
               title=f"Document Figure {doc}, {case}: {ylabel} vs split\n{where}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        see = (f"minimum final eccentricity {np.min(d['final_ecc'][0, p, :]):.3g} at x = {pct[i_best]:.0f} %"
               if var == "final_ecc" else
               f"drift from {y[0]:+.4f} (x = 0) to {y[-1]:+.4f} deg/day (x = 100 %), {y[i_best]:+.4f} at the minimum-e split")
        S.save(fig, name, {"x_percent": pct, "y": y, "start": starts[0], "separation_h": float(sep[p])},
               f"Document Figure {doc}", f"{ylabel[0].upper() + ylabel[1:]} against the split, {where}.", see + ".")

    # Figures 3-6: profiles of the selected splits, against UTC, burns marked.
    t1 = start_t[0]
    profiles = [("best", "minimum-eccentricity split", d["best_ratio"][0, p], (3, 4))]
    if has_target:
        profiles.append(("target", f"split closest to {target:g} deg E", d["target_ratio"][0, p], (5, 6)))
    n = 3
    for tag, what, x, docs in profiles:
        th = d[f"history_{tag}_t_h"]
        t = [t1 + dt.timedelta(hours=float(h)) for h in th]
        for var, ylabel, doc in (("drift", "drift rate (deg/day)", docs[0]), ("ecc", "eccentricity", docs[1])):
            fig, ax = plt.subplots(figsize=(8, 4.5))
            y = d[f"history_{tag}_{var}"].tolist()
            ax.plot(t, y, label=ylabel)
            for k, tb in enumerate((t1, t1 + dt.timedelta(hours=float(sep[p])))):
                ax.axvline(tb, color="k", ls="--", lw=0.8, label="burns" if k == 0 else None)
            ax.set(ylabel=ylabel, title=f"Document Figure {doc}, {case}: {ylabel} of the {what}, x = {100 * x:.0f} %\n{where}")
            utc_axis(ax)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
            fig.tight_layout()
            S.save(fig, f"geo{n:02d}", {"t_h": th.tolist(), "y": y, "selection": tag, "ratio": float(x)},
                   f"Document Figure {doc}", f"{ylabel[0].upper() + ylabel[1:]} of the {what} (x = {100 * x:.0f} %), "
                   f"{where}, to {propagate_text(cfg)} after burn 2.",
                   f"{ylabel} {y[0]:.4g} before burn 1, {y[-1]:.4g} at the end.")
            n += 1

    # Figures 7-8: longitude of the selected split, then longitude with its drift rate.
    th = d[f"history_{sel}_t_h"]
    t = [t1 + dt.timedelta(hours=float(h)) for h in th]
    lon, drift = d[f"history_{sel}_longitude"].tolist(), d[f"history_{sel}_drift"].tolist()
    x_sel = float(d[f"{sel}_ratio"][0, p])
    for name, doc, with_drift in (("geo07", 7, False), ("geo08", 8, True)):
        fig, ax = plt.subplots(figsize=(8, 4.8))
        ax.plot(t, lon, label="longitude", zorder=3)
        if has_target:
            ax.axhline(target, color="tab:red", ls=":", lw=1.5, label=f"target {target:g} deg E", zorder=4)
        ax.set(ylabel="longitude (deg E)",
               title=f"Document Figure {doc}, {case}: longitude{' and drift' if with_drift else ''} of the {sel_what}, "
                     f"x = {100 * x_sel:.0f} %\n{where}")
        utc_axis(ax)
        ax.grid(True, alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        if with_drift:
            ax2 = ax.twinx()
            ax2.plot(t, drift, color="tab:orange", lw=0.9, label="drift rate (right axis)")
            ax2.set_ylabel("drift rate (deg/day)")
            h2, l2 = ax2.get_legend_handles_labels()
            handles, labels = handles + h2, labels + l2
        fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
        fig.tight_layout(rect=(0, 0.06, 1, 1))
        S.save(fig, name, {"t_h": th.tolist(), "longitude": lon, "drift": drift, "selection": sel, "ratio": x_sel},
               f"Document Figure {doc}", f"Longitude{' and drift rate' if with_drift else ''} of the {sel_what} "
               f"(x = {100 * x_sel:.0f} %), {where}.",
               f"longitude from {lon[0]:+.3f} to {lon[-1]:+.3f} deg E"
               + (f" (target {target:g})" if has_target else "")
               + (f"; drift from {drift[0]:+.4f} to {drift[-1]:+.4f} deg/day" if with_drift else "") + ".")

    # Figures 9-10: against the second burn's time, for the first-burn start whose selected split at the
    # nominal separation is nearest an even split (where the curves say most).
    sel_ratio = d["target_ratio" if has_target else "best_ratio"]
    sel_ecc = d["target_ecc" if has_target else "best_ecc"]
    s9 = int(np.argmin(np.abs(sel_ratio[:, p] - 0.5)))
    t2 = [start_t[s9] + dt.timedelta(hours=float(s)) for s in sep]
    for name, doc, y, ylabel in (("geo09", 9, sel_ecc[s9, :].tolist(), "final eccentricity"),
                                 ("geo10", 10, (100 * sel_ratio[s9, :]).tolist(), "selected burn 1 share (%)")):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot(t2, y, "o-", ms=3, label=f"{sel_what}")
        ax.axvline(start_t[s9] + dt.timedelta(hours=float(sep[p])), color="grey", ls="--", lw=0.8,
                   label=f"nominal {sep[p]:g} h separation")
        if doc == 10:
            ax.set_ylim(-3, 103)
        ax.set(ylabel=ylabel, title=f"Document Figure {doc}, {case}: {sel_short} vs burn 2 time\n"
                                    f"burn 1 at {starts[s9]} UTC")
        utc_axis(ax, "burn 2 time (UTC)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        k = int(np.argmin(y)) if doc == 9 else None
        see = (f"lowest e {y[k]:.3g} with burn 2 {sep[k]:g} h after burn 1" if doc == 9 else
               f"split from {y[0]:.0f} % ({sep[0]:g} h) to {y[-1]:.0f} % ({sep[-1]:g} h)")
        S.save(fig, name, {"separation_h": sep.tolist(), "y": y, "start": starts[s9]}, f"Document Figure {doc}",
               f"{ylabel[0].upper() + ylabel[1:]} of the {sel_what} against the second burn's time, burn 1 at "
               f"{starts[s9]} UTC (the start whose split at {sep[p]:g} h is nearest 50 %).", see + ".")

    # Figures 11-12: against the first burn's start time.
    def against_start(name, doc, curves, prefix, ylabel, see):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for k, v in curves.items():
            ax.plot(start_t, v, "o-", ms=3, label=f"{prefix} {k}")
        ax.set(ylabel=ylabel, title=f"Document Figure {doc}, {case}: {sel_short} vs burn 1 start\n"
                                    f"min/max over separations {sep[0]:g}-{sep[-1]:g} h; {model}")
        utc_axis(ax, "burn 1 start (UTC)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        S.save(fig, name, {"start_h": start_h.tolist(), **curves}, f"Document Figure {doc}",
               f"{ylabel[0].upper() + ylabel[1:]} of the {sel_what} against the first burn's start, at {sep[p]:g} h "
               f"and min/max over the separations.", see + ".")

    r12 = (100 * sel_ratio[:, p]).tolist()
    against_start("geo11", 11, {"@ nominal": r12, "min": (100 * sel_ratio.min(axis=1)).tolist(),
                                "max": (100 * sel_ratio.max(axis=1)).tolist()}, "ratio", "selected burn 1 share (%)",
                  f"at {sep[p]:g} h the split goes from {r12[0]:.0f} % ({starts[0]}) to {r12[-1]:.0f} % ({starts[-1]})")
    e12 = sel_ecc[:, p].tolist()
    against_start("geo12", 12, {"@ nominal": e12, "min": sel_ecc.min(axis=1).tolist()}, "ecc", "final eccentricity",
                  f"at {sep[p]:g} h, e from {min(e12):.3g} to {max(e12):.3g}")

    S.write_index(f"GEO two-burn figures: {case}",
                  f"From `{a.study}` ({'targeting ' + format(target, 'g') + ' deg E' if has_target else 'minimum eccentricity'}; "
                  f"{model}). Each PNG has its plotted data beside it as JSON; times are UTC."
                  + ("" if has_target else " Without a target longitude Figures 5-6 (the targeted profiles) are not drawn."))


def propagate_text(cfg):
    return f"{cfg.get('propagate_after_h', 24):g} h"


if __name__ == "__main__":
    main()
