"""Shared fixtures of the Python-module tests: the CLI to compare with, the source tree, catalogues.

Run by ctest (entry python_module) as `/usr/bin/python3 -m pytest -q tests/python` with PYTHONPATH
set to the build's python directory and ORBMAINT_BIN to the orbmaint command of the same build.
Every comparison is against the command line of the same build: the binding must give its numbers.
"""
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("ORBMAINT_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CONFIGS = os.path.join(SOURCE_DIR, "configs")
DATA = os.path.join(SOURCE_DIR, "tests", "data")


def orbmaint_bin():
    path = os.environ.get("ORBMAINT_BIN", os.path.join(SOURCE_DIR, "build", "release", "orbmaint"))
    if not os.path.exists(path):
        pytest.fail(f"the orbmaint command is needed for the comparisons: {path} (set ORBMAINT_BIN)")
    return path


def cli(*args, cwd=None):
    """Runs orbmaint; returns (exit status, stdout, stderr)."""
    p = subprocess.run([orbmaint_bin(), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args, cwd=None):
    rc, out, err = cli(*args, "--json", cwd=cwd)
    assert rc == 0, f"orbmaint {' '.join(map(str, args))}: exit {rc}: {err}"
    return json.loads(out)


def cli_bad_input(*args):
    """The CLI's one-line message for bad input (exit 2), without its 'orbmaint: ' prefix and with the
    flag it names first spelled as the module's parameter (`--out: ...` -> `out: ...`,
    `--legacy-input:` -> `legacy_input:`): the command
    line names a fault by the flag typed, the module by its argument."""
    rc, out, err = cli(*args)
    assert rc == 2 and out == "" and err.count("\n") == 1 and err.startswith("orbmaint: "), (rc, out, err)
    message = err[len("orbmaint: "):-1]
    if not message.startswith("--"):
        return message
    flag, colon, rest = message[2:].partition(":")
    return flag.replace("-", "_") + colon + rest


def cli_catalogue(tmp_path_factory, name):
    """tests/data/NAME.json computed by the CLI into a fresh directory; the file's path."""
    path = tmp_path_factory.mktemp(name) / (name + ".h5")
    rc, _, err = cli("catalogue", "--config", os.path.join(DATA, name + ".json"), "--out", path, "--quiet")
    assert rc == 0, err
    return str(path)


@pytest.fixture(scope="session")
def small_catalogue(tmp_path_factory):
    """tests/data/small-catalogue.json (8 configurations x 9 bands, 20 orbits) computed by the CLI."""
    return cli_catalogue(tmp_path_factory, "small-catalogue")


@pytest.fixture(scope="session")
def mission_catalogue(tmp_path_factory):
    """tests/data/mission-catalogue.json (horizons 50/100/200, settle values, a dry mass) by the CLI."""
    return cli_catalogue(tmp_path_factory, "mission-catalogue")


@pytest.fixture(scope="session")
def thesis_catalogue(tmp_path_factory):
    """configs/thesis-1994.json (Table 1: 125 configurations x 21 bands) computed by orbmaint.catalogue."""
    import orbmaint

    path = tmp_path_factory.mktemp("thesis") / "thesis-1994.h5"
    summary = orbmaint.catalogue(os.path.join(CONFIGS, "thesis-1994.json"), path, progress=False)
    return str(path), summary
