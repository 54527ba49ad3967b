// python/orbmaint_module.cpp: the compiled half of the Python package (`orbmaint._orbmaint`).
//
// Every call goes through the entry points the command line uses (io::normalise_layer,
// io::merge_layers, io::resolve, leo::run_trajectory, io::result_to_json, leo::read_catalogue_spec,
// leo::build_catalogue, leo::Catalogue, leo::LookupTable, the geo study functions), so a result
// from Python is the CLI's result. Python settings are converted to nlohmann::json and fed to the
// same resolver; results are converted back from the same JSON the CLI prints. The documented
// Python API (keyword arguments, docstrings, result objects) is in orbmaint/__init__.py.
//
// Errors: leo::InvalidInput (bad input, exit status 2 on the command line) becomes ValueError
// with the same one-line message; any other C++ exception becomes RuntimeError.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "config.hpp"
#include "geo/study.hpp"
#include "leo/catalogue.hpp"
#include "leo/cvode_sliding.hpp"
#include "leo/lookup.hpp"
#include "orbmaint/version.hpp"
#include "report.hpp"
#include "sweep.hpp"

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
    case json::value_t::number_float: return py::float_(j.get<double>());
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

// A Python value as the JSON a run file would hold; `where` names it in errors ("config.td").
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
      out[key] = from_python(v, where + "." + key);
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

// The folder a path would be written in ("." for a bare name), checked before any work as the CLI does.
void check_writable_directory(const std::string& param, const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (::access(dir.c_str(), W_OK) != 0)
    throw InvalidInput(param, "directory of '" + path + "' does not exist or is not writable");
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

// The layers of `orbmaint simulate` (legacy file < run file < the call's settings), resolved as
// apps/cmd_simulate.cpp resolves them. A series is collected only when asked for.
orbmaint::io::RunSpec simulate_spec(const json& settings, const std::string& config, const std::string& legacy,
                                    bool series) {
  using namespace orbmaint;
  json merged = json::object();
  if (!legacy.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_legacy_input(legacy), "legacy-input"));
  if (!config.empty()) merged = io::merge_layers(merged, io::normalise_layer(io::read_json_file(config), "config"));
  merged = io::merge_layers(merged, io::normalise_layer(settings, "config"));
  if (series && !merged.contains("print_interval")) merged["print_interval"] = 0.1;
  io::RunSpec spec = io::resolve(merged);
  if (series) {
    if (spec.options.print_interval <= 0.0)
      throw InvalidInput("print_interval", "must be > 0 orbits with series=True");
  } else {
    spec.options.print_interval = 0.0;
    spec.resolved.erase("print_interval");
    spec.inputs.erase("print_interval");
  }
  return spec;
}

py::dict simulate(const py::dict& settings, const std::string& config, const std::string& legacy, bool series) {
  using namespace orbmaint;
  const json layer = from_python(settings, "config");
  leo::Result r;
  json out;
  double t0 = 0, t1 = 0;
  {
    py::gil_scoped_release nogil;
    const io::RunSpec spec = simulate_spec(layer, config, legacy, series);
    t0 = monotonic_seconds();
    r = leo::run_trajectory(spec.problem, spec.options);
    t1 = monotonic_seconds();
    out = io::result_to_json(r, spec.inputs, spec.resolved);
  }
  py::dict d;
  d["json"] = to_python(out);
  d["integration_interval"] = py::make_tuple(t0, t1);
  if (series) {
    const std::size_t n = r.series.size();
    py::dict cols;
    // The columns of --series, in its order.
    const std::pair<const char*, double leo::SeriesRecord::*> columns[] = {
        {"orbit", &leo::SeriesRecord::orbit},     {"radius", &leo::SeriesRecord::radius},
        {"velocity", &leo::SeriesRecord::velocity}, {"fuel", &leo::SeriesRecord::fuel},
        {"energy", &leo::SeriesRecord::energy},   {"sma", &leo::SeriesRecord::sma},
        {"ecc", &leo::SeriesRecord::ecc},         {"apogee", &leo::SeriesRecord::apogee},
        {"perigee", &leo::SeriesRecord::perigee}, {"period", &leo::SeriesRecord::period},
        {"drag", &leo::SeriesRecord::drag},       {"gamma_deg", &leo::SeriesRecord::gamma_deg},
        {"thrust", &leo::SeriesRecord::thrust},   {"fkt_fuel", &leo::SeriesRecord::fkt_fuel}};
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

// The summary of `orbmaint catalogue --json`, from the file as written.
json catalogue_summary(const orbmaint::leo::CatalogueSpec& spec, const std::string& out, double seconds) {
  using namespace orbmaint;
  const leo::Catalogue cat = leo::Catalogue::load(out);
  long counts[4] = {0, 0, 0, 0};
  double worst_err = 0.0;
  for (const leo::PointRecord& q : cat.points) {
    ++counts[leo::status_of(q)];
    if (leo::status_of(q) == leo::kOk && q[leo::kErrEst] > worst_err) worst_err = q[leo::kErrEst];
  }
  return {{"out", out}, {"configs", spec.n_config()}, {"bands", spec.n_band()}, {"points", cat.points.size()},
          {"seconds", seconds}, {"max_err_est_ok", spec.error_estimate ? json(worst_err) : json(nullptr)},
          {"status", {{"ok", counts[0]}, {"ill_conditioned", counts[1]}, {"budget_exhausted", counts[2]},
                      {"decayed", counts[3]}}}};
}

py::object catalogue(py::handle config, const std::string& out, const py::object& threads, bool resume, bool force,
                     bool progress, std::size_t checkpoint_every) {
  using namespace orbmaint;
  const leo::CatalogueSpec spec = leo::read_catalogue_spec(run_file(config, "config"), "config");
  check_writable_directory("out", out);
  leo::BuildOptions opt;
  opt.out = out;
  opt.threads = thread_count(threads);
  opt.resume = resume;
  opt.force = force;
  opt.quiet = !progress;
  if (checkpoint_every < 1 || checkpoint_every > 1000000)
    throw InvalidInput("checkpoint_every", "must be an integer from 1 to 1000000");
  opt.batch = checkpoint_every;
  // The GIL stays held: the build ends by writing HDF5, and the HDF5 library (shared with h5py in
  // this process) is not thread-safe. The points themselves run on the OpenMP pool.
  const double t0 = sweep::wall_seconds();
  leo::build_catalogue(spec, opt);
  const double dt = sweep::wall_seconds() - t0;
  return to_python(catalogue_summary(spec, out, dt));
}

// ---- lookup ------------------------------------------------------------------------------------

struct LookupQuery {
  std::string label;            // one of: a label,
  bool by_parameters = false;   // td/bbar/pbar,
  double td = 0, bbar = 0, pbar = 0;
  json spacecraft;              // or a simulate run file (null when not given)
  std::string band_units = "nondim";
  bool verify = false, refine = false;
};

// A table in memory: the catalogue and its interpolants, built once.
class Lookup {
 public:
  explicit Lookup(const std::string& path)
      : path_(path), cat_(std::make_unique<orbmaint::leo::Catalogue>(orbmaint::leo::Catalogue::load(path))),
        table_(std::make_unique<orbmaint::leo::LookupTable>(*cat_)) {}

  const std::string& path() const { return path_; }
  const orbmaint::leo::CatalogueSpec& spec() const { return cat_->spec; }

  // The spacecraft (td, bbar, pbar) of a query, and the warning the CLI gives for a spacecraft
  // whose atmosphere or thrust angle is not the catalogue's.
  struct Configuration {
    double td = 0, bbar = 0, pbar = 0;
    std::string warning;
  };

  Configuration configuration(const LookupQuery& q) const {
    using namespace orbmaint;
    const leo::CatalogueSpec& spec = cat_->spec;
    Configuration c{q.td, q.bbar, q.pbar, {}};
    if (!q.label.empty()) {
      const auto it = std::find(spec.label.begin(), spec.label.end(), q.label);
      if (it == spec.label.end()) {
        (void)table_->by_label(q.label, 1.0);  // throws the table's own message for an unknown label
        throw InvalidInput("label", "'" + q.label + "' is not a configuration of this catalogue");
      }
      const auto i = static_cast<std::size_t>(it - spec.label.begin());
      c.td = spec.td[i];
      c.bbar = spec.bbar[i];
      c.pbar = spec.pbar[i];
      return c;
    }
    if (!q.spacecraft.is_null()) {
      const io::RunSpec sc = io::resolve(io::normalise_layer(q.spacecraft, "spacecraft"));
      c.td = sc.problem.sc.td;
      c.bbar = sc.problem.sc.bbar;
      c.pbar = sc.problem.sc.pbar;
      const double db = std::fabs(sc.problem.sc.beta_bar / spec.base.sc.beta_bar - 1.0);
      if (db > 1e-6 || sc.problem.sc.alpha_deg != spec.base.sc.alpha_deg)
        c.warning = "the spacecraft's beta_bar " + std::to_string(sc.problem.sc.beta_bar) + " and alpha " +
                    std::to_string(sc.problem.sc.alpha_deg) + " deg are not the catalogue's (" +
                    std::to_string(spec.base.sc.beta_bar) + ", " + std::to_string(spec.base.sc.alpha_deg) +
                    " deg): the catalogue's are used";
    }
    for (const auto& [v, name] : {std::pair{c.td, "td"}, std::pair{c.bbar, "bbar"}, std::pair{c.pbar, "pbar"}})
      if (!std::isfinite(v) || !(v > 0.0)) throw InvalidInput(name, "must be a finite number > 0");
    return c;
  }

  double nondimensional_band(const LookupQuery& q, double band, const std::string& param) const {
    if (!std::isfinite(band) || !(band > 0.0)) throw InvalidInput(param, "must be a finite band > 0");
    return q.band_units == "km" ? band / cat_->spec.rb_km : band;
  }

  orbmaint::leo::LookupAnswer answer(const LookupQuery& q, const Configuration& c, double band) const {
    return q.label.empty() ? table_->by_parameters(c.td, c.bbar, c.pbar, band) : table_->by_label(q.label, band);
  }

  // The object `orbmaint lookup --json` prints. This mirrors the CLI's assembly of it (the lookup
  // command in apps/) key for key, on the same LookupTable, simulated_band and refine_by_simulation.
  json solve(const LookupQuery& q, double band_in) const {
    using namespace orbmaint;
    const leo::CatalogueSpec& spec = cat_->spec;
    check_units(q);
    const double band = nondimensional_band(q, band_in, "band");
    const Configuration c = configuration(q);
    const leo::LookupAnswer ans = answer(q, c, band);
    json sols = json::array();
    for (const leo::LookupSolution& s : ans.solutions) {
      json js = {{"dr", s.dr},           {"eth", s.eth},
                 {"band_km", s.band_km}, {"actband", s.actband},
                 {"fuel", s.fuel},       {"fkt_fuel", s.fkt_fuel},
                 {"grid_dr", {s.dr_lo, s.dr_hi}}, {"most_fuel_efficient", s.most_fuel_efficient}};
      if (q.verify) {
        const double got = leo::simulated_band(spec, c.td, c.bbar, c.pbar, s.dr);
        js["verified_actband"] = got;
        js["verified_rel_error"] = (got - band) / band;
      }
      if (q.refine) {
        const leo::Refinement rf = leo::refine_by_simulation(spec, c.td, c.bbar, c.pbar, s, band);
        js["refine_status"] = rf.status;
        js["refine_simulations"] = rf.simulations;
        if (rf.bracketed) {
          js["refined_dr"] = rf.dr;
          js["refined_eth"] = rf.eth;
          js["refined_band_km"] = rf.band_km;
          js["refined_actband"] = rf.actband;
          js["refined_rel_error"] = rf.rel_error;
        }
      }
      sols.push_back(js);
    }
    json out = {{"catalogue", path_},   {"band", band},        {"band_km", band * spec.rb_km},
                {"td", c.td},           {"bbar", c.bbar},      {"pbar", c.pbar},
                {"cells", ans.cells},   {"weights", ans.weights}, {"skipped_intervals", ans.skipped_intervals},
                {"solutions", sols}};
    if (!c.warning.empty()) out["warning"] = c.warning;
    return out;
  }

  // Every solution for each of many bands of one configuration, as columns: solution k answers
  // bands[index[k]]; the columns are the solution keys of solve().
  py::dict solve_many(const LookupQuery& q, const py::array_t<double, py::array::c_style | py::array::forcecast>& bands) const {
    using namespace orbmaint;
    check_units(q);
    const py::ssize_t n = bands.size();
    const double* b = bands.data();
    std::vector<double> nd(static_cast<std::size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i)
      nd[static_cast<std::size_t>(i)] = nondimensional_band(q, b[i], "bands[" + std::to_string(i) + "]");
    const Configuration c = configuration(q);
    std::vector<std::int64_t> index, count(static_cast<std::size_t>(n), 0);
    std::vector<leo::LookupSolution> sols;
    {
      py::gil_scoped_release nogil;
      for (std::size_t i = 0; i < nd.size(); ++i) {
        const leo::LookupAnswer ans = answer(q, c, nd[i]);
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
  static void check_units(const LookupQuery& q) {
    if (q.band_units != "nondim" && q.band_units != "km")
      throw InvalidInput("band_units", "must be nondim or km, not '" + q.band_units + "'");
  }

  std::string path_;
  std::unique_ptr<orbmaint::leo::Catalogue> cat_;  // the table refers to it: its address must not move
  std::unique_ptr<orbmaint::leo::LookupTable> table_;
};

// One of label, td/bbar/pbar, spacecraft, as the CLI insists.
LookupQuery make_query(const py::object& label, const py::object& td, const py::object& bbar, const py::object& pbar,
                       const py::object& spacecraft, const std::string& band_units, bool verify, bool refine) {
  const bool any_parameter = !td.is_none() || !bbar.is_none() || !pbar.is_none();
  const int ways = (label.is_none() ? 0 : 1) + (spacecraft.is_none() ? 0 : 1) + (any_parameter ? 1 : 0);
  if (ways != 1) throw InvalidInput("lookup", "give exactly one of label, td/bbar/pbar, spacecraft");
  LookupQuery q;
  q.band_units = band_units;
  q.verify = verify;
  q.refine = refine;
  if (!label.is_none()) {
    q.label = py::str(label).cast<std::string>();
  } else if (!spacecraft.is_none()) {
    q.spacecraft = run_file(spacecraft, "spacecraft");
  } else {
    if (td.is_none() || bbar.is_none() || pbar.is_none()) throw InvalidInput("lookup", "td, bbar and pbar go together");
    auto number = [](const py::object& v, const char* name) {
      if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v) && !py::hasattr(v, "__float__"))
        throw InvalidInput(name, "must be a finite number > 0");
      return v.cast<double>();
    };
    q.by_parameters = true;
    q.td = number(td, "td");
    q.bbar = number(bbar, "bbar");
    q.pbar = number(pbar, "pbar");
  }
  return q;
}

// ---- geo ---------------------------------------------------------------------------------------

// `orbmaint geo`, as the geo command in apps/ runs it: the sweep, the selections, the histories of
// the first start's selections, the file (written beside, then renamed) and the summary.
py::object geo(py::handle config, const std::string& out, const py::object& threads, bool force) {
  using namespace orbmaint;
  const geo::GeoStudySpec spec = geo::read_geo_spec(run_file(config, "config"), "config");
  check_writable_directory("out", out);
  if (::access(out.c_str(), F_OK) == 0 && !force) throw InvalidInput("out", "'" + out + "' exists: use force=True to replace it");
  const int n_threads = thread_count(threads);
  double dt = 0;
  geo::GeoResults res;
  {
    py::gil_scoped_release nogil;  // the sweep only; the HDF5 file is written with the GIL held
    const double t0 = sweep::wall_seconds();
    res = geo::run_geo_study(spec, n_threads);
    dt = sweep::wall_seconds() - t0;
  }
  const geo::GeoSelection sel = geo::select(spec, res);
  const std::size_t p = geo::nominal_separation(spec);
  const geo::GeoHistory best = geo::history(spec, 0, spec.separation_h[p], sel.best_ratio[p]);
  const geo::GeoHistory target =
      spec.has_target ? geo::history(spec, 0, spec.separation_h[p], sel.target_ratio[p]) : geo::GeoHistory{};
  const std::string tmp = out + ".tmp";
  geo::write_geo_h5(tmp, spec, res, sel, best, target);
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + out + "'");
  }
  json summary = geo::geo_summary(spec, res, sel);
  summary["seconds"] = dt;
  summary["out"] = out;
  return to_python(summary);
}

// ---- the C++ side of the per-call overhead benchmark ----------------------------------------------

// CPU seconds per call of the C++ work behind simulate() (resolve, integrate, the JSON report), `repeats`
// times, without Python in between.
std::vector<double> time_simulate(const py::dict& settings, int repeats) {
  using namespace orbmaint;
  const json layer = from_python(settings, "config");
  std::vector<double> t;
  py::gil_scoped_release nogil;
  for (int i = 0; i < repeats; ++i) {
    const double t0 = thread_cpu_seconds();
    const io::RunSpec spec = simulate_spec(layer, "", "", false);
    const leo::Result r = leo::run_trajectory(spec.problem, spec.options);
    const json out = io::result_to_json(r, spec.inputs, spec.resolved);
    t.push_back(thread_cpu_seconds() - t0);
  }
  return t;
}

// CPU seconds per call of Lookup.solve's C++ work (the answer and its JSON) for a label, averaged over
// blocks of `per_block` calls, `blocks` times.
std::vector<double> time_solve(const Lookup& table, const std::string& label, double band, int blocks, int per_block) {
  LookupQuery q;
  q.label = label;
  std::vector<double> t;
  py::gil_scoped_release nogil;
  double sink = 0;
  for (int b = 0; b < blocks; ++b) {
    const double t0 = thread_cpu_seconds();
    for (int i = 0; i < per_block; ++i) sink += table.solve(q, band)["band"].get<double>();
    t.push_back((thread_cpu_seconds() - t0) / per_block);
  }
  if (sink == -1.0) std::puts("");  // keeps the loop from being optimised away
  return t;
}

}  // namespace

PYBIND11_MODULE(_orbmaint, m) {
  m.doc() = "The compiled half of orbmaint: see the orbmaint package for the documented API.";
  m.attr("__version__") = std::string(orbmaint::kVersion);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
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
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &Lookup::path)
      .def_property_readonly("labels", [](const Lookup& l) {
        py::list out;
        for (const std::string& s : l.spec().label) out.append(s);
        return out;
      })
      .def_property_readonly("rb_km", [](const Lookup& l) { return l.spec().rb_km; })
      .def("solve",
           [](const Lookup& l, double band, const py::object& label, const py::object& td, const py::object& bbar,
              const py::object& pbar, const py::object& spacecraft, const std::string& band_units, bool verify,
              bool refine) {
             const LookupQuery q = make_query(label, td, bbar, pbar, spacecraft, band_units, verify, refine);
             json out;
             {
               py::gil_scoped_release nogil;  // verify and refine simulate
               out = l.solve(q, band);
             }
             return to_python(out);
           },
           py::arg("band"), py::arg("label"), py::arg("td"), py::arg("bbar"), py::arg("pbar"), py::arg("spacecraft"),
           py::arg("band_units"), py::arg("verify"), py::arg("refine"))
      .def("solve_many",
           [](const Lookup& l, const py::array_t<double, py::array::c_style | py::array::forcecast>& bands,
              const py::object& label, const py::object& td, const py::object& bbar, const py::object& pbar,
              const py::object& spacecraft, const std::string& band_units) {
             return l.solve_many(make_query(label, td, bbar, pbar, spacecraft, band_units, false, false), bands);
           },
           py::arg("bands"), py::arg("label"), py::arg("td"), py::arg("bbar"), py::arg("pbar"), py::arg("spacecraft"),
           py::arg("band_units"));

  m.def("_time_simulate", &time_simulate, py::arg("settings"), py::arg("repeats"));
  m.def("_time_solve", &time_solve, py::arg("table"), py::arg("label"), py::arg("band"), py::arg("blocks"),
        py::arg("per_block"));
}
