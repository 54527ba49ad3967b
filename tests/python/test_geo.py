"""orbmaint.geo against `orbmaint geo --json` of the same build: the same summary and the same file."""
import os

import orbmaint
from conftest import CONFIGS, cli_json
from identical import assert_identical, assert_same_file


def test_geo_identical_to_cli(tmp_path):
    config = os.path.join(CONFIGS, "chouw-2013-run-a.json")
    expected = cli_json("geo", "--config", config, "--out", tmp_path / "cli.h5")
    got = orbmaint.geo(config, tmp_path / "py.h5", threads=1)
    for s in (expected, got):
        assert s.pop("seconds") > 0
        s.pop("out")
    assert_identical(got, expected)
    assert_same_file(tmp_path / "cli.h5", tmp_path / "py.h5")
    assert sorted(os.listdir(tmp_path)) == ["cli.h5", "py.h5"]
    # force replaces the file with the same one.
    orbmaint.geo(config, tmp_path / "py.h5", force=True)
    assert_same_file(tmp_path / "cli.h5", tmp_path / "py.h5")
