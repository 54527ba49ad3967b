// python/orbmaint_module.cpp: the compiled half of the Python package (`orbmaint._orbmaint`).
//
// Every call is one library function the command line calls too (leo::run_simulation,
// leo::run_catalogue, leo::lookup, geo::run_geo), so a result from Python is the CLI's result, key
// for key. Python settings are converted to nlohmann::json and fed to the same resolver; results are
// converted back from the same JSON the CLI prints. The documented Python API (keyword arguments,
// docstrings, result objects) is in orbmaint/__init__.py.
//
// Errors: leo::InvalidInput (bad input, exit status 2 on the command line) becomes ValueError (its
// subclass InvalidInputError, which the package re-raises as a plain ValueError in its own words)
// with the same one-line message; any other C++ exception becomes RuntimeError.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "orbmaint/io/config.hpp"
#include "orbmaint/io/geo/geo_run.hpp"
#include "orbmaint/io/leo/catalogue_run.hpp"
#include "orbmaint/io/leo/lanes_setting.hpp"
#include "orbmaint/io/leo/lookup_request.hpp"
#include "orbmaint/io/leo/simulate_run.hpp"
#include "orbmaint/io/report.hpp"
#include "orbmaint/io/sweep.hpp"
#include "orbmaint/version.hpp"

namespace py = pybind11;
using nlohmann::json;
using orbmaint::leo::InvalidInput;

namespace {

// ---- JSON <-> Python ---------------------------------------------------------------------------

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: {
      // The command line's JSON writes a NaN or infinity as null: so does this, value for value.
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const json& v : j) l.append(to_python(v));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: throw std::runtime_error("unexpected JSON value of type " + std::string(j.type_name()));
  }
}

// A Python value as the JSON a run file would hold; `where` names it in errors ("" for a call's
// keywords: "td", "spacecraft.mass_kg").
json from_python(py::handle h, const std::string& where) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  // NumPy scalars and arrays: their Python equivalents (int, float, bool, nested lists).
  if (!py::isinstance<py::int_>(h) && py::hasattr(h, "tolist") && py::hasattr(h, "dtype"))
    return from_python(h.attr("tolist")(), where);
  // int and other integers (with __index__): exact, never through a double.
  if (py::isinstance<py::int_>(h) || py::hasattr(h, "__index__")) {
    const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(h.ptr()));
    if (!i) throw py::error_already_set();
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow != 0) throw InvalidInput(where, "integer out of range");
    if (v >= 0) return static_cast<std::uint64_t>(v);  // as nlohmann's parser stores a non-negative integer
    return static_cast<std::int64_t>(v);
  }
  if (py::isinstance<py::dict>(h)) {
    json out = json::object();
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(h)) {
      if (!py::isinstance<py::str>(k)) throw InvalidInput(where, "keys must be strings");
      const std::string key = k.cast<std::string>();
      out[key] = from_python(v, where.empty() ? key : where + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    json out = json::array();
    for (const py::handle v : h) out.push_back(from_python(v, where));
    return out;
  }
  throw InvalidInput(where, "must be a number, string, bool, list or dict, not a Python " +
                                py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>());
}

// A run file given as a path (read as the CLI reads --config) or as a dict.
json run_file(py::handle config, const std::string& where) {
  if (py::isinstance<py::str>(config)) return orbmaint::io::read_json_file(config.cast<std::string>());
  if (!py::isinstance<py::dict>(config)) throw InvalidInput(where, "must be a path or a dict");
  return from_python(config, where);
}

int thread_count(const py::object& threads) {
  if (threads.is_none()) return 0;  // all cores
  if (!py::isinstance<py::int_>(threads) || py::isinstance<py::bool_>(threads))
    throw InvalidInput("threads", "must be an integer from 1 to 1024");
  const long long n = threads.cast<long long>();
  if (n < 1 || n > 1024) throw InvalidInput("threads", "must be an integer from 1 to 1024");
  return static_cast<int>(n);
}

double monotonic_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds of the calling thread: the benchmark's clock, robust on a loaded machine.
double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// ---- simulate ----------------------------------------------------------------------------------

// Python's signal handlers, run from inside a long simulation (leo::Options::stop_requested): every
// kInterval seconds poll() takes the GIL and lets Python handle what its C-level handler recorded
// (the handlers themselves stay Python's). When one raises (KeyboardInterrupt for Ctrl-C), the
// exception is kept, the run stops, and simulate() raises it.
struct PythonSignals {
  // Taking the GIL waits while another Python thread runs (up to its switch interval, 5 ms): the
  // interval grows to 20 times that wait, so the polls cost the run at most about 5 %.
  static constexpr double kInterval = 0.02;
  double next_check = 0;
  std::optional<py::error_already_set> raised;
  static bool poll(void* context) {
    auto& s = *static_cast<PythonSignals*>(context);
    const double now = monotonic_seconds();
    if (now < s.next_check) return false;
    py::gil_scoped_acquire gil;
    const double got = monotonic_seconds();
    s.next_check = got + std::max(kInterval, 20.0 * (got - now));
    if (PyErr_CheckSignals() == 0) return false;
    s.raised.emplace();  // fetches the exception and clears Python's error indicator
    return true;
  }
};

// Whether the calling thread (holding the GIL) is Python's main thread, where its signal handlers
// run. Asked at every call, not cached: after os.fork() the main thread is the one that forked.
bool in_main_thread() {
  const py::object main = py::module_::import("threading").attr("main_thread")();
  return PyThread_get_thread_ident() == main.attr("ident").cast<unsigned long>();
}

// A run or study stopped by a signal (or one that came as it ended). Python's handling of the
// signal runs now, as if it had come after the call: Ctrl-C raises KeyboardInterrupt, a handler set
// with signal.signal runs; where that raises nothing (or Python leaves the signal at its default,
// or this is not the main thread, where Python handles no signal), RuntimeError with e's message.
[[noreturn]] void hand_signal_to_python(const orbmaint::sweep::Interrupted& e) {
#if PY_VERSION_HEX >= 0x030A0000
  PyErr_SetInterruptEx(e.signal());
#else
  if (e.signal() == SIGINT) PyErr_SetInterrupt();
#endif
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  throw e;
}

// `orbmaint simulate`'s layers (legacy file < run file < the call's settings), as the command line
// resolves them, in the Python names of the series switch. A series is collected only when asked for.
orbmaint::leo::SimulateRequest simulate_request(const json& settings, const std::string& config,
                                                const std::string& legacy, bool series) {
  orbmaint::leo::SimulateRequest q;
  q.legacy = legacy;
  q.config = config;
  q.settings = settings;
  q.settings_where = "";  // a keyword is named as itself (`orbits:`), a run file's key as `config.orbits:`
  q.series = series;
  q.print_interval_param = "print_interval";
  q.series_option = "series=True";
  return q;
}

py::dict simulate(const py::dict& settings, const std::string& config, const std::string& legacy, bool series) {
  using namespace orbmaint;
  leo::check_lanes_setting();  // as the command line checks it for every command
  leo::SimulateRequest q = simulate_request(from_python(settings, ""), config, legacy, series);
  leo::SimulateRun run;
  json out;
  double t0 = 0, t1 = 0;
  // In the main thread, where Python handles signals, a long run lets Python's handlers run every
  // 20 ms: Ctrl-C stops it within a few hundred steps, with Python's own KeyboardInterrupt.
  PythonSignals signals;
  if (in_main_thread()) {
    q.stop_requested = PythonSignals::poll;
    q.stop_context = &signals;
  }
  try {
    py::gil_scoped_release nogil;
    t0 = monotonic_seconds();
    signals.next_check = t0 + PythonSignals::kInterval;
    run = leo::run_simulation(q);
    t1 = monotonic_seconds();
    out = leo::simulate_json(run);
  } catch (const leo::RunStopped&) {
    throw std::move(*signals.raised);  // what Python's handler raised (the GIL is held again)
  }
  const leo::Result& r = run.result;
  py::dict d;
  d["json"] = to_python(out);
  d["integration_interval"] = py::make_tuple(t0, t1);
  if (series) {
    const std::size_t n = r.series.size();
    py::dict cols;
    // The columns of --series, in its order.
    const std::pair<const char*, double leo::SeriesRecord::*> columns[] = {
        {"orbit", &leo::SeriesRecord::orbit},       {"radius", &leo::SeriesRecord::radius},
        {"velocity", &leo::SeriesRecord::velocity}, {"fuel", &leo::SeriesRecord::fuel},
        {"energy", &leo::SeriesRecord::energy},     {"sma", &leo::SeriesRecord::sma},
        {"ecc", &leo::SeriesRecord::ecc},           {"apogee", &leo::SeriesRecord::apogee},
        {"perigee", &leo::SeriesRecord::perigee},   {"period", &leo::SeriesRecord::period},
        {"drag", &leo::SeriesRecord::drag},         {"gamma_deg", &leo::SeriesRecord::gamma_deg},
        {"thrust", &leo::SeriesRecord::thrust},     {"fkt_fuel", &leo::SeriesRecord::fkt_fuel}};
    for (const auto& [name, field] : columns) {
      py::array_t<double> a(static_cast<py::ssize_t>(n));
      double* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) p[i] = r.series[i].*field;
      cols[name] = a;
    }
    d["series"] = cols;
    // The arcs as --arcs writes them: orbits (t / 2 pi), and whether the arc is a slide.
    const std::size_t m = r.arcs.size();
    py::array_t<double> begin(static_cast<py::ssize_t>(m)), end(static_cast<py::ssize_t>(m));
    py::array_t<bool> slide(static_cast<py::ssize_t>(m));
    for (std::size_t i = 0; i < m; ++i) {
      begin.mutable_data()[i] = r.arcs[i].t_begin / kTwoPi;
      end.mutable_data()[i] = r.arcs[i].t_end / kTwoPi;
      slide.mutable_data()[i] = r.arcs[i].slide;
    }
    py::dict arcs;
    arcs["orbit_begin"] = begin;
    arcs["orbit_end"] = end;
    arcs["slide"] = slide;
    d["arcs"] = arcs;
  }
  return d;
}

// ---- catalogue ---------------------------------------------------------------------------------

// catalogue() and geo() each install SIGINT and SIGTERM handlers for their run (StopOnSignal, and
// the outputs' clean-up) and put the ones before back: nested, as on the command line. Two such
// calls in different threads would interleave them, and leave a handler of the first installed
// after both (Python's Ctrl-C then lost for good). So they take turns: a second call waits, with
// the GIL released, until the first returns. Each uses every core anyway.
class OneSignalGuardedCall {
 public:
  OneSignalGuardedCall() : lock_(mutex(), std::defer_lock) {
    py::gil_scoped_release nogil;  // the call in progress may need the GIL to finish
    lock_.lock();
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::unique_lock<std::mutex> lock_;
};

py::object catalogue(py::handle config, const std::string& out, const py::object& threads, bool resume, bool force,
                     bool progress, std::size_t checkpoint_every) {
  using namespace orbmaint;
  leo::check_lanes_setting();
  const leo::CatalogueSpec spec = leo::read_catalogue_spec(run_file(config, "config"), "config");
  leo::BuildOptions opt;
  opt.out = out;
  if (py::isinstance<py::str>(config)) opt.inputs.push_back(config.cast<std::string>());
  opt.threads = thread_count(threads);
  opt.resume = resume;
  opt.force = force;
  opt.quiet = !progress;
  const OneSignalGuardedCall one_at_a_time;
  if (checkpoint_every < 1 || checkpoint_every > 1000000)
    throw InvalidInput("checkpoint_every", "must be an integer from 1 to 1000000");
  opt.batch = checkpoint_every;
  // The GIL stays held: the build ends by writing HDF5, and the HDF5 library (shared with h5py in
  // this process) is not thread-safe. The points themselves run on the OpenMP pool.
  return to_python(leo::run_catalogue(spec, opt));
}

// ---- lookup ------------------------------------------------------------------------------------

// A catalogue opened once; each query reads the configurations it uses (once, with the GIL held:
// HDF5 is shared with h5py and not thread-safe), adds them to the interpolants and is leo::lookup.
// One Lookup may serve several Python threads: the answers run with the GIL released, so reading
// more configurations (which grows the tables they read) waits for them, and they for it (mutex_).
// A thread never takes the GIL while holding mutex_, so neither lock waits on the other in a cycle.
class Lookup {
 public:
  // horizon: the catalogue's horizon to answer from (0: its first); settled: its settled band.
  explicit Lookup(const std::string& path, double horizon = 0.0, bool settled = false)
      : path_(path),
        settled_(settled),
        cat_(std::make_unique<orbmaint::leo::Catalogue>(orbmaint::leo::load_lookup_catalogue(path, horizon, settled))),
        table_(std::make_unique<orbmaint::leo::LookupTable>(*cat_)) {}

  const std::string& path() const { return path_; }
  const orbmaint::leo::CatalogueSpec& spec() const { return cat_->spec; }

  // Reads what the request needs (with the GIL held); returns the request as solve() takes it.
  orbmaint::leo::LookupRequest prepare(orbmaint::leo::LookupRequest q) {
    orbmaint::leo::check_lanes_setting();  // off the grid the answer runs side by side in the lanes
    q.settled = settled_;
    read(orbmaint::leo::lookup_configurations(cat_->spec, q, orbmaint::leo::lookup_spacecraft(q)));
    return q;
  }

  // The object `orbmaint lookup --json` prints, from the same function, for a prepared request.
  json solve(const orbmaint::leo::LookupRequest& q) const {
    const std::shared_lock answer(mutex_);
    return orbmaint::leo::lookup(*cat_, *table_, path_, q, orbmaint::leo::lookup_spacecraft(q));
  }

  // The catalogue's answer (no simulation) for each of many bands of one spacecraft, as columns:
  // solution k answers bands[index[k]]. On the grid these are solve()'s solutions; off it, the
  // interpolated estimates solve() lists as catalogue_estimates.
  py::dict solve_many(orbmaint::leo::LookupRequest q,
                      const py::array_t<double, py::array::c_style | py::array::forcecast>& bands) {
    using namespace orbmaint;
    const py::ssize_t n = bands.size();
    const double* b = bands.data();
    std::vector<double> nd(static_cast<std::size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i) {
      if (!std::isfinite(b[i]) || !(b[i] > 0.0))
        throw InvalidInput("bands[" + std::to_string(i) + "]", "must be a finite band > 0");
      nd[static_cast<std::size_t>(i)] = q.band_in_km ? b[i] / cat_->spec.rb_km : b[i];
      if (!(nd[static_cast<std::size_t>(i)] < 1.0))  // as solve() refuses it
        throw InvalidInput("bands[" + std::to_string(i) + "]",
                           "must be below r_b (" + leo::number_text(cat_->spec.rb_km) + " km)");
    }
    q.band = 1.0;  // checked per band above
    leo::LookupSpacecraft sc = leo::lookup_spacecraft(q);
    // The configurations the answers use, with solve()'s checks of a spacecraft file and its naming.
    read(leo::lookup_configurations(cat_->spec, q, sc));
    const std::size_t config = leo::grid_configuration(cat_->spec, q, sc);
    std::vector<std::int64_t> index, count(static_cast<std::size_t>(n), 0);
    std::vector<leo::LookupSolution> sols;
    {
      py::gil_scoped_release nogil;
      const std::shared_lock answer(mutex_);
      for (std::size_t i = 0; i < nd.size(); ++i) {
        const leo::LookupAnswer ans = config < cat_->spec.n_config()
                                          ? table_->by_config(config, nd[i])
                                          : table_->by_parameters(sc.td, sc.bbar, sc.pbar, nd[i]);
        count[i] = static_cast<std::int64_t>(ans.solutions.size());
        for (const leo::LookupSolution& s : ans.solutions) {
          index.push_back(static_cast<std::int64_t>(i));
          sols.push_back(s);
        }
      }
    }
    const auto m = static_cast<py::ssize_t>(sols.size());
    auto column = [&](double leo::LookupSolution::*f) {
      py::array_t<double> a(m);
      for (py::ssize_t k = 0; k < m; ++k) a.mutable_data()[k] = sols[static_cast<std::size_t>(k)].*f;
      return a;
    };
    py::array_t<double> grid({m, py::ssize_t{2}});
    py::array_t<bool> best(m);
    for (py::ssize_t k = 0; k < m; ++k) {
      grid.mutable_data()[2 * k] = sols[static_cast<std::size_t>(k)].dr_lo;
      grid.mutable_data()[2 * k + 1] = sols[static_cast<std::size_t>(k)].dr_hi;
      best.mutable_data()[k] = sols[static_cast<std::size_t>(k)].most_fuel_efficient;
    }
    py::dict d;
    d["index"] = py::array_t<std::int64_t>(m, index.data());
    d["n_solutions"] = py::array_t<std::int64_t>(n, count.data());
    d["dr"] = column(&leo::LookupSolution::dr);
    d["eth"] = column(&leo::LookupSolution::eth);
    d["band_km"] = column(&leo::LookupSolution::band_km);
    d["actband"] = column(&leo::LookupSolution::actband);
    d["fuel"] = column(&leo::LookupSolution::fuel);
    d["fkt_fuel"] = column(&leo::LookupSolution::fkt_fuel);
    d["grid_dr"] = grid;
    d["most_fuel_efficient"] = best;
    return d;
  }

 private:
  // Adds the configurations not read yet to the catalogue and the interpolants (GIL held: HDF5),
  // once no answer is reading them.
  void read(const std::vector<std::size_t>& configs) {
    const std::unique_lock grow(mutex_);
    cat_->read(configs);
    table_->update();
  }

  std::string path_;
  bool settled_ = false;
  mutable std::shared_mutex mutex_;
  std::unique_ptr<orbmaint::leo::Catalogue> cat_;  // the table refers to it: its address must not move
  std::unique_ptr<orbmaint::leo::LookupTable> table_;
};

// One of label, td/bbar/pbar, spacecraft, as the CLI insists, in the Python names.
orbmaint::leo::LookupRequest make_request(double band, const py::object& label, const py::object& td,
                                          const py::object& bbar, const py::object& pbar, const py::object& spacecraft,
                                          const std::string& band_units, bool verify, bool refine) {
  const bool any_parameter = !td.is_none() || !bbar.is_none() || !pbar.is_none();
  const int ways = (label.is_none() ? 0 : 1) + (spacecraft.is_none() ? 0 : 1) + (any_parameter ? 1 : 0);
  if (ways != 1) throw InvalidInput("lookup", "give exactly one of label, td/bbar/pbar, spacecraft");
  if (band_units != "nondim" && band_units != "km")
    throw InvalidInput("band_units", "must be nondim or km, not '" + band_units + "'");
  orbmaint::leo::LookupRequest q;
  q.band = band;
  q.band_in_km = band_units == "km";
  q.verify = verify;
  q.refine = refine;
  if (!label.is_none()) {
    q.label = py::str(label).cast<std::string>();
    if (q.label.empty())  // an empty label would mean "none" further on
      throw InvalidInput("label", "must be a configuration of the catalogue (such as 234), not empty");
  } else if (py::isinstance<py::str>(spacecraft)) {
    q.spacecraft_file = spacecraft.cast<std::string>();  // read with the other checks, as the CLI does
  } else if (!spacecraft.is_none()) {
    q.spacecraft = run_file(spacecraft, "spacecraft");
  } else {
    if (td.is_none() || bbar.is_none() || pbar.is_none()) throw InvalidInput("lookup", "td, bbar and pbar go together");
    auto number = [](const py::object& v, const char* name) {
      if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v) && !py::hasattr(v, "__float__"))
        throw InvalidInput(name, "must be a finite number > 0");
      return v.cast<double>();
    };
    q.td = number(td, "td");
    q.bbar = number(bbar, "bbar");
    q.pbar = number(pbar, "pbar");
  }
  return q;
}

// ---- geo ---------------------------------------------------------------------------------------

py::object geo(py::handle config, const std::string& out, const py::object& threads, bool force) {
  using namespace orbmaint;
  leo::check_lanes_setting();  // as the command line checks it for every command
  const geo::GeoStudySpec spec = geo::read_geo_spec(run_file(config, "config"), "config");
  geo::GeoRunRequest r;
  r.out = out;
  if (py::isinstance<py::str>(config)) r.inputs.push_back(config.cast<std::string>());
  r.threads = thread_count(threads);
  r.force = force;
  const OneSignalGuardedCall one_at_a_time;
  // The GIL is free during the sweep only; the HDF5 file is encoded with it held.
  try {
    const json summary = geo::run_geo(spec, r, [](const std::function<void()>& sweep) {
      py::gil_scoped_release nogil;
      sweep();
    });
    return to_python(summary);
  } catch (const sweep::Interrupted& e) {
    hand_signal_to_python(e);  // the study stopped on the signal and wrote nothing
  }
}

// ---- the C++ side of the per-call overhead benchmark ----------------------------------------------

// CPU seconds per call of the C++ work behind simulate() (resolve, integrate, the JSON report), `repeats`
// times, without Python in between.
std::vector<double> time_simulate(const py::dict& settings, int repeats) {
  using namespace orbmaint;
  const leo::SimulateRequest q = simulate_request(from_python(settings, ""), "", "", false);
  std::vector<double> t;
  py::gil_scoped_release nogil;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = thread_cpu_seconds();
    const leo::SimulateRun run = leo::run_simulation(q);
    const json out = leo::simulate_json(run);
    t.push_back(thread_cpu_seconds() - t0);
  }
  return t;
}

// CPU seconds per call of Lookup.solve's C++ work (the answer and its JSON) for a label, averaged over
// blocks of `per_block` calls, `blocks` times.
std::vector<double> time_solve(Lookup& table, const std::string& label, double band, int blocks, int per_block) {
  orbmaint::leo::LookupRequest q;
  q.label = label;
  q.band = band;
  q = table.prepare(q);
  std::vector<double> t;
  py::gil_scoped_release nogil;
  double sink = 0;
  for (int b = 0; b < blocks; ++b) {
    const double t0 = thread_cpu_seconds();
    for (int i = 0; i < per_block; ++i) sink += table.solve(q)["band"].get<double>();
    t.push_back((thread_cpu_seconds() - t0) / per_block);
  }
  if (sink == -1.0) std::puts("");  // keeps the loop from being optimised away
  return t;
}

}  // namespace

PYBIND11_MODULE(_orbmaint, m) {
  m.doc() = "The compiled half of orbmaint: see the orbmaint package for the documented API.";
  m.attr("__version__") = std::string(orbmaint::kVersion);

  // Bad input is a ValueError of its own class, so that the package re-spells exactly these
  // messages (flags as keywords) and lets any other ValueError, such as one a signal handler
  // raised during a run, pass as it is.
  static PyObject* const invalid_input =
      PyErr_NewException("orbmaint._orbmaint.InvalidInputError", PyExc_ValueError, nullptr);
  m.attr("InvalidInputError") = py::handle(invalid_input);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(invalid_input, e.what());
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  m.def("simulate", &simulate, py::arg("settings"), py::arg("config"), py::arg("legacy_input"), py::arg("series"));
  m.def("catalogue", &catalogue, py::arg("config"), py::arg("out"), py::arg("threads"), py::arg("resume"),
        py::arg("force"), py::arg("progress"), py::arg("checkpoint_every"));
  m.def("geo", &geo, py::arg("config"), py::arg("out"), py::arg("threads"), py::arg("force"));

  py::class_<Lookup>(m, "Lookup")
      .def(py::init<const std::string&, double, bool>(), py::arg("path"), py::arg("horizon"), py::arg("settled"))
      .def_property_readonly("path", &Lookup::path)
      .def_property_readonly("labels",
                             [](const Lookup& l) {
                               py::list out;
                               for (const std::string& s : l.spec().label) out.append(s);
                               return out;
                             })
      .def_property_readonly("rb_km", [](const Lookup& l) { return l.spec().rb_km; })
      .def(
          "solve",
          [](Lookup& l, double band, const py::object& label, const py::object& td, const py::object& bbar,
             const py::object& pbar, const py::object& spacecraft, const std::string& band_units, bool verify,
             bool refine, double mission_orbits, long scan_points) {
            orbmaint::leo::LookupRequest q =
                make_request(band, label, td, bbar, pbar, spacecraft, band_units, verify, refine);
            q.mission_orbits = mission_orbits;
            q.scan_points = scan_points;
            q = l.prepare(q);
            json out;
            {
              py::gil_scoped_release nogil;  // off the grid, verify and refine simulate
              out = l.solve(q);
            }
            return to_python(out);
          },
          py::arg("band"), py::arg("label"), py::arg("td"), py::arg("bbar"), py::arg("pbar"), py::arg("spacecraft"),
          py::arg("band_units"), py::arg("verify"), py::arg("refine"), py::arg("mission_orbits"),
          py::arg("scan_points"))
      .def(
          "solve_many",
          [](Lookup& l, const py::array_t<double, py::array::c_style | py::array::forcecast>& bands,
             const py::object& label, const py::object& td, const py::object& bbar, const py::object& pbar,
             const py::object& spacecraft, const std::string& band_units) {
            return l.solve_many(make_request(1.0, label, td, bbar, pbar, spacecraft, band_units, false, false), bands);
          },
          py::arg("bands"), py::arg("label"), py::arg("td"), py::arg("bbar"), py::arg("pbar"), py::arg("spacecraft"),
          py::arg("band_units"));

  m.def("_time_simulate", &time_simulate, py::arg("settings"), py::arg("repeats"));
  m.def("_time_solve", &time_solve, py::arg("table"), py::arg("label"), py::arg("band"), py::arg("blocks"),
        py::arg("per_block"));
}
