"""Bad input raises ValueError with the command line's one-line message and writes nothing;
runtime failures raise RuntimeError with the CLI's message."""
import json
import os

import numpy as np
import pytest

import orbmaint
from conftest import CONFIGS, DATA, cli, cli_bad_input


def message(excinfo):
    return str(excinfo.value)


# Settings the resolver refuses: the same message as a run file holding them, which names the key
# as the file's (config.td), where the call names it as its keyword (td).
BAD_SETTINGS = [
    {"orbitz": 5},
    {"td": -1.0},
    {"orbits": "many"},
    {"td": [1, 2]},
    {"alpha_deg": 95.0},
    {"law": "fast"},
    {"integrator": "euler"},
    {"law": "legacy", "integrator": "dopri5"},
    {"band_km": 10.0, "dr": 0.001},
    {"max_steps": 2.5},
    {"spacecraft": {"mass_kg": 1.0}},
    {"spacecraft": {"mass_kg": 100.0, "area_m2": 1.0, "cd": 2.2, "thrust_n": 0.1, "isp_s": 1000.0,
                    "altitude_km": 300.0, "rho_b_kg_m3": 1e-11, "scale_height_km": 50.0}, "td": 75.0},
]


@pytest.mark.parametrize("settings", BAD_SETTINGS, ids=lambda s: json.dumps(s)[:40])
def test_simulate_bad_settings(settings, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(settings))
    expected = cli_bad_input("simulate", "--config", path)
    with pytest.raises(ValueError) as e:
        orbmaint.simulate(**settings)
    assert "config." + message(e) == expected
    with pytest.raises(ValueError) as e:
        orbmaint.simulate(config=path)
    assert message(e) == expected


def test_simulate_malformed_and_legacy_files():
    malformed = os.path.join(DATA, "malformed.json")
    with pytest.raises(ValueError) as e:
        orbmaint.simulate(config=malformed)
    assert message(e) == cli_bad_input("simulate", "--config", malformed)
    short = os.path.join(DATA, "short.input")
    with pytest.raises(ValueError) as e:
        orbmaint.simulate(legacy_input=short)
    assert message(e) == cli_bad_input("simulate", "--legacy-input", short)


def test_simulate_python_only_checks():
    with pytest.raises(ValueError, match=r"^print_interval: must be > 0 orbits with series=True$"):
        orbmaint.simulate(series=True, print_interval=0.0)
    with pytest.raises(ValueError, match=r"^td: must be a number, string, bool, list or dict, not a Python object$"):
        orbmaint.simulate(td=object())
    with pytest.raises(ValueError, match=r"^spacecraft: keys must be strings$"):
        orbmaint.simulate(spacecraft={1: 2})


def test_catalogue_bad_input_writes_nothing(tmp_path):
    with open(os.path.join(DATA, "small-catalogue.json")) as f:
        base = json.load(f)
    out = tmp_path / "out" / "c.h5"
    out.parent.mkdir()
    for config in [dict(base, orbitz=5), dict(base, grid=dict(base["grid"], td=[])), dict(base, alpha_deg=95),
                   dict(base, bands={"band_km": {"start": 40, "stop": 0, "step": 3}})]:
        path = tmp_path / "bad.json"
        path.write_text(json.dumps(config))
        expected = cli_bad_input("catalogue", "--config", path, "--out", out, "--quiet")
        for given in (config, path):
            with pytest.raises(ValueError) as e:
                orbmaint.catalogue(given, out, progress=False)
            assert message(e) == expected
        assert os.listdir(out.parent) == []
    small = os.path.join(DATA, "small-catalogue.json")
    nowhere = "/nonexistent-dir/c.h5"
    with pytest.raises(ValueError) as e:
        orbmaint.catalogue(small, nowhere)
    assert message(e) == cli_bad_input("catalogue", "--config", small, "--out", nowhere, "--quiet")
    with pytest.raises(ValueError, match=r"^threads: must be an integer from 1 to 1024, not 0$"):
        orbmaint.catalogue(small, out, threads=0)
    with pytest.raises(ValueError, match=r"^config: must be a path or a dict$"):
        orbmaint.catalogue(["grid"], out)
    assert os.listdir(out.parent) == []


def test_catalogue_existing_output(small_catalogue, tmp_path):
    small = os.path.join(DATA, "small-catalogue.json")
    before = os.path.getmtime(small_catalogue)
    with pytest.raises(ValueError) as e:
        orbmaint.catalogue(small, small_catalogue)
    # The command line's message, with its flag spelled as the keyword that does the same here.
    assert cli_bad_input("catalogue", "--config", small, "--out", small_catalogue, "--quiet") == \
        f"out: '{small_catalogue}' exists: use --force to replace it"
    assert message(e) == f"out: '{small_catalogue}' exists: use force=True to replace it"
    assert os.path.getmtime(small_catalogue) == before


@pytest.mark.parametrize("kwargs, expected", [
    ({"threads": 10**30}, r"^threads: must be an integer from 1 to 1024, not 10{30}$"),
    ({"threads": 2.5}, r"^threads: must be an integer from 1 to 1024, not 2\.5$"),
    ({"checkpoint_every": -1}, r"^checkpoint_every: must be an integer from 1 to 1000000, not -1$"),
    ({"checkpoint_every": 1.7}, r"^checkpoint_every: must be an integer from 1 to 1000000, not 1\.7$"),
    ({"checkpoint_every": "x"}, r"^checkpoint_every: must be an integer from 1 to 1000000, not 'x'$"),
])
def test_catalogue_bad_arguments(kwargs, expected, tmp_path):
    out = tmp_path / "c.h5"
    with pytest.raises(ValueError, match=expected):
        orbmaint.catalogue(os.path.join(DATA, "small-catalogue.json"), out, progress=False, **kwargs)
    assert os.listdir(tmp_path) == []


def test_lookup_bad_arguments(small_catalogue):
    with pytest.raises(ValueError, match=r"^horizon: must be a finite number > 0, not 0$"):
        orbmaint.Lookup(small_catalogue, horizon=0)
    with pytest.raises(ValueError, match=r"^horizon: must be a number > 0, not 'abc'$"):
        orbmaint.Lookup(small_catalogue, horizon="abc")
    table = orbmaint.Lookup(small_catalogue)
    for band, expected in (("abc", r"^band: must be a number, not 'abc'$"), (None, r"^band: must be a number, not None$")):
        with pytest.raises(ValueError, match=expected):
            table.solve(band=band, label="111")
    with pytest.raises(ValueError, match=r"^band_units: must be nondim or km, not None$"):
        table.solve(band=0.005, label="111", band_units=None)
    with pytest.raises(ValueError, match=r"^mission_orbits: must be a finite number > 0, not 0$"):
        table.solve(band=0.005, label="111", mission_orbits=0)
    # The command line's refusal, in the keyword's name.
    expected = cli_bad_input("lookup", "--catalogue", small_catalogue, "--label", "111", "--band", "0.005",
                             "--scan-points", "50")
    assert expected == "scan_points: applies off the grid only: a label is answered from the catalogue"
    with pytest.raises(ValueError) as e:
        table.solve(band=0.005, label="111", scan_points=50)
    assert message(e) == expected
    with pytest.raises(ValueError, match=r"^scan_points: must be an integer from 2 to 1000000, not 1$"):
        table.solve(band=0.005, td=80.0, bbar=24039.01513, pbar=0.7902309754, scan_points=1)
    # A yes/no keyword takes True or False: bool("no") would be True.
    for keyword in ("verify", "refine"):
        with pytest.raises(ValueError, match=rf"^{keyword}: must be True or False, not 'no'$"):
            table.solve(band=0.005, label="111", **{keyword: "no"})
    with pytest.raises(ValueError, match=r"^settled: must be True or False, not 1$"):
        orbmaint.Lookup(small_catalogue, settled=1)
    with pytest.raises(ValueError, match=r"^series: must be True or False, not 'yes'$"):
        orbmaint.simulate(series="yes")


def test_catalogue_output_is_a_directory(tmp_path):
    """An output that is a directory is refused before any work (the shared output writer's check),
    with the command line's message, and nothing is left behind."""
    small = os.path.join(DATA, "small-catalogue.json")
    target = tmp_path / "a-directory"
    target.mkdir()
    expected = cli_bad_input("catalogue", "--config", small, "--out", target, "--force", "--quiet")
    assert "is a directory" in expected
    with pytest.raises(ValueError) as e:
        orbmaint.catalogue(small, target, force=True, progress=False)
    assert message(e) == expected
    assert sorted(os.listdir(tmp_path)) == ["a-directory"] and os.listdir(target) == []


def test_lookup_bad_input(small_catalogue, tmp_path):
    missing = tmp_path / "missing.h5"
    with pytest.raises(ValueError) as e:
        orbmaint.Lookup(missing)
    assert message(e) == cli_bad_input("lookup", "--catalogue", missing, "--label", "111", "--band", "0.005")
    not_hdf5 = os.path.join(CONFIGS, "sample-234.json")
    with pytest.raises(ValueError) as e:
        orbmaint.Lookup(not_hdf5)
    assert message(e) == cli_bad_input("lookup", "--catalogue", not_hdf5, "--label", "111", "--band", "0.005")

    table = orbmaint.Lookup(small_catalogue)
    for query, flags in [({"label": "999", "band": 0.005}, ["--label", "999", "--band", "0.005"]),
                         ({"label": "111", "band": -1.0}, ["--label", "111", "--band", "-1"]),
                         ({"td": 1e6, "bbar": 30000.0, "pbar": 1.0, "band": 0.005},
                          ["--td", "1e6", "--bbar", "30000", "--pbar", "1", "--band", "0.005"]),
                         ({"td": -1.0, "bbar": 30000.0, "pbar": 1.0, "band": 0.005},
                          ["--td", "-1", "--bbar", "30000", "--pbar", "1", "--band", "0.005"])]:
        with pytest.raises(ValueError) as e:
            table.solve(**query)
        assert message(e) == cli_bad_input("lookup", "--catalogue", small_catalogue, *flags)
    # The command line refuses "nan" as a flag that is not a number; a float NaN gets the message of
    # any band that is not finite and > 0, the one for -1 above.
    with pytest.raises(ValueError) as e:
        table.solve(label="111", band=float("nan"))
    assert message(e) == cli_bad_input("lookup", "--catalogue", small_catalogue, "--label", "111", "--band", "-1")
    with pytest.raises(ValueError, match=r"^lookup: give exactly one of label, td/bbar/pbar, spacecraft$"):
        table.solve(label="111", td=75.0, band=0.005)
    with pytest.raises(ValueError, match=r"^lookup: give exactly one of label, td/bbar/pbar, spacecraft$"):
        table.solve(band=0.005)
    with pytest.raises(ValueError, match=r"^lookup: td, bbar and pbar go together$"):
        table.solve(td=75.0, band=0.005)
    with pytest.raises(ValueError, match=r"^band_units: must be nondim or km, not 'miles'$"):
        table.solve(label="111", band=5.0, band_units="miles")
    with pytest.raises(ValueError, match=r"^bands\[1\]: must be a finite band > 0$"):
        table.solve_many(np.array([0.005, -1.0]), label="111")
    with pytest.raises(ValueError, match=r"^bands\[1\]: must be below r_b \(6638.137 km\)$"):
        table.solve_many(np.array([0.005, 1.5]), label="111")
    # Arguments of the wrong shape name themselves (not a pybind11 conversion error).
    with pytest.raises(ValueError, match=r"^td: must be a number, not array"):
        table.solve(td=np.array([75.0, 80.0]), bbar=30000.0, pbar=1.0, band=0.005)
    with pytest.raises(ValueError, match=r"^bands: must be an array of numbers, not 'abc'$"):
        table.solve_many("abc", label="111")
    with pytest.raises(ValueError, match=r"^td: integer out of range$"):
        orbmaint.simulate(td=10**400)


def test_geo_bad_input_writes_nothing(tmp_path):
    with open(os.path.join(CONFIGS, "chouw-2013-run-a.json")) as f:
        base = json.load(f)
    out = tmp_path / "out" / "g.h5"
    out.parent.mkdir()
    for config in [dict(base, propagatr="kepler"), dict(base, propagator="euler"), dict(base, ratio="half")]:
        path = tmp_path / "bad.json"
        path.write_text(json.dumps(config))
        expected = cli_bad_input("geo", "--config", path, "--out", out)
        for given in (config, path):
            with pytest.raises(ValueError) as e:
                orbmaint.geo(given, out)
            assert message(e) == expected
        assert os.listdir(out.parent) == []
    existing = tmp_path / "existing.h5"
    existing.write_text("")
    config = os.path.join(CONFIGS, "chouw-2013-run-a.json")
    with pytest.raises(ValueError) as e:
        orbmaint.geo(config, existing)
    assert message(e) == cli_bad_input("geo", "--config", config, "--out", existing).replace("--force", "force=True")
    assert existing.read_text() == ""


def test_lanes_setting_is_checked(monkeypatch, tmp_path):
    """ORBMAINT_LANES that is not a width is refused as on the command line (which test_catalogue.py checks)."""
    monkeypatch.setenv("ORBMAINT_LANES", "3")
    with pytest.raises(ValueError, match=r"^ORBMAINT_LANES: must be 1, 2, 4 or 8 .*, not '3'$"):
        orbmaint.catalogue(os.path.join(DATA, "small-catalogue.json"), tmp_path / "c.h5", progress=False)
    with pytest.raises(ValueError, match=r"^ORBMAINT_LANES: must be 1, 2, 4 or 8 .*, not '3'$"):
        orbmaint.geo(os.path.join(CONFIGS, "chouw-2013-run-a.json"), tmp_path / "g.h5")
    assert os.listdir(tmp_path) == []


def python_child_once_file_exists(call, config, path, then_wait):
    """A Python child running `call` on the run file `config` (its sys.argv[1], as JSON), returned
    `then_wait` seconds after `path` appeared (or it ended, or a minute passed)."""
    import subprocess
    import sys
    import time

    child = "import json, sys, orbmaint\n" + call + "\n"
    proc = subprocess.Popen([sys.executable, "-c", child, json.dumps(config)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while proc.poll() is None and not os.path.exists(path) and time.time() < deadline:
        time.sleep(0.005)
    time.sleep(then_wait)
    return proc


@pytest.mark.parametrize("batch", [1000, 5])
def test_two_sigints_stop_a_catalogue_cleanly(batch, tmp_path):
    """In Python (whose own SIGINT handler stays in place) a first SIGINT stops the build after the
    batch in flight; a second one during that batch is absorbed instead of pulling the temporary
    file away from under the build (or reaching Python's handler, whose KeyboardInterrupt would
    then arrive in the middle of the interruption's traceback). In one batch of 108 points (batch
    1000) the file is completed; in batches of 5 the call raises the interruption, with the way on."""
    import signal
    import time

    with open(os.path.join(DATA, "small-catalogue.json")) as f:
        config = dict(json.load(f), orbits=2000.0,
                      grid={"td": [75, 100, 250], "b_kg_m2": [150, 300], "isp_s": [500, 1000]})
    out = tmp_path / "c.h5"
    proc = python_child_once_file_exists(
        f"orbmaint.catalogue(json.loads(sys.argv[1]), {str(out)!r}, progress=False, checkpoint_every={batch})",
        config, str(out) + ".tmp", 0.1)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    if batch == 1000:
        assert proc.returncode == 0 and stderr == "", stderr
        assert sorted(os.listdir(tmp_path)) == ["c.h5"]
    else:
        last = stderr.strip().splitlines()[-1]
        assert last.startswith("RuntimeError: interrupted by SIGINT: ") and last.endswith(
            "; to continue, call catalogue() again with resume=True") and "KeyboardInterrupt" not in stderr, stderr
        assert sorted(os.listdir(tmp_path)) == ["c.h5.checkpoint"]


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_stops_a_geo_study_at_once(sig, tmp_path):
    """A study has no checkpoint: a signal stops it within a point and nothing is written. SIGINT
    then raises KeyboardInterrupt (Python's handling of it, as after any call), SIGTERM RuntimeError.
    Before, the study ran to its end and wrote its file first."""
    import signal

    with open(os.path.join(CONFIGS, "chouw-2013-run-a.json")) as f:
        config = dict(json.load(f), propagator="rk4", rk4_step_s=60.0)  # seconds of work on one thread
    out = tmp_path / "g.h5"
    # 0.2 s after the lock: into the sweep.
    proc = python_child_once_file_exists(f"orbmaint.geo(json.loads(sys.argv[1]), {str(out)!r}, threads=1)",
                                         config, str(out) + ".lock", 0.2)
    proc.send_signal(getattr(signal, sig))
    _, stderr = proc.communicate(timeout=120)
    last = stderr.strip().splitlines()[-1]
    if sig == "SIGINT":
        assert last == "KeyboardInterrupt" and proc.returncode == -signal.SIGINT, (proc.returncode, stderr)
    else:
        assert last == ("RuntimeError: interrupted by SIGTERM: the study stopped and nothing was written "
                        "(a study has no checkpoint)") and proc.returncode == 1, (proc.returncode, stderr)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("settings", [dict(law="legacy", steps_per_orbit=1e6), dict(integrator="rk4", steps_per_orbit=1e6)],
                         ids=["legacy", "rk4"])
def test_a_signal_stops_a_simulation_within_it(sig, settings):
    """simulate() lets Python's signal handlers run while it integrates: a run of hours stops within
    a few hundred steps with what the handler raises (Ctrl-C: KeyboardInterrupt; here a SIGTERM
    handler that exits with status 7). Before, a handler ran only when the integration returned
    (here: after hours; the timeout fails)."""
    import signal
    import subprocess
    import sys

    run = dict(settings, orbits=1e5, pbar=1e-6, max_steps=1e12, max_events=1e12)
    child = ("import json, signal, sys, orbmaint\n"
             "signal.signal(signal.SIGTERM, lambda *_: sys.exit(7))\nprint('integrating', flush=True)\n"
             "orbmaint.simulate(**json.loads(sys.argv[1]))\nprint('returned', flush=True)\n")
    proc = subprocess.Popen([sys.executable, "-c", child, json.dumps(run)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "integrating\n"
    import time
    time.sleep(0.5)  # into the integration (the module is imported; the run takes hours)
    proc.send_signal(getattr(signal, sig))
    try:
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        proc.kill()  # not left running for hours where the signal did not stop it
    assert "returned" not in stdout
    if sig == "SIGINT":
        last = stderr.strip().splitlines()[-1]
        assert last == "KeyboardInterrupt" and proc.returncode == -signal.SIGINT, (proc.returncode, stderr)
    else:
        assert proc.returncode == 7 and stderr == "", (proc.returncode, stderr)


def test_studies_in_two_threads_leave_python_its_ctrl_c(tmp_path):
    """Two geo() calls from two threads take turns (each installs its signal handlers and puts the
    previous ones back); interleaved, the second put the first's handler back, and a later SIGINT
    raised nothing (2 of 3 tries before)."""
    import signal
    import threading
    import time

    config = os.path.join(CONFIGS, "chouw-2013-run-a.json")
    threads = [threading.Thread(target=orbmaint.geo, args=(config, tmp_path / f"g{i}.h5"), kwargs={"threads": 1})
               for i in range(2)]
    threads[0].start()
    time.sleep(0.05)  # into the first study's sweep
    threads[1].start()
    for t in threads:
        t.join()
    assert sorted(os.listdir(tmp_path)) == ["g0.h5", "g1.h5"]
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(2)  # the handler runs at once; the sleep is only reached when it is gone


def test_what_a_signal_handler_raises_during_a_simulation_reaches_the_caller_as_it_is():
    """A handler's exception ends the call unchanged: a ValueError subclass is not mistaken for the
    library's bad-input error (which the package re-spells as a plain ValueError)."""
    import signal

    class Deadline(ValueError):
        pass

    def on_alarm(*_):
        raise Deadline("time is up")

    before = signal.signal(signal.SIGALRM, on_alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        with pytest.raises(Deadline, match="^time is up$"):
            orbmaint.simulate(integrator="rk4", steps_per_orbit=1e6, orbits=1e5, max_steps=1e8, pbar=1e-6)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, before)


def test_lookup_messages_use_keywords(mission_catalogue):
    """The library's messages name the command line's flags; from Python they name the keywords."""
    with pytest.raises(ValueError, match=r"^settled: answers from the settled band: give either settled=True or horizon$"):
        orbmaint.Lookup(mission_catalogue, settled=True, horizon=50)
    with pytest.raises(ValueError, match=r"^settled: cannot be combined with verify=True or refine=True"):
        orbmaint.Lookup(mission_catalogue, settled=True).solve(band=0.005, label="111", verify=True)
    with pytest.raises(ValueError, match=r"^mission_orbits: must be a number of orbits in \(0, 200\]"):
        orbmaint.Lookup(mission_catalogue).solve(band=0.005, label="111", mission_orbits=3000)


def test_open_catalogue_refuses_what_is_not_a_catalogue(tmp_path):
    """As Lookup does, in one line: a missing file, a file that is not HDF5, a GEO study."""
    study = tmp_path / "g.h5"
    orbmaint.geo(os.path.join(CONFIGS, "chouw-2013-run-a.json"), study)
    for path, said in ((tmp_path / "missing.h5", "cannot read"), (os.path.join(CONFIGS, "thesis-1994.json"),
                                                                   "is not an HDF5 file"), (study, "is a GEO study")):
        with pytest.raises(ValueError) as e:
            orbmaint.open_catalogue(path)
        assert said in message(e) and "\n" not in message(e)
