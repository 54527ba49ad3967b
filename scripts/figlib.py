"""Helpers shared by the figure scripts: one-line argument errors, saving a figure with its data, and
the index that says what each figure shows and which numbers a reader should find on it, and
running orbmaint for the numbers a figure needs."""
import argparse
import io
import json
import os
import subprocess
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# 160 dpi: an 8-inch-wide figure is 1280 px, an 11-inch pair 1760 px.
DPI = 160
plt.rcParams.update({"font.size": 10, "axes.titlesize": 10.5, "legend.fontsize": 8, "figure.dpi": DPI,
                     "savefig.dpi": DPI})


def labels(stored):
    """The configuration labels of a catalogue's label dataset as read by h5py, as a list of str:
    netCDF characters (td, bbar, pbar, label_length), or the fixed-length strings (td, bbar, pbar) that
    earlier versions wrote."""
    if stored.dtype.itemsize == 1 and stored.ndim == 4:
        stored = stored.reshape(-1, stored.shape[-1]).view(f"S{stored.shape[-1]}")
    return [x.decode() for x in stored.reshape(-1)]


def read_catalogue(path, names):
    """The datasets `names` of an orbmaint catalogue file, one row per configuration (label order):
    the grid dimensions td, bbar, pbar flattened into one (td, then bbar, then pbar), so td, bbar and
    pbar are per configuration and each per-point variable is (configuration, band[, horizon]). Also
    label (a list), band_km (the band coordinate), run_config (the run file, a dict) and attrs (the root
    attributes). OSError or KeyError for a file that is not one (old layouts included: they have no
    run_config)."""
    with h5py.File(path, "r") as f:
        nt, nb, npb = (f[k].shape[0] for k in ("td", "bbar", "pbar"))
        grid = np.meshgrid(f["td"][()], f["bbar"][()], f["pbar"][()], indexing="ij")
        c = {"n": (nt, nb, npb), "label": labels(f["label"][()]),
             "run_config": json.loads(f["run_config"][()]), "attrs": dict(f.attrs), "band_km": f["band"][()]}
        for k in names:
            if k in ("td", "bbar", "pbar"):
                c[k] = grid[("td", "bbar", "pbar").index(k)].reshape(-1)
            elif k == "band_km":
                pass
            elif k in f:
                d = f[k][()]
                c[k] = d.reshape((nt * nb * npb,) + d.shape[3:]) if d.ndim >= 4 else d
    return c


class Script:
    """The running script's name (for error lines), its output directory and its index."""

    def __init__(self, name):
        self.name = name
        self.out = None
        self.entries = []

    def fail(self, msg):
        print(f"{self.name}: {msg}", file=sys.stderr)
        sys.exit(2)

    def parser(self, description):
        script = self

        class OneLineParser(argparse.ArgumentParser):
            def error(self, message):  # one line and status 2, like orbmaint itself
                script.fail(message)

        return OneLineParser(description=description)

    def orbmaint_json(self, binary, args):
        """The JSON that `BINARY ARGS` prints (ARGS include --json); its failure, or a binary that
        cannot be run, is this script's one-line error."""
        try:
            p = subprocess.run([binary] + args, capture_output=True, text=True)
        except OSError as e:
            self.fail(f"orbmaint: cannot run '{binary}' ({e.strerror}): give --orbmaint")
        if p.returncode != 0:
            self.fail(f"orbmaint {args[0]} failed: {p.stderr.strip()}")
        return json.loads(p.stdout)

    def set_out(self, out):
        """The output directory. Nothing is written there until write_index(): the figures are kept
        in memory (as PNG bytes) until every one is drawn, so input refused on the way, even by an
        orbmaint run for the last figure, leaves nothing behind. It is created (with its parents)
        if it does not exist."""
        if os.path.exists(out) and not os.path.isdir(out):
            self.fail(f"out: '{out}' exists and is not a directory")
        self.out = out

    def save(self, fig, name, data, source, shows, see):
        """Draws NAME.png and keeps it with NAME.json (the plotted data) and the index entry: `source`
        is the figure of the original work it reproduces, `shows` what is drawn, `see` the numbers to read."""
        png = io.BytesIO()
        fig.savefig(png, format="png", dpi=DPI)
        plt.close(fig)
        plain = [t.replace("$^2$", "^2") for t in (shows, see)]  # matplotlib's superscript, as plain text
        self.entries.append((name, source, *plain, png.getvalue(), json.dumps(data)))

    def write_index(self, title, intro):
        """Writes every figure, its JSON and index.md."""
        try:
            os.makedirs(self.out, exist_ok=True)
        except OSError as e:
            self.fail(f"out: cannot create the directory '{self.out}' ({e.strerror})")
        for name, _, _, _, png, data in self.entries:
            with open(os.path.join(self.out, name + ".png"), "wb") as fh:
                fh.write(png)
            with open(os.path.join(self.out, name + ".json"), "w") as fh:
                fh.write(data)
        with open(os.path.join(self.out, "index.md"), "w") as fh:
            fh.write(f"# {title}\n\n{intro}\n\n")
            for name, source, shows, see, _, _ in self.entries:
                fh.write(f"- [{name}.png]({name}.png): {source}. {shows} Reader should see: {see}\n")
        print(f"{self.name}: wrote {len(self.entries)} figures and index.md to {self.out}")
