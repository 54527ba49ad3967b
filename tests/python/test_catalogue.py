"""orbmaint.catalogue writes the file `orbmaint catalogue` writes; open_catalogue reads it with xarray."""
import json
import os

import h5py
import numpy as np
import xarray as xr

import orbmaint
from conftest import CONFIGS, DATA, cli, cli_json
from identical import assert_same_file

def test_small_catalogue_identical_to_cli(small_catalogue, tmp_path):
    out = tmp_path / "py.h5"
    summary = orbmaint.catalogue(os.path.join(DATA, "small-catalogue.json"), out, threads=1, progress=False)
    assert_same_file(small_catalogue, out)
    assert sorted(os.listdir(tmp_path)) == ["py.h5"]  # no checkpoint or temporary file left
    expected = cli_json("catalogue", "--config", os.path.join(DATA, "small-catalogue.json"), "--out",
                        tmp_path / "cli.h5", "--quiet")
    for s in (summary, expected):
        assert s.pop("seconds") > 0
        s.pop("out")
    assert summary == expected
    assert summary["points"] == 72


def test_config_as_dict_and_force(small_catalogue, tmp_path):
    out = tmp_path / "dict.h5"
    with open(os.path.join(DATA, "small-catalogue.json")) as f:
        config = json.load(f)
    orbmaint.catalogue(config, out, progress=False)
    assert_same_file(small_catalogue, out)
    orbmaint.catalogue(config, str(out), force=True, progress=False)  # replaces it
    assert_same_file(small_catalogue, out)


def test_thesis_catalogue_identical_to_cli(thesis_catalogue, tmp_path):
    path, summary = thesis_catalogue
    ref = tmp_path / "cli.h5"
    rc, _, err = cli("catalogue", "--config", os.path.join(CONFIGS, "thesis-1994.json"), "--out", ref, "--quiet")
    assert rc == 0, err
    assert_same_file(ref, path)
    assert summary["status"] == {"ok": 2500, "ill_conditioned": 125, "budget_exhausted": 0, "decayed": 0}


def test_open_catalogue(small_catalogue):
    ds = orbmaint.open_catalogue(small_catalogue)
    assert isinstance(ds, xr.Dataset)
    assert dict(ds.sizes) == {"td": 2, "bbar": 2, "pbar": 2, "band": 9}
    for name in ["td", "bbar", "pbar", "band"]:
        assert ds[name].dims == (name,)
    assert ds["label"].dims == ("td", "bbar", "pbar")
    for name in ["dr", "eth"]:
        assert ds[name].dims == ("band",)
    with h5py.File(small_catalogue, "r") as f:
        for name in ["actband", "r_min", "r_max", "fuel", "fkt_fuel", "burns", "slides", "thrust_time", "err_est",
                     "status"]:
            assert ds[name].dims == ("td", "bbar", "pbar", "band")
            assert ds[name].attrs["units"] == f[name].attrs["units"].decode() if isinstance(
                f[name].attrs["units"], bytes) else f[name].attrs["units"]
            np.testing.assert_array_equal(ds[name].values, f[name][()])
    assert json.loads(ds["run_config"].item())["orbits"] == 20.0
