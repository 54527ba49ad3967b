"""The catalogue file as xarray users open it: selection by value on every catalogue the suite
builds, and a catalogue of 20 001 bands (more than a compact HDF5 attribute could hold of its run
file) written, opened, selected and looked up from; a lookup reads only the configurations it uses."""
import json
import shutil

import h5py
import numpy as np
import pytest
import xarray as xr

import orbmaint
from conftest import cli, cli_json


@pytest.mark.parametrize("which", ["small_catalogue", "thesis_catalogue", "mission_catalogue"])
def test_actband_sel_td_75(which, request):
    path = request.getfixturevalue(which)
    path = path[0] if isinstance(path, tuple) else path
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        a = ds.actband.sel(td=75)
        assert a.dims[:3] == ("bbar", "pbar", "band")
        assert float(a.td) == 75.0
        # The labels count from 1 along each axis: T/D 75 is the first digit of its configurations.
        label = a.label.values.reshape(-1)[0].decode()
        assert label in orbmaint.Lookup(path).labels
        assert label[0] == str(list(ds.td.values).index(75.0) + 1)
        one = ds.actband.sel(td=75, bbar=ds.bbar.values[0], pbar=ds.pbar.values[0])
        assert one.label.item().decode() == label
        assert one.dims[0] == "band"


def test_20001_bands(tmp_path):
    # 1 configuration, 0 ... 50 km by 2.5 m, 2 orbits and no trust runs: seconds of computing.
    config = {"grid": {"td": [75], "b_kg_m2": [150], "isp_s": [1000]},
              "bands": {"band_km": {"start": 0, "stop": 50, "step": 0.0025}}, "orbits": 2,
              "trust": {"error_estimate": False, "conditioning": False}}
    out = tmp_path / "wide.h5"
    summary = orbmaint.catalogue(config, out, progress=False)
    assert summary["points"] == 20001
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert dict(ds.sizes) == {"td": 1, "bbar": 1, "pbar": 1, "band": 20001}
        assert len(ds.run_config.item()) > 65536  # beyond what the old compact attribute could hold
        assert json.loads(ds.run_config.item())["orbits"] == 2.0
        a = ds.actband.sel(td=75).squeeze()
        assert a.dims == ("band",) and a.size == 20001
        assert ds.actband.encoding["chunksizes"] == (1, 1, 1, 1024)
        assert float(ds.actband.sel(td=75, band=25.0).squeeze()) == float(a.values[10000])
        band, dr = float(a.values[12345]), float(ds.dr.values[12345])
    # Read by the lookup: from the command line and from Python, the same answer.
    look = cli_json("lookup", "--catalogue", out, "--label", "111", "--band", repr(band))
    assert look["solutions"] and look["method"] == "catalogue"
    assert any(s["dr"] == dr for s in look["solutions"])  # the grid point asked for is a solution
    py = orbmaint.Lookup(out).solve(band=band, label="111")
    assert [s["dr"] for s in py["solutions"]] == [s["dr"] for s in look["solutions"]]
    assert all(np.isclose(s["actband"], band, rtol=1e-12) for s in look["solutions"])


def test_lookup_reads_only_the_configurations_it_uses(small_catalogue, tmp_path):
    path = tmp_path / "damaged.h5"
    shutil.copy(small_catalogue, path)
    with h5py.File(path, "r+") as f:  # configuration 222 (the last) gets a status that does not exist
        d = f["status"][()]
        d[1, 1, 1, 0] = 49
        f["status"][...] = d
    table = orbmaint.Lookup(path)
    assert table.solve(band=0.004, label="111")["method"] == "catalogue"  # 222 is not read
    with pytest.raises(ValueError, match="status at configuration 222, band 0 is not 0..3"):
        table.solve(band=0.004, label="222")
    # The same refusal from the command line, which reads the same configuration.
    rc, out, err = cli("lookup", "--catalogue", path, "--label", "222", "--band", "0.004")
    assert rc == 2 and "status at configuration 222, band 0 is not 0..3" in err
