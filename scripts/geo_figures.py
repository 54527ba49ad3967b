#!/usr/bin/python3
"""Figures of the GEO two-burn study (Chouw 2013) from `orbmaint geo` output.

    geo_figures.py --study STUDY.h5 --out DIR

Writes PNGs with their plotted data as JSON beside them, and index.md with captions naming the
document's figures: final eccentricity and drift versus split ratio (document Figures 1-2), the
drift, eccentricity and longitude profiles of the selected splits (Figures 3-8), and the selected
split and its eccentricity versus first-burn start time (Figures 11-12, "@ 12", "Min", "Max").
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"font.size": 10, "legend.fontsize": 8})


def fail(msg):
    print(f"geo_figures.py: {msg}", file=sys.stderr)
    sys.exit(2)


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        fail(message)


def save(fig, out, name, data, caption, index):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"))
    plt.close(fig)
    json.dump(data, open(os.path.join(out, name + ".json"), "w"))
    index.append((name, caption))


def main():
    ap = OneLineParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--study", required=True, help="HDF5 file from orbmaint geo")
    ap.add_argument("--out", required=True, help="directory for PNG, JSON and index.md")
    a = ap.parse_args()
    if not os.path.isdir(a.out):
        fail(f"out: '{a.out}' is not a directory")
    try:
        f = h5py.File(a.study, "r")
    except OSError:
        fail(f"study: cannot read '{a.study}' as HDF5")
    with f:
        d = {k: f[k][()] for k in f.keys()}
        attrs = dict(f.attrs)
    cfg = json.loads(attrs["config_json"])
    ratio, sep, start_h = d["ratio"], d["separation_h"], d["start_h"]
    p = int(np.argmin(np.abs(sep - cfg["nominal_separation_h"])))
    starts = [x.decode() if isinstance(x, bytes) else str(x) for x in d["start_utc"]]
    has_target = "target_longitude_deg" in attrs
    index = []
    pct = (100 * ratio).tolist()

    for name, var, ylabel, doc in (("geo01", "final_ecc", "final eccentricity", 1),
                                   ("geo02", "final_drift", "final drift rate (deg/day)", 2)):
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
        y = d[var][0, p, :].tolist()
        ax.plot(pct, y, "-")
        ax.set(xlabel="burn 1 share of the delta-V (%)", ylabel=ylabel,
               title=f"{ylabel} vs split, burn 1 at {starts[0]}, {sep[p]:g} h apart")
        ax.grid(True, alpha=0.3)
        save(fig, a.out, name, {"x_percent": pct, "y": y, "start": starts[0], "separation_h": float(sep[p])},
             f"Document Figure {doc}: {ylabel} versus the split (burn 1 at {starts[0]}, burns {sep[p]:g} h apart).", index)

    profiles = [("best", "minimum-eccentricity split", (3, 4))]
    if has_target:
        profiles.append(("target", f"split closest to {attrs['target_longitude_deg']:g} deg E", (5, 6)))
    n = 3
    for tag, what, docs in profiles:
        t = d[f"history_{tag}_t_h"].tolist()
        for var, ylabel, doc in (("drift", "drift rate (deg/day)", docs[0]), ("ecc", "eccentricity", docs[1])):
            fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
            y = d[f"history_{tag}_{var}"].tolist()
            ax.plot(t, y)
            ax.set(xlabel="hours after burn 1", ylabel=ylabel, title=f"{ylabel} profile of the {what}")
            ax.grid(True, alpha=0.3)
            save(fig, a.out, f"geo{n:02d}", {"t_h": t, "y": y, "selection": tag},
                 f"Document Figure {doc}: {ylabel} profile of the {what} (burn 1 at {starts[0]}).", index)
            n += 1
    tag = "target" if has_target else "best"
    t = d[f"history_{tag}_t_h"].tolist()
    lon, drift = d[f"history_{tag}_longitude"].tolist(), d[f"history_{tag}_drift"].tolist()
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    ax.plot(t, lon, label="longitude")
    if has_target:
        ax.axhline(attrs["target_longitude_deg"], color="grey", ls=":", label="target")
    ax.set(xlabel="hours after burn 1", ylabel="longitude (deg E)", title="longitude of the selected split")
    ax2 = ax.twinx()
    ax2.plot(t, drift, color="tab:orange", lw=0.8, label="drift")
    ax2.set_ylabel("drift rate (deg/day)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    save(fig, a.out, "geo07", {"t_h": t, "longitude": lon, "drift": drift, "selection": tag},
         "Document Figures 7-8: longitude (and drift rate) of the selected split over time.", index)

    # Figures 11-12: against the first-burn start time.
    sel_ratio = d["target_ratio" if has_target else "best_ratio"]
    sel_ecc = d["target_ecc" if has_target else "best_ecc"]
    def against_start(name, curves, prefix, ylabel, title, caption):
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
        for k, v in curves.items():
            ax.plot(start_h.tolist(), v, "o-", ms=3, label=f"{prefix} {k}")
        ax.set(xlabel="burn 1 start (h after the epoch)", ylabel=ylabel, title=title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, a.out, name, {"start_h": start_h.tolist(), **curves}, caption, index)

    against_start("geo11", {"@ nominal": (100 * sel_ratio[:, p]).tolist(), "min": (100 * sel_ratio.min(axis=1)).tolist(),
                            "max": (100 * sel_ratio.max(axis=1)).tolist()},
                  "ratio", "selected burn 1 share (%)", "selected split vs burn 1 start (min/max over the separations)",
                  f"Document Figure 11: the selected split versus burn 1 start, at {sep[p]:g} h and min/max over the "
                  "separations.")
    against_start("geo12", {"@ nominal": sel_ecc[:, p].tolist(), "min": sel_ecc.min(axis=1).tolist()},
                  "ecc", "final eccentricity", "eccentricity of the selected split vs burn 1 start",
                  f"Document Figure 12: final eccentricity of the selected split versus burn 1 start, at {sep[p]:g} h "
                  "and the minimum over the separations.")

    with open(os.path.join(a.out, "index.md"), "w") as fh:
        fh.write(f"# GEO two-burn figures\n\nFrom `{a.study}` ({'targeting' if has_target else 'minimum eccentricity'}).\n\n")
        for name, caption in index:
            fh.write(f"- [{name}.png]({name}.png): {caption}\n")
    print(f"geo_figures.py: wrote {len(index)} figures and index.md to {a.out}")


if __name__ == "__main__":
    main()
