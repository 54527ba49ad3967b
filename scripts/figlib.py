"""Helpers shared by the figure scripts: one-line argument errors, saving a figure with its data, and
the index that says what each figure shows and which numbers a reader should find on it."""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# 160 dpi: an 8-inch-wide figure is 1280 px, an 11-inch pair 1760 px.
DPI = 160
plt.rcParams.update({"font.size": 10, "axes.titlesize": 10.5, "legend.fontsize": 8, "figure.dpi": DPI,
                     "savefig.dpi": DPI})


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

    def set_out(self, out):
        if not os.path.isdir(out):
            self.fail(f"out: '{out}' is not a directory")
        self.out = out

    def save(self, fig, name, data, source, shows, see):
        """Writes NAME.png and NAME.json (the plotted data) and records the index entry: `source` is the
        figure of the original work it reproduces, `shows` what is drawn, `see` the numbers to read."""
        fig.savefig(os.path.join(self.out, name + ".png"), dpi=DPI)
        plt.close(fig)
        with open(os.path.join(self.out, name + ".json"), "w") as fh:
            json.dump(data, fh)
        plain = [t.replace("$^2$", "^2") for t in (shows, see)]  # matplotlib's superscript, as plain text
        self.entries.append((name, source, *plain))

    def write_index(self, title, intro):
        with open(os.path.join(self.out, "index.md"), "w") as fh:
            fh.write(f"# {title}\n\n{intro}\n\n")
            for name, source, shows, see in self.entries:
                fh.write(f"- [{name}.png]({name}.png): {source}. {shows} Reader should see: {see}\n")
        print(f"{self.name}: wrote {len(self.entries)} figures and index.md to {self.out}")
