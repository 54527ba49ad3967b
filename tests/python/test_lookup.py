"""orbmaint.Lookup against `orbmaint lookup --json` on the same catalogue: identical to the last bit."""
import json
import os

import numpy as np
import pytest

import orbmaint
from conftest import CONFIGS, cli_bad_input, cli_json
from identical import assert_identical

BANDS = [0.002, 0.0035, 0.005, 0.0086, 0.011, 0.02]  # the last beyond every ordered band: no solution


@pytest.fixture(scope="module")
def table(small_catalogue):
    return orbmaint.Lookup(small_catalogue)


@pytest.mark.parametrize("label", ["111", "212", "122"])
@pytest.mark.parametrize("band", BANDS)
def test_by_label(table, small_catalogue, label, band):
    expected = cli_json("lookup", "--catalogue", small_catalogue, "--label", label, "--band", repr(band))
    assert_identical(table.solve(label=label, band=band), expected)


def test_label_as_integer(table):
    assert_identical(table.solve(label=111, band=0.005), table.solve(label="111", band=0.005))


def test_band_in_km(table, small_catalogue):
    expected = cli_json("lookup", "--catalogue", small_catalogue, "--label", "211", "--band", "25.5",
                        "--band-units", "km")
    assert_identical(table.solve(label="211", band=25.5, band_units="km"), expected)


@pytest.mark.parametrize("td,bbar,pbar", [(80.0, 30000.0, 1.1), (75.0, 24039.01513, 0.7902309754), (99.0, 48000.0, 1.5)])
def test_between_grid_configurations(table, small_catalogue, td, bbar, pbar):
    for band in BANDS[:4]:
        expected = cli_json("lookup", "--catalogue", small_catalogue, "--td", repr(td), "--bbar", repr(bbar),
                            "--pbar", repr(pbar), "--band", repr(band))
        got = table.solve(td=td, bbar=bbar, pbar=pbar, band=band)
        assert_identical(got, expected)
        assert len(got["cells"]) in (1, 2, 4, 8)
        # (75, 24039.01513, 0.7902309754) is configuration 111 itself: answered from the catalogue.
        assert got["method"] == ("catalogue" if td == 75.0 else "simulation")


def test_spacecraft_file_and_dict(table, small_catalogue, tmp_path):
    # The thesis's large platform with Isp 800 s: inside the grid (Isp 500-1000 s), between nodes.
    with open(os.path.join(CONFIGS, "platform-20t.json")) as f:
        settings = json.load(f)
    settings["spacecraft"]["isp_s"] = 800.0
    del settings["orbits"]  # the span is the catalogue's (20 orbits); a file giving another is refused
    path = tmp_path / "platform-isp800.json"
    path.write_text(json.dumps(settings))
    expected = cli_json("lookup", "--catalogue", small_catalogue, "--spacecraft", path, "--band", "0.005")
    assert len(expected["cells"]) > 1 and "warning" not in expected  # interpolated in B and Isp
    assert_identical(table.solve(spacecraft=path, band=0.005), expected)
    assert_identical(table.solve(spacecraft=settings, band=0.005), expected)
    # A thrust angle not the catalogue's: refused, with the CLI's message (which names the flag).
    other = dict(settings, alpha_deg=30.0)
    other_path = tmp_path / "alpha30.json"
    other_path.write_text(json.dumps(other))
    expected = cli_bad_input("lookup", "--catalogue", small_catalogue, "--spacecraft", other_path, "--band", "0.005")
    with pytest.raises(ValueError) as e:
        table.solve(spacecraft=other, band=0.005)
    assert str(e.value) == expected and "alpha_deg 30 is not the catalogue's 70" in expected
    with pytest.raises(ValueError) as e:  # solve_many checks the file as solve does
        table.solve_many(np.array([0.005]), spacecraft=other)
    assert str(e.value) == expected


def test_verify_and_refine(table, small_catalogue):
    expected = cli_json("lookup", "--catalogue", small_catalogue, "--label", "111", "--band", "0.005", "--verify",
                        "--refine")
    got = table.solve(label="111", band=0.005, verify=True, refine=True)
    assert got["solutions"] and "refined_dr" in got["solutions"][0]
    assert_identical(got, expected)


def test_solve_many_is_the_catalogue_answer_per_band(table):
    """solve_many is the catalogue's answer: on the grid solve()'s solutions, off it solve()'s
    catalogue_estimates (the interpolated seeds of the simulation), number for number."""
    bands = np.linspace(0.001, 0.02, 77)
    for query, key, fields in [({"label": "111"}, "solutions",
                                ["dr", "eth", "band_km", "actband", "fuel", "fkt_fuel"]),
                               ({"td": 80.0, "bbar": 30000.0, "pbar": 1.1}, "catalogue_estimates",
                                ["dr", "actband", "fuel"])]:
        many = table.solve_many(bands, **query)
        assert many["n_solutions"].shape == bands.shape
        assert many["dr"].shape == many["index"].shape == (int(many["n_solutions"].sum()),)
        assert many["grid_dr"].shape == (many["dr"].size, 2)
        k = 0
        for i, band in enumerate(bands):
            sols = table.solve(band=float(band), **query)[key]
            assert many["n_solutions"][i] == len(sols)
            for s in sols:
                assert many["index"][k] == i
                for field in fields:
                    assert float(many[field][k]).hex() == s[field].hex(), field
                assert [float(x).hex() for x in many["grid_dr"][k]] == [x.hex() for x in s["grid_dr"]]
                if "most_fuel_efficient" in s:
                    assert bool(many["most_fuel_efficient"][k]) == s["most_fuel_efficient"]
                k += 1
        assert k == many["dr"].size > 0
        assert 0 in many["n_solutions"]  # the largest bands have none


def test_solve_many_in_km(table):
    km = np.array([10.0, 20.0, 30.0])
    a = table.solve_many(km, label="221", band_units="km")
    b = table.solve_many(km / table.rb_km, label="221")
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_thesis_lookup_matches_cli(thesis_catalogue):
    """The README's lookup: configuration 234, band 0.0086, verified."""
    path, _ = thesis_catalogue
    expected = cli_json("lookup", "--catalogue", path, "--label", "234", "--band", "0.0086", "--verify")
    got = orbmaint.Lookup(path).solve(label="234", band=0.0086, verify=True)
    assert len(got["solutions"]) == 3
    assert_identical(got, expected)


@pytest.mark.parametrize("label,band", [("112", 0.0086), ("212", 0.009), ("111", 0.005)])
def test_mission_catalogue_lookup(mission_catalogue, label, band):
    """Horizons, --settled and --mission-orbits: the module gives the CLI's answer to the last bit."""
    args = ["lookup", "--catalogue", mission_catalogue, "--label", label, "--band", repr(band)]
    assert_identical(orbmaint.Lookup(mission_catalogue).solve(label=label, band=band), cli_json(*args))
    assert_identical(orbmaint.Lookup(mission_catalogue, horizon=100).solve(label=label, band=band),
                     cli_json(*args, "--horizon", "100"))
    assert_identical(orbmaint.Lookup(mission_catalogue, settled=True).solve(label=label, band=band),
                     cli_json(*args, "--settled"))
    assert_identical(orbmaint.Lookup(mission_catalogue).solve(label=label, band=band, mission_orbits=100),
                     cli_json(*args, "--mission-orbits", "100"))
