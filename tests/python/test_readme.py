"""The README's Python example runs as written and prints what the README shows, which is what
the command line computes for the same run and the same lookup."""
import os
import re
import subprocess
import sys

import orbmaint
from conftest import SOURCE_DIR, cli_json


def readme_example():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    section = text[text.index("## Python: `import orbmaint`"):]
    section = section[:section.index("\n## ", 1)]
    code, printed = re.findall(r"```(?:python)?\n(.*?)```", section, re.S)[:2]
    return code, printed


def test_readme_example(thesis_catalogue, tmp_path):
    code, printed = readme_example()
    assert len(code.strip().splitlines()) == 5
    # The example reads out/thesis-1994.h5 from the working directory, as after scripts/main.sh.
    (tmp_path / "out").mkdir()
    os.symlink(thesis_catalogue[0], tmp_path / "out" / "thesis-1994.h5")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(orbmaint.__file__))),
                       timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout == printed
    run = cli_json("simulate", "--td", "75", "--bbar", "24039.01513", "--pbar", "0.7902309754", "--band-km", "13.75")
    look = cli_json("lookup", "--catalogue", thesis_catalogue[0], "--label", "234", "--band", "0.0086")
    first, second = p.stdout.splitlines()
    actband, ratio, status, _ = first.split()
    assert (float(actband), float(ratio), status) == (run["actband"], run["fuel_over_fkt"], run["status"])
    assert float(second) == look["solutions"][0]["dr"]


def test_readme_xarray_example(thesis_catalogue, tmp_path):
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    section = text[text.index("### The catalogue file"):]
    code, printed = re.findall(r"```(?:python)?\n(.*?)```", section, re.S)[:2]
    assert len(code.strip().splitlines()) == 3
    (tmp_path / "out").mkdir()
    os.symlink(thesis_catalogue[0], tmp_path / "out" / "thesis-1994.h5")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout == printed
    # The value printed is the lookup's own: configuration 234's ACTBAND at the 40 km ordered band.
    look = orbmaint.Lookup(thesis_catalogue[0]).solve(band=float(printed.split()[0]), label="234")
    assert any(abs(s["band_km"] - 40.0) < 1e-9 for s in look["solutions"])
