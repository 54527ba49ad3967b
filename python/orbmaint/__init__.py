"""orbmaint from Python: LEO orbit-maintenance trajectories, band-map catalogues, lookups, the GEO study.

The functions call the same C++ entry points as the ``orbmaint`` command line, so every number is
the one ``orbmaint ... --json`` prints, to the last bit.

Units are the thesis's nondimensional ones (Gardner 1994, Appendix B) unless a name says otherwise:
length r_b (the base radius), mass m_b (the initial mass), time t_b = sqrt(r_b^3/mu) so that one
orbit is 2*pi, energy mu/r_b, force m_b r_b/t_b^2. Names ending in ``_km``, ``_deg``, ``_s``,
``_m_s`` carry those units.

Errors: bad input raises ``ValueError`` with the command line's one-line message (the parameter
and what it may be; a flag the command line names, such as ``--out``, as this module's argument,
``out``), and nothing is written; other failures raise ``RuntimeError``.

Example::

    import orbmaint
    run = orbmaint.simulate(td=75, bbar=24039.01513, pbar=0.7902309754, band_km=13.75, orbits=50)
    print(run.actband, run.fuel_over_fkt, run.status)
    table = orbmaint.Lookup("out/thesis-1994.h5")
    print(table.solve(label="234", band=0.0086)["solutions"][0]["dr"])
"""

import os as _os

import numpy as _np

from . import _orbmaint

__version__ = _orbmaint.__version__

__all__ = ["simulate", "SimulationResult", "catalogue", "open_catalogue", "Lookup", "geo"]

# The series columns (as ``orbmaint simulate --series`` writes them) and their units.
SERIES_UNITS = {
    "orbit": "orbits (t / 2 pi)",
    "radius": "r_b",
    "velocity": "r_b/t_b",
    "fuel": "m_b (fuel used so far)",
    "energy": "mu/r_b (specific energy)",
    "sma": "r_b (semi-major axis)",
    "ecc": "1 (eccentricity)",
    "apogee": "r_b",
    "perigee": "r_b",
    "period": "t_b",
    "drag": "m_b r_b/t_b^2",
    "gamma_deg": "deg (flight-path angle)",
    "thrust": "m_b r_b/t_b^2",
    "fkt_fuel": "m_b (forced-Keplerian fuel so far)",
}


def _number(name, value, *, positive=False, check_finite=True):
    """value as a finite float, or ValueError naming the parameter (as the command line does).
    check_finite=False passes NaN and infinities on, to the library's own message for them."""
    if isinstance(value, (bool, _np.bool_)) or isinstance(value, (str, bytes)) or value is None:
        raise ValueError(f"{name}: must be a number" + (" > 0" if positive else "") + f", not {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, not {value!r}") from None
    if check_finite and (not _np.isfinite(x) or (positive and not x > 0)):
        raise ValueError(f"{name}: must be a finite number" + (" > 0" if positive else "") + f", not {value!r}")
    return x


def _parameter(name, value):
    """An optional spacecraft parameter (td, bbar, pbar): None, or a number (ValueError naming it)."""
    if value is None:
        return None
    if isinstance(value, (bool, _np.bool_)) or _np.ndim(value) != 0:
        raise ValueError(f"{name}: must be a number, not {value!r}")
    return _number(name, value, check_finite=False)


def _whole(name, value, lo, hi):
    """value as an int in [lo, hi] (an integral float such as 1e3 too), or ValueError naming it."""
    allowed = f"{name}: must be an integer from {lo} to {hi}"
    if isinstance(value, (bool, _np.bool_)) or not isinstance(value, (int, float, _np.integer, _np.floating)):
        raise ValueError(f"{allowed}, not {value!r}")
    if not (lo <= value <= hi and float(value).is_integer()):  # NaN fails the first test
        raise ValueError(f"{allowed}, not {value!r}")
    return int(value)


def _flag(name, value):
    """A yes/no argument: True or False (NumPy's too), or ValueError naming it: bool("no") is True."""
    if not isinstance(value, (bool, _np.bool_)):
        raise ValueError(f"{name}: must be True or False, not {value!r}")
    return bool(value)


# The command line's flags in messages the library shares with it, as this module's keywords.
_KEYWORDS = (("--force", "force=True"), ("--resume", "resume=True"), ("--settled", "settled=True"),
             ("--verify", "verify=True"), ("--refine", "refine=True"), ("--horizon", "horizon"),
             ("--mission-orbits", "mission_orbits"), ("mission-orbits", "mission_orbits"), ("--label", "label"),
             ("--scan-points", "scan_points"), ("scan-points", "scan_points"),
             ("legacy-input", "legacy_input"))


def _python_spelling(error):
    """A ValueError of the command line's wording with its flags as this module's keywords."""
    text = str(error)
    for flag, keyword in _KEYWORDS:
        text = text.replace(flag, keyword)
    return ValueError(text)


def _path_or_dict(config):
    """A run file as a path (str or os.PathLike) or as a dict, for the C++ side."""
    if isinstance(config, (str, bytes, _os.PathLike)):
        return _os.fsdecode(config)
    return config  # a dict, or anything else for the C++ side to refuse


class SimulationResult:
    """One trajectory: the fields of ``orbmaint simulate --json`` as attributes.

    Attributes (units as in the module docstring):
      actband      actual band max r - min r over the run, r_b
      r_min, r_max smallest and largest radius, r_b
      fuel         fuel used (m0 - m at the end), m_b
      fkt_fuel     fuel of the forced-Keplerian trajectory over the same time, m_b
      fuel_over_fkt  fuel / fkt_fuel (0 when fkt_fuel is 0)
      burns, slides  entries into BURN and into SLIDE (legacy law: thrust-on switches, 0)
      thrust_time, slide_time  time with thrust on, and in SLIDE, t_b
      t_end        time reached, t_b;  orbits_done  t_end / 2 pi
      steps, rhs_evals, events  integrator work and located events
      status       "ok", "budget_exhausted", "decayed" or "propellant_exhausted"
      horizons     with horizons: a list of dicts, one per horizon: orbits, actband, r_min, r_max, fuel,
                   burns, slides, status over [0, orbits]
      exhausted_orbit  with a dry mass: the orbit at which the propellant ran out (None while it lasts)
      settled, settle_orbit, settled_actband, fuel_per_orbit  with settle_window or until_settled:
                   whether the band settled, the last orbit at which it grew, the band then (r_b),
                   and the fuel per orbit since (m_b); lifetime_orbits with a dry mass: how long the
                   propellant lasts at that rate (README "Long missions")
      inputs       the settings as given plus the defaults that applied (a run file: pass it back
                   as ``simulate(**result.inputs)`` to reproduce the run)
      resolved     every nondimensional number the run used
      series       with series=True: dict column -> NumPy array (SERIES_UNITS lists the columns),
                   one row every print_interval orbits; else None
      arcs         with series=True: the thrusting arcs, dict with "orbit_begin", "orbit_end"
                   (orbits), "mode" ("burn" or "slide") -> NumPy arrays; else None
    """

    def __init__(self, fields, series=None, arcs=None, integration_interval=None):
        self._fields = fields
        for key, value in fields.items():
            setattr(self, key, value)
        self.series = series
        self.arcs = arcs
        # time.monotonic() seconds at which the integration started and ended (the GIL is free in between).
        self._integration_interval = integration_interval

    def to_dict(self):
        """The JSON object ``orbmaint simulate --json`` prints for this run (without series)."""
        return dict(self._fields)

    def __repr__(self):
        return (f"SimulationResult(actband={self.actband!r}, fuel={self.fuel!r}, fkt_fuel={self.fkt_fuel!r}, "
                f"burns={self.burns!r}, slides={self.slides!r}, status={self.status!r})")


def simulate(*, series=False, config=None, legacy_input=None, **settings):
    """Propagate one LEO maintenance trajectory, as ``orbmaint simulate --json``.

    settings: the keys of a simulate run file, with the same defaults (README "orbmaint simulate",
      ``orbmaint simulate --help``): td (T/D, >= 0) [75], bbar (B/(rho_b r_b)) [24039.01513],
      pbar (V_b/(g0 Isp)) [0.7902309754], beta_bar (r_b / scale height) [140.728674],
      alpha_deg (thrust elevation, deg) [70], r0 (r_b) [1], m0 (m_b) [1], dr (r_b) [0.001035681],
      eth (mu/r_b) [-0.499492695] or band_km (km: dr = (band/2)/r_b, E_th = -1/(2(1+dr))),
      rb_km (km) [6638.137], orbits [50], law ("sliding" or "legacy"), integrator ("taylor",
      "dopri5", "rk4", "cvode", "cvode-bdf"), tol [1e-12], steps_per_orbit [5000],
      print_interval (orbits) [0.1 with series], decay_floor (r_b) [0.985], max_steps [1e8],
      max_events [1e6]; the sliding law's long-mission settings dry_mass (m_b, 0 <= dry_mass < m0)
      [0: none], horizons (a list of orbits, increasing, <= orbits), settle_window (orbits) [0: off]
      and until_settled (bool) [False]; or instead of td/bbar/pbar/beta_bar/rb_km a dimensional
      spacecraft={"mass_kg", "area_m2", "cd", "thrust_n" or "thrust_to_drag", "isp_s",
      "rb_km" or "altitude_km", "rho_b_kg_m3", "scale_height_km", optional "mu_km3_s2", "g0_m_s2",
      "dry_mass_kg" or "propellant_kg"}.
    series: also return the series (every print_interval orbits) and the thrusting arcs as NumPy
      arrays, the numbers ``--series`` and ``--arcs`` write.
    config: a run file (path) under the settings, as ``--config``; legacy_input: the 1994
      nine-line input file (path) under both, as ``--legacy-input``.

    Returns a SimulationResult. The GIL is released while the trajectory is integrated, so
    threads run simulations in parallel. In the main thread a long integration lets Python's signal
    handlers run every 20 ms: Ctrl-C stops it within a few hundred steps with KeyboardInterrupt,
    and a handler set with ``signal.signal`` runs (what it raises ends the call). Simulations in
    other threads run to their end, as Python code there would.
    """
    try:
        out = _orbmaint.simulate(settings, "" if config is None else _os.fsdecode(config),
                                 "" if legacy_input is None else _os.fsdecode(legacy_input), _flag("series", series))
    except _orbmaint.InvalidInputError as e:
        raise _python_spelling(e) from None
    s = a = None
    if series:
        s = out["series"]
        arcs = out["arcs"]
        a = {"orbit_begin": arcs["orbit_begin"], "orbit_end": arcs["orbit_end"],
             "mode": _np.where(arcs["slide"], "slide", "burn").astype("<U5")}
    return SimulationResult(out["json"], s, a, out["integration_interval"])


def catalogue(config, out, threads=None, resume=False, force=False, progress=True, checkpoint_every=1000):
    """Compute a band-map catalogue into an HDF5 file, as ``orbmaint catalogue --config CONFIG --out OUT``.

    config: the catalogue run file, a path or a dict (README "orbmaint catalogue"); out: the HDF5
      file, written beside and renamed into place when complete; threads: OpenMP threads (1-1024,
      default all cores; the file does not depend on it); resume: continue from OUT.checkpoint;
      force: replace an existing OUT; progress: a progress bar on a terminal's stderr;
      checkpoint_every: points per checkpoint batch.

    Returns the summary of ``--json`` as a dict: out, configs, bands, points, resumed_points (of
    them, taken from the checkpoint by resume), seconds (wall time of the build), max_err_est_ok
    (relative ACTBAND; None without error estimates or without an ok point), status (counts of ok,
    ill_conditioned, budget_exhausted, decayed, and propellant_exhausted where it can occur; with
    horizons, over the whole run). Open the file with open_catalogue() or Lookup().

    The call keeps the GIL (the build writes HDF5, which h5py shares and which is not thread-safe),
    so other Python threads wait for it; the points run on the OpenMP pool. SIGINT or SIGTERM stops
    it after the batch in flight (RuntimeError; call again with resume=True). Calls of
    catalogue() and geo() from several threads take turns.
    """
    threads = None if threads is None else _whole("threads", threads, 1, 1024)
    checkpoint_every = _whole("checkpoint_every", checkpoint_every, 1, 1000000)
    try:
        return _orbmaint.catalogue(_path_or_dict(config), _os.fsdecode(out), threads, _flag("resume", resume),
                                   _flag("force", force), _flag("progress", progress), checkpoint_every)
    except _orbmaint.InvalidInputError as e:
        raise _python_spelling(e) from None
    except RuntimeError as e:
        if str(e).startswith("interrupted by "):  # the command line prints the command that continues
            raise RuntimeError(f"{e}; to continue, call catalogue() again with resume=True") from None
        raise


def open_catalogue(path):
    """A catalogue file as an ``xarray.Dataset`` (engine h5netcdf), read into memory.

    Dimensions td, bbar, pbar, band (and horizon in a mission catalogue), each with its values as
    its coordinate (band: the ordered band in km), so ``ds.actband.sel(td=75)`` and ``ds.interp``
    work directly; label (bytes, on td, bbar, pbar), dr (r_b) and eth (mu/r_b) (on band) are
    auxiliary coordinates; variables actband, r_min, r_max (r_b), fuel, fkt_fuel (m_b), burns,
    slides (int32), thrust_time (t_b), err_est (a bound on the relative ACTBAND error; NaN when not estimated), status (int32:
    0 ok, 1 ill_conditioned, 2 budget_exhausted, 3 decayed, 4 propellant_exhausted), on
    (td, bbar, pbar, band[, horizon]); run_config, the resolved run file (JSON text). Every variable
    has units and long_name attributes (README "The catalogue file"). For a large file, open it
    with ``xarray.open_dataset(path, engine="h5netcdf")`` instead: that reads lazily, chunk by chunk.
    """
    import xarray as xr

    path = _os.fsdecode(path)
    try:  # a file that is not a catalogue is refused as Lookup refuses it, in one line
        _orbmaint.Lookup(path, 0.0, False)
    except _orbmaint.InvalidInputError as e:
        raise _python_spelling(e) from None
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


class Lookup:
    """A catalogue opened to answer ``orbmaint lookup`` queries.

    ``Lookup(path)`` reads the run file and coordinates (``orbmaint::leo::Catalogue::open``); each
    query reads the values of the configurations it uses the first time one needs them (one on the
    grid, up to 8 around an off-grid spacecraft) and builds their interpolants (``LookupTable``),
    so a query costs microseconds once its configurations are in memory, on a file of any size.
    """

    def __init__(self, path, horizon=None, settled=False):
        """horizon: the mission catalogue's horizon to answer from, orbits (``--horizon``; None: its
        first); settled: answer from its settled band instead (``--settled``)."""
        self.path = _os.fsdecode(path)
        horizon = 0.0 if horizon is None else _number("horizon", horizon, positive=True)
        try:
            self._table = _orbmaint.Lookup(self.path, horizon, _flag("settled", settled))
        except _orbmaint.InvalidInputError as e:
            raise _python_spelling(e) from None

    @property
    def labels(self):
        """The configuration labels, in the catalogue's order."""
        return self._table.labels

    @property
    def rb_km(self):
        """The base radius r_b of the catalogue, km."""
        return self._table.rb_km

    def solve(self, *, band, label=None, td=None, bbar=None, pbar=None, spacecraft=None, band_units="nondim",
              verify=False, refine=False, mission_orbits=None, scan_points=None):
        """The control settings (dr, E_th) whose ACTBAND is ``band``, as ``orbmaint lookup --json``.

        Give exactly one of label (e.g. "234" or 234), td/bbar/pbar (nondimensional), spacecraft (a
        simulate run file: path or dict). A grid configuration is answered from the catalogue; any
        other spacecraft by simulating it along the ordered-band line (the GIL is released).
        band: the requested actual band, in band_units ("nondim": r_b, or "km").
        verify: on the grid, re-simulate each solution (verified_actband, verified_rel_error);
        refine: on the grid, solve for dr by simulation to 1e-9 relative (refine_*, refined_* keys).
        mission_orbits: keep only settings whose band and propellant last this many orbits
        (``--mission-orbits``; a mission catalogue's solutions also carry bands_by_horizon).
        scan_points: off the grid, the settings scanned along the ordered-band line (2 to 1e6)
        [800] (``--scan-points``); with a label, which the grid answers, it is refused.

        Returns the CLI's JSON object as a dict (the same library function builds both; its nulls
        are None): catalogue, band and band_km (the requested actual band, ACTBAND, in r_b and km),
        td, bbar, pbar, method ("catalogue" or "simulation"), orbits, cells and weights (the
        configurations used), skipped_intervals, reachable_band (r_b) and
        reachable_band_km, solutions (each with dr (r_b), eth (mu/r_b), band_km (ordered band, km),
        actband (r_b), fuel and fkt_fuel (m_b), most_fuel_efficient, and grid_dr on the grid or
        scan_dr, rel_error and the simulated radii and thrust time off it); off the grid also scan,
        jumps and catalogue_estimates; units for a dimensional spacecraft (then also *_kg keys);
        propellant and per solution propellant_short for a spacecraft with its own dry mass. A
        spacecraft that gives an atmosphere, thrust angle, r_b, m0, r0, law or orbits other than the
        catalogue's, or more propellant than a catalogue with a dry mass had, raises ValueError.
        """
        mission_orbits = 0.0 if mission_orbits is None else _number("mission_orbits", mission_orbits, positive=True)
        scan_points = 0 if scan_points is None else _whole("scan_points", scan_points, 2, 1000000)
        try:
            td, bbar, pbar = (_parameter(k, v) for k, v in (("td", td), ("bbar", bbar), ("pbar", pbar)))
            return self._table.solve(_number("band", band, check_finite=False), label, td, bbar, pbar,
                                     _spacecraft(spacecraft), _band_units(band_units), _flag("verify", verify),
                                     _flag("refine", refine), mission_orbits, scan_points)
        except _orbmaint.InvalidInputError as e:
            raise _python_spelling(e) from None

    def solve_many(self, bands, *, label=None, td=None, bbar=None, pbar=None, spacecraft=None, band_units="nondim"):
        """The catalogue's answer (no simulation) for each band of a NumPy array, for one spacecraft.

        Returns a dict of NumPy arrays, one row per solution: index (the position in ``bands`` of
        the band it answers), dr, eth, band_km, actband, fuel, fkt_fuel, grid_dr (shape (n, 2)),
        most_fuel_efficient; and n_solutions (one per band). On the grid, row k is solution j of
        ``solve(band=bands[index[k]], ...)["solutions"]``; off it, of its ``["catalogue_estimates"]``
        (the interpolated first estimates), with the same numbers, in the same order.
        """
        td, bbar, pbar = (_parameter(k, v) for k, v in (("td", td), ("bbar", bbar), ("pbar", pbar)))
        try:
            bands = _np.ravel(_np.asarray(bands, dtype=float))
        except (TypeError, ValueError):
            raise ValueError(f"bands: must be an array of numbers, not {bands!r}") from None
        try:
            return self._table.solve_many(bands, label, td, bbar, pbar, _spacecraft(spacecraft), _band_units(band_units))
        except _orbmaint.InvalidInputError as e:
            raise _python_spelling(e) from None

    def __repr__(self):
        return f"Lookup({self.path!r}: {len(self.labels)} configurations)"


def _band_units(band_units):
    if not isinstance(band_units, str):
        raise ValueError(f"band_units: must be nondim or km, not {band_units!r}")
    return band_units


def _spacecraft(spacecraft):
    return None if spacecraft is None else _path_or_dict(spacecraft)


def geo(config, out, threads=None, force=False):
    """The GEO two-burn station-acquisition study (Chouw 2013), as ``orbmaint geo --config CONFIG --out OUT``.

    config: the study's run file, a path or a dict (README "orbmaint geo"); out: the HDF5 file
    (written beside, then renamed); threads: OpenMP threads (1-1024, default all cores);
    force: replace an existing OUT.

    Returns the summary of ``orbmaint geo --json`` as a dict (drift in deg/day, delta-V in m/s,
    eccentricity, longitude in deg east, times in UTC and hours), with seconds (wall time of the
    sweep) and out.

    A study has no checkpoint: Ctrl-C (SIGINT) stops it within a point (or before its file is
    committed), writes nothing and raises KeyboardInterrupt. A handler set with ``signal.signal``
    runs instead; unless it raises, the call then raises RuntimeError ``interrupted by SIGINT: ...``,
    as it does for SIGTERM. A signal after the file is committed comes to Python after the call.
    Calls of geo() and catalogue() from several threads take turns (their signal handling nests);
    the sweep uses every core anyway.
    """
    threads = None if threads is None else _whole("threads", threads, 1, 1024)
    try:
        return _orbmaint.geo(_path_or_dict(config), _os.fsdecode(out), threads, _flag("force", force))
    except _orbmaint.InvalidInputError as e:
        raise _python_spelling(e) from None
