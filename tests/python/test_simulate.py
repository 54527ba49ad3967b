"""orbmaint.simulate against `orbmaint simulate --json` of the same build: identical to the last bit."""
import csv
import json
import os

import numpy as np
import pytest

import orbmaint
from conftest import CONFIGS, cli_json
from identical import assert_identical

# The CLI passes every number flag as a double, so the same settings are given here as floats
# (the "inputs" echo keeps the type a value was given in).
FLAG_RUNS = [
    # The README's nondimensional example: rk4 with the band in km.
    {"td": 75.0, "bbar": 24039.01513, "pbar": 0.7902309754, "alpha_deg": 70.0, "band_km": 13.75, "rb_km": 6638.137,
     "orbits": 50.0, "integrator": "rk4", "steps_per_orbit": 2000.0},
    {"td": 40.0, "bbar": 48078.03026, "pbar": 0.3951154877, "alpha_deg": 0.0, "band_km": 22.5, "orbits": 30.0,
     "integrator": "dopri5", "tol": 1e-11},
    {"td": 75.0, "band_km": 40.0, "orbits": 10.0, "integrator": "cvode", "tol": 1e-10},
    {"td": 75.0, "band_km": 40.0, "orbits": 10.0, "integrator": "cvode-bdf", "tol": 1e-10},
    {"td": 150.0, "dr": 0.002, "eth": -0.4990, "orbits": 5.0, "law": "legacy", "steps_per_orbit": 1000.0},
    {"td": 0.5, "orbits": 50.0},  # T/D too small to beat drag: status decayed
    {"td": 75.0, "orbits": 5.0, "max_events": 5},  # a budget of five events: budget_exhausted
]


def flags_of(settings):
    out = []
    for k, v in settings.items():
        out += ["--" + k.replace("_", "-"), str(v) if not isinstance(v, float) else repr(v)]
    return out


@pytest.mark.parametrize("settings", FLAG_RUNS, ids=lambda s: "-".join(f"{k}={v}" for k, v in s.items()))
def test_keywords_match_flags(settings):
    expected = cli_json("simulate", *flags_of(settings))
    got = orbmaint.simulate(**settings)
    assert_identical(got.to_dict(), expected)
    for key, value in expected.items():
        assert_identical(getattr(got, key), value, key)


def test_statuses_covered():
    statuses = {orbmaint.simulate(**s).status for s in FLAG_RUNS}
    assert statuses == {"ok", "decayed", "budget_exhausted"}


@pytest.mark.parametrize("name", ["platform-20t.json", "sample-234.json", "appendix-d.json"])
def test_run_file(name):
    path = os.path.join(CONFIGS, name)
    expected = cli_json("simulate", "--config", path)
    assert_identical(orbmaint.simulate(config=path).to_dict(), expected)
    # The run file's keys as keyword arguments are the same run.
    with open(path) as f:
        assert_identical(orbmaint.simulate(**json.load(f)).to_dict(), expected)


def test_spacecraft_dict_with_thrust_in_newtons(tmp_path):
    spacecraft = {"mass_kg": 1500.0, "area_m2": 4.0, "cd": 2.2, "thrust_n": 0.05, "isp_s": 1600.0,
                  "altitude_km": 300.0, "rho_b_kg_m3": 2.4e-11, "scale_height_km": 50.0}
    settings = {"spacecraft": spacecraft, "band_km": 10.0, "orbits": 20.0, "alpha_deg": 30.0}
    path = tmp_path / "sc.json"
    path.write_text(json.dumps(settings))
    assert_identical(orbmaint.simulate(**settings).to_dict(), cli_json("simulate", "--config", path))


def test_inputs_reproduce_the_run():
    run = orbmaint.simulate(config=os.path.join(CONFIGS, "sample-234.json"))
    assert_identical(orbmaint.simulate(**run.inputs).to_dict(), run.to_dict())


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def check_series_and_arcs(got, series_csv, arcs_csv):
    header, rows = read_csv(series_csv)
    assert list(got.series) == header
    for j, name in enumerate(header):
        column = got.series[name]
        assert column.dtype == np.float64 and column.shape == (len(rows),)
        # %.17g round-trips: the CSV text parses back to the very double.
        assert [float(r[j]).hex() for r in rows] == [float(x).hex() for x in column], name
    header, rows = read_csv(arcs_csv)
    assert header == ["orbit_begin", "orbit_end", "mode"]
    assert [float(r[0]).hex() for r in rows] == [float(x).hex() for x in got.arcs["orbit_begin"]]
    assert [float(r[1]).hex() for r in rows] == [float(x).hex() for x in got.arcs["orbit_end"]]
    assert [r[2] for r in rows] == list(got.arcs["mode"])


def test_series_and_arcs_match_the_csv_files(tmp_path):
    series, arcs = tmp_path / "s.csv", tmp_path / "a.csv"
    path = os.path.join(CONFIGS, "sample-234.json")
    expected = cli_json("simulate", "--config", path, "--series", series, "--arcs", arcs, "--print-interval", "0.25")
    got = orbmaint.simulate(config=path, series=True, print_interval=0.25)
    del expected["series"], expected["arcs"]  # the CLI's file names
    assert_identical(got.to_dict(), expected)
    assert len(got.arcs["mode"]) == got.burns + got.slides > 0
    check_series_and_arcs(got, series, arcs)


def test_default_print_interval_with_series(tmp_path):
    series, arcs = tmp_path / "s.csv", tmp_path / "a.csv"
    expected = cli_json("simulate", "--td", "75", "--orbits", "3", "--series", series, "--arcs", arcs)
    got = orbmaint.simulate(td=75.0, orbits=3.0, series=True)
    del expected["series"], expected["arcs"]
    assert_identical(got.to_dict(), expected)
    assert got.resolved["print_interval"] == 0.1
    check_series_and_arcs(got, series, arcs)


def test_legacy_appendix_d_with_series(tmp_path):
    """The 1994 program fed its Appendix D file and the prompted values (the README's first example)."""
    series, arcs = tmp_path / "s.csv", tmp_path / "a.csv"
    legacy = os.path.join(CONFIGS, "appendix-d.input")
    expected = cli_json("simulate", "--legacy-input", legacy, "--alpha-deg", "70", "--dr", "0.001035681", "--eth",
                        "-0.499492695", "--orbits", "20", "--law", "legacy", "--series", series, "--arcs", arcs,
                        "--print-interval", "1")
    got = orbmaint.simulate(legacy_input=legacy, alpha_deg=70.0, dr=0.001035681, eth=-0.499492695, orbits=20.0,
                            law="legacy", series=True, print_interval=1.0)
    del expected["series"], expected["arcs"]
    assert_identical(got.to_dict(), expected)
    assert f"{got.actband:.10f}" == "0.0059945570"  # the thesis's ACHIEVED BAND, 0.0059946
    check_series_and_arcs(got, series, arcs)


def test_no_series_unless_asked():
    got = orbmaint.simulate(td=75.0, orbits=2.0, print_interval=0.5)
    assert got.series is None and got.arcs is None
    assert "print_interval" not in got.inputs  # as the CLI without --series


def test_numpy_scalars_are_numbers():
    a = orbmaint.simulate(td=np.float64(75.0), orbits=np.float32(2.0), max_events=np.int64(100000))
    b = orbmaint.simulate(td=75.0, orbits=2.0, max_events=100000)
    assert_identical(a.to_dict(), b.to_dict())
