// src/leo/catalogue_file.cpp: see catalogue_file.hpp; also Catalogue::open/read (catalogue.hpp).
#include "orbmaint/io/leo/catalogue_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "h5file.hpp"
#include "json_values.hpp"
#include "orbmaint/version.hpp"

namespace orbmaint::leo {

std::size_t blocks_per_config(const CatalogueSpec& spec) { return (spec.n_band() + kBlockBands - 1) / kBlockBands; }

std::size_t block_count(const CatalogueSpec& spec) { return spec.n_config() * blocks_per_config(spec); }

Block block_of(const CatalogueSpec& spec, std::size_t k) {
  const std::size_t per = blocks_per_config(spec);
  Block b;
  b.config = k / per;
  b.first_band = (k % per) * kBlockBands;
  b.bands = std::min(kBlockBands, spec.n_band() - b.first_band);
  return b;
}

std::vector<double> grid_axis(const CatalogueSpec& spec, char axis) {
  std::vector<double> out;
  if (axis == 't')
    for (std::size_t a = 0; a < spec.n_td; ++a) out.push_back(spec.td[a * spec.n_b * spec.n_p]);
  else if (axis == 'b')
    for (std::size_t b = 0; b < spec.n_b; ++b) out.push_back(spec.bbar[b * spec.n_p]);
  else
    for (std::size_t p = 0; p < spec.n_p; ++p) out.push_back(spec.pbar[p]);
  return out;
}

namespace {

// The per-point variables of the layout, in file order.
struct Var {
  const char* name;
  std::size_t field;      // PointField, or MissionField for the mission values
  bool integer;           // stored as int32 (whole counts, status)
  bool along_horizons;    // with horizons: one value per horizon
  bool missing_possible;  // NaN where there is nothing to report: _FillValue NaN
  const char* units;
  const char* long_name;
};
const Var kPointVars[] = {
    {"actband", kActband, false, true, false, "1", "actual band achieved, max r - min r, in units of r_b"},
    {"r_min", kRmin, false, true, false, "1", "minimum radius, in units of r_b"},
    {"r_max", kRmax, false, true, false, "1", "maximum radius, in units of r_b"},
    {"fuel", kFuel, false, true, false, "1", "fuel burned, in units of m_b"},
    {"fkt_fuel", kFktFuel, false, true, false, "1",
     "fuel of the forced Keplerian trajectory over the same time, in units of m_b"},
    {"burns", kBurns, true, true, false, "1", "thruster firings from coast (COAST -> BURN), a count"},
    {"slides", kSlides, true, true, false, "1", "sliding arcs holding E = E_th, a count"},
    {"thrust_time", kThrustTime, false, false, false, "1", "total thrusting time, in units of t_b = sqrt(r_b^3/mu)"},
    {"err_est", kErrEst, false, true, true, "1",
     "bound on the relative ACTBAND error (twice the difference from a 100x tighter run or 4x the fixed steps; "
     "adaptive integrators: at least 1000 tol, 1e-9 below tol 1e-12; NaN when not estimated)"},
    {"status", kStatus, true, true, false, "1", "point status"},
};
const Var kMissionVars[] = {
    {"settle_orbit", kSettleOrbit, false, false, true, "1",
     "last orbit at which the band envelope grew, in orbits (NaN without settle detection)"},
    {"settled_actband", kSettledActband, false, false, true, "1",
     "ACTBAND once settled, in units of r_b (NaN where not settled)"},
    {"fuel_per_orbit", kFuelPerOrbit, false, false, true, "1",
     "fuel per orbit over the settled part, in units of m_b (NaN where not settled)"},
    {"exhausted_orbit", kExhaustedOrbit, false, false, true, "1",
     "orbit at which the propellant ran out, in orbits (NaN where it did not)"},
};
const char* const kCoordinates = "label dr eth";  // the auxiliary coordinates of every per-point variable
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t axis_index(const CatalogueSpec& s, std::size_t config, int which) {
  if (which == 0) return config / (s.n_b * s.n_p);
  if (which == 1) return (config / s.n_p) % s.n_b;
  return config % s.n_p;
}

// The layout of one catalogue in an open file: everything but the point values at construction,
// the values block by block, the value-dependent attributes at finish().
class LayoutWriter {
 public:
  LayoutWriter(h5::File file, const CatalogueSpec& spec)
      : f_(std::move(file)), spec_(spec), layout_(spec.layout()), written_(block_count(spec), 0) {
    const std::size_t nh = layout_.horizons;
    f_.add_dimension("td", grid_axis(spec, 't'), "1", "thrust over initial drag T/D, a ratio");
    f_.add_dimension("bbar", grid_axis(spec, 'b'), "1", "ballistic coefficient B/(rho_b r_b), nondimensional");
    f_.add_dimension("pbar", grid_axis(spec, 'p'), "1", "mass-flow parameter V_b/(g0 Isp), nondimensional");
    f_.add_dimension("band", spec.band_km, "km", "ordered band 2 r_b dr (the control setting)");
    if (nh > 0)
      f_.add_dimension("horizon", spec.horizons(), "1",
                       "end of the run's part [0, horizon] the values are over, in orbits");
    f_.write_chars("label", spec.label, {"td", "bbar", "pbar"}, "label_length",
                   "configuration label: 1-based indices of its T/D, B, Isp in this grid (Gardner Table 1 on its grid)");
    f_.write("dr", spec.dr, {"band"}, "1", "allowed orbital decay before thrusting r0 - r_th, in units of r_b");
    f_.write("eth", spec.eth, {"band"}, "1", "thrust cut-off specific energy E_th, in units of mu/r_b");
    f_.write_scalar_string("run_config", spec.resolved.dump(), "the resolved catalogue run file (JSON)");
    const std::vector<std::string> point_dims = {"td", "bbar", "pbar", "band"};
    std::vector<std::string> horizon_dims = point_dims;
    horizon_dims.push_back("horizon");
    const std::size_t chunk_bands = std::min(kBlockBands, spec.n_band());
    for (const Var& v : kPointVars) add(v, v.along_horizons && nh > 0, point_dims, horizon_dims, chunk_bands);
    if (layout_.mission)
      for (const Var& v : kMissionVars) add(v, false, point_dims, horizon_dims, chunk_bands);
    f_.set_attribute("/", "Conventions", "CF-1.8");
    f_.set_attribute("/", "title",
                     "orbmaint LEO band-map catalogue" +
                         (spec.resolved.contains("name") ? ": " + spec.resolved["name"].get<std::string>() : ""));
    // No date: the same run gives the same bytes (the file's own mtime says when).
    f_.set_attribute("/", "history", std::string("written by orbmaint ") + kVersion + " catalogue");
    // The legacy law steps with the 1994 program's fixed RK4, whatever integrator the options hold.
    const bool legacy = spec.options.law == Law::legacy;
    const std::string integrator = legacy ? "rk4 (the 1994 program's)" : to_string(spec.options.integrator);
    f_.set_attribute("/", "source",
                     std::string("orbmaint ") + kVersion + ", " + to_string(spec.options.law) + " law, " + integrator +
                         " integrator (Gardner 1994 single-burn maintenance)");
    f_.set_attribute("/", "alpha_deg", spec.base.sc.alpha_deg);
    f_.set_attribute("/", "beta_bar", spec.base.sc.beta_bar);
    f_.set_attribute("/", "orbits", spec.base.orbits);
    f_.set_attribute("/", "r_b_km", spec.rb_km);
    f_.set_attribute("/", "law", to_string(spec.options.law));
    f_.set_attribute("/", "integrator", integrator);
    f_.set_attribute("/", "tolerance", !legacy && uses_tolerance(spec.options.integrator)
                                           ? spec.options.tol
                                           : 1.0 / spec.options.steps_per_orbit);
    f_.set_attribute("/", "orbmaint_version", kVersion);
    // What a mission catalogue's values depend on beyond the above (exhausted_orbit, fuel_per_orbit,
    // status 4): so a reader need not parse run_config for them.
    if (spec.base.dry_mass > 0.0) f_.set_attribute("/", "dry_mass", spec.base.dry_mass);
    const Options& o = spec.options;
    const double window = o.until_settled && o.settle_window == 0.0 ? kDefaultSettleWindow : o.settle_window;
    if (window > 0.0) f_.set_attribute("/", "settle_window", window);
  }

  void write_block(std::size_t k, const double* values) {
    if (k >= written_.size()) throw std::logic_error("CatalogueWriter: block " + std::to_string(k) + " out of range");
    if (written_[k]) throw std::logic_error("CatalogueWriter: block " + std::to_string(k) + " written twice");
    const Block b = block_of(spec_, k);
    const std::size_t w = layout_.width(), nh = layout_.horizons;
    const std::vector<std::size_t> at = {axis_index(spec_, b.config, 0), axis_index(spec_, b.config, 1),
                                         axis_index(spec_, b.config, 2), b.first_band};
    const std::vector<std::size_t> n = {1, 1, 1, b.bands};
    std::vector<std::size_t> at_h = at, n_h = n;
    at_h.push_back(0);
    n_h.push_back(nh);
    std::vector<double> d;
    std::vector<std::int32_t> ints;
    const auto put = [&](const Var& v, bool along, const std::function<double(std::size_t, std::size_t)>& value) {
      const std::size_t per = along ? nh : 1;
      d.resize(b.bands * per);
      for (std::size_t j = 0; j < b.bands; ++j)
        for (std::size_t h = 0; h < per; ++h) d[j * per + h] = value(j, h);
      if (v.integer) {
        ints.resize(d.size());
        for (std::size_t i = 0; i < d.size(); ++i) {
          ints[i] = static_cast<std::int32_t>(d[i]);
          exhausted_ = exhausted_ || (v.field == kStatus && ints[i] == kPropellantExhausted);
        }
        f_.write_slab(v.name, H5T_NATIVE_INT32, along ? at_h : at, along ? n_h : n, ints.data());
      } else {
        f_.write_slab(v.name, H5T_NATIVE_DOUBLE, along ? at_h : at, along ? n_h : n, d.data());
      }
    };
    for (const Var& v : kPointVars) {
      const bool along = v.along_horizons && nh > 0;
      // Without horizons the whole run; with them each horizon from its own record (thrust_time
      // is the whole run's).
      put(v, along, [&](std::size_t j, std::size_t h) {
        return values[j * w + (along ? layout_.horizon_offset(h) : 0) + v.field];
      });
    }
    if (layout_.mission)
      for (const Var& v : kMissionVars)
        put(v, false, [&](std::size_t j, std::size_t) { return values[j * w + layout_.mission_offset() + v.field]; });
    written_[k] = 1;
  }

  h5::File& finish() {
    for (std::size_t k = 0; k < written_.size(); ++k)
      if (!written_[k]) throw std::logic_error("CatalogueWriter: block " + std::to_string(k) + " never written");
    // The fifth flag only where it can occur, so a catalogue without it keeps the four names.
    if (layout_.horizons > 0 || layout_.mission || exhausted_) {
      f_.set_attribute(
          "status", "flag_values",
          std::vector<std::int32_t>{kOk, kIllConditioned, kBudgetExhausted, kDecayed, kPropellantExhausted});
      f_.set_attribute("status", "flag_meanings", kMissionStatusNames);
    } else {
      f_.set_attribute("status", "flag_values",
                       std::vector<std::int32_t>{kOk, kIllConditioned, kBudgetExhausted, kDecayed});
      f_.set_attribute("status", "flag_meanings", kPointStatusNames);
    }
    return f_;
  }

 private:
  void add(const Var& v, bool along, const std::vector<std::string>& point_dims,
           const std::vector<std::string>& horizon_dims, std::size_t chunk_bands) {
    std::vector<std::size_t> chunk = {1, 1, 1, chunk_bands};
    if (along) chunk.push_back(layout_.horizons);
    // With horizons thrust_time is the one per-point value that is the whole run's.
    const std::string long_name = layout_.horizons > 0 && !std::strcmp(v.name, "thrust_time")
                                      ? "total thrusting time over the whole run, in units of t_b = sqrt(r_b^3/mu)"
                                      : v.long_name;
    f_.create_chunked(v.name, v.integer ? H5T_STD_I32LE : H5T_IEEE_F64LE, along ? horizon_dims : point_dims, chunk,
                      v.units, long_name, v.missing_possible ? &kNaN : nullptr);
    f_.set_attribute(v.name, "coordinates", kCoordinates);
  }

  h5::File f_;
  const CatalogueSpec& spec_;
  RecordLayout layout_;
  std::vector<char> written_;
  bool exhausted_ = false;
};

}  // namespace

struct CatalogueWriter::Impl {
  std::string path;
  LayoutWriter out;
  bool closed = false;
};

namespace {
// One line for a failed write, naming the file (a full disk is the usual cause).
[[noreturn]] void write_failed(const std::string& path, const std::exception& e) {
  throw std::runtime_error("cannot write '" + path + "': " + e.what() + " (is the disk full?)");
}
}  // namespace

CatalogueWriter::CatalogueWriter(const std::string& path, const CatalogueSpec& spec) : impl_(nullptr) {
  try {
    impl_ = new Impl{path, LayoutWriter(h5::File::create(path), spec)};
  } catch (const std::runtime_error& e) {
    write_failed(path, e);
  }
}

CatalogueWriter::~CatalogueWriter() { delete impl_; }

void CatalogueWriter::write_block(std::size_t k, const double* values) {
  try {
    impl_->out.write_block(k, values);
  } catch (const std::runtime_error& e) {
    write_failed(impl_->path, e);
  }
}

void CatalogueWriter::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  try {
    impl_->out.finish().close();
  } catch (const std::runtime_error& e) {
    write_failed(impl_->path, e);
  }
}

// ---- reading ---------------------------------------------------------------------------------

namespace {

using Fail = std::function<void(const std::string&)>;

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s;
  for (std::size_t d : shape) s += (s.empty() ? "" : " x ") + std::to_string(d);
  return s;
}

// A numeric dataset of the given shape (integer: of an integer type); refused with one line otherwise.
void check_numeric(const h5::File& f, const std::string& name, const std::vector<std::size_t>& shape, bool integer,
                   const Fail& fail) {
  if (!f.has(name)) fail("has no dataset " + name);
  const H5T_class_t cls = f.type_class(name);
  if (integer ? cls != H5T_INTEGER : (cls != H5T_FLOAT && cls != H5T_INTEGER))
    fail(name + " must be " + (integer ? "an integer" : "a numeric") + " dataset");
  if (f.shape(name) != shape) fail(name + " must have shape " + shape_text(shape) + " (the grid of run_config)");
}

std::vector<double> read_coordinate(const h5::File& f, const std::string& name, std::size_t n, const Fail& fail) {
  check_numeric(f, name, {n}, false, fail);
  return f.read_doubles(name);
}

}  // namespace

std::size_t Catalogue::slot(std::size_t config) const {
  if (!has(config)) throw std::out_of_range("catalogue configuration " + std::to_string(config) + " was not read");
  return slot_[config];
}

// Everything lookup relies on is checked, so a damaged or foreign file is refused with one line
// (exit 2) instead of failing inside the library or answering from bad numbers: the run file it
// was built from, every dataset's type and shape, coordinates equal to what that run file gives
// (here), status values that exist and finite values at every ok point (read()).
Catalogue Catalogue::open(const std::string& path, double horizon_orbits) {
  const auto fail = [&](const std::string& what) -> void { throw InvalidInput("catalogue", "'" + path + "' " + what); };
  if (::access(path.c_str(), R_OK) != 0) throw InvalidInput("catalogue", "cannot read '" + path + "'");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail("is not a regular file");
  if (H5Fis_hdf5(path.c_str()) <= 0) fail("is not an HDF5 file");
  try {
    Catalogue c;
    c.file_ = std::make_shared<const h5::File>(h5::File::open_read(path));
    const h5::File& f = *c.file_;
    c.path = path;
    // A GEO study (orbmaint geo) also has a config_json attribute; its datasets tell it apart.
    if (f.has_attribute("/", "config_json") && f.has("ratio") && f.has("separation_h"))
      fail("is a GEO study of orbmaint geo (datasets ratio, separation_h), not a catalogue of orbmaint catalogue");
    if (f.has_attribute("/", "config_json") || f.has("config"))
      fail(
          "has the layout of an earlier orbmaint (dimensions config and band, a config_json attribute): "
          "rebuild it with `orbmaint catalogue --config RUN_FILE --out FILE` (its config_json attribute is the "
          "run file)");
    if (!f.has("run_config")) fail("has no run_config dataset (not an orbmaint catalogue?)");
    std::string text;
    try {
      text = f.read_scalar_string("run_config");
    } catch (const std::runtime_error& e) {
      fail(std::string("run_config must be one string (") + e.what() + ")");
    }
    try {
      c.spec = read_catalogue_spec(io::parse_json_object(text, "run_config", "the dataset"), "run_config",
                                   RunFileSource::stored);
    } catch (const InvalidInput& e) {
      fail(std::string("is not an orbmaint catalogue: its run_config is not a catalogue run file (") + e.what() + ")");
    }
    const CatalogueSpec& s = c.spec;
    const std::size_t nb = s.n_band();
    // Coordinates: exactly what run_config gives (the writer stores the very same doubles).
    const struct {
      const char* name;
      std::vector<double> want;
    } coords[] = {{"td", grid_axis(s, 't')},
                  {"bbar", grid_axis(s, 'b')},
                  {"pbar", grid_axis(s, 'p')},
                  {"band", s.band_km},
                  {"dr", s.dr},
                  {"eth", s.eth}};
    for (const auto& co : coords)
      if (read_coordinate(f, co.name, co.want.size(), fail) != co.want)
        fail(std::string(co.name) + " does not match its run_config (a damaged file?)");
    // The horizon asked for: an index into the catalogue's horizons (a file without them has one, its orbits).
    const std::vector<double>& hs = s.horizons();
    const std::size_t nh = hs.size();
    if (horizon_orbits != 0.0) {
      const std::vector<double> have = nh > 0 ? hs : std::vector<double>{s.base.orbits};
      const auto it = std::find(have.begin(), have.end(), horizon_orbits);
      if (it == have.end()) {
        std::string list;
        for (double h : have) list += (list.empty() ? "" : ", ") + number_text(h);
        throw InvalidInput("horizon", "must be one of the catalogue's horizons (" + list + " orbits)");
      }
      c.horizon = static_cast<std::size_t>(it - have.begin());
    }
    if (nh > 0 && read_coordinate(f, "horizon", nh, fail) != hs)
      fail("horizon does not match its run_config (a damaged file?)");
    const std::vector<std::size_t> point_shape = {s.n_td, s.n_b, s.n_p, nb};
    std::vector<std::size_t> horizon_shape = point_shape;
    horizon_shape.push_back(nh);
    for (const Var& v : kPointVars)
      check_numeric(f, v.name, v.along_horizons && nh > 0 ? horizon_shape : point_shape, v.integer, fail);
    c.mission_values = s.mission_values();
    if (c.mission_values)
      for (const Var& v : kMissionVars) check_numeric(f, v.name, point_shape, false, fail);
    // propellant_exhausted only in a file that says it can hold it (the writer lists it in the flags then).
    if (f.has_attribute("status", "flag_meanings"))
      c.status_names_ = f.read_string_attribute("status", "flag_meanings");
    if (c.status_names_ != kMissionStatusNames && c.status_names_ != kPointStatusNames)
      fail(std::string("status must have flag_meanings '") + kPointStatusNames + "' or '" + kMissionStatusNames +
           "' (a damaged file?)");
    c.max_status_ = c.status_names_ == kMissionStatusNames ? kPropellantExhausted : kDecayed;
    // From here on the spec is the run over [0, horizon], so a setting simulated with it (lookup
    // --verify and --refine, off-grid lookups) answers for the horizon the points hold.
    c.horizons = hs;
    c.mission_run_orbits = s.base.orbits;
    c.mission_options = s.options;
    if (nh > 0) {
      c.spec.base.orbits = hs[c.horizon];
      c.spec.options.horizons.clear();
      c.spec.options.settle_window = 0.0;
      c.spec.options.until_settled = false;
    }
    c.slot_.assign(c.spec.n_config(), kNotRead);
    return c;
  } catch (const std::runtime_error& e) {  // an HDF5 call failed on a damaged file
    fail(std::string("cannot be read as a catalogue (") + e.what() + ")");
  }
  return {};  // not reached: fail throws
}

void Catalogue::read(const std::vector<std::size_t>& config_indices) {
  const auto fail = [&](const std::string& what) -> void { throw InvalidInput("catalogue", "'" + path + "' " + what); };
  std::vector<std::size_t> todo;
  for (std::size_t config : config_indices) {
    if (config >= slot_.size()) throw std::out_of_range("catalogue configuration " + std::to_string(config));
    if (!has(config) && std::find(todo.begin(), todo.end(), config) == todo.end()) todo.push_back(config);
  }
  if (todo.empty()) return;
  const std::size_t nb = spec.n_band(), nh = horizons.size();
  try {
    if (!file_) file_ = std::make_shared<const h5::File>(h5::File::open_read(path));
    const h5::File& f = *file_;
    std::vector<double> row(nb * std::max<std::size_t>(nh, 1));
    for (std::size_t config : todo) {
      const std::vector<std::size_t> at = {axis_index(spec, config, 0), axis_index(spec, config, 1),
                                           axis_index(spec, config, 2), 0};
      const std::vector<std::size_t> n = {1, 1, 1, nb};
      std::vector<std::size_t> at_h = at, n_h = n;
      at_h.push_back(0);
      n_h.push_back(nh);
      // Into a row of its own first: a configuration refused leaves nothing behind.
      std::vector<PointRecord> rec(nb, PointRecord{});
      std::vector<std::array<double, kMissionFields>> mis(mission_values ? nb : 0);
      for (const Var& v : kPointVars) {
        const bool along = v.along_horizons && nh > 0;
        f.read_slab(v.name, H5T_NATIVE_DOUBLE, along ? at_h : at, along ? n_h : n, row.data());
        for (std::size_t b = 0; b < nb; ++b) rec[b][v.field] = along ? row[b * nh + horizon] : row[b];
      }
      for (const Var& v : mission_values ? kMissionVars : std::span<const Var>{}) {
        f.read_slab(v.name, H5T_NATIVE_DOUBLE, at, n, row.data());
        for (std::size_t b = 0; b < nb; ++b) mis[b][v.field] = row[b];
      }
      for (std::size_t b = 0; b < nb; ++b) {
        PointRecord& q = rec[b];
        const std::string where = " at configuration " + spec.label[config] + ", band " + std::to_string(b);
        if (!(q[kStatus] >= static_cast<double>(kOk) && q[kStatus] <= static_cast<double>(max_status_)))
          fail("status" + where + " is not 0.." + std::to_string(max_status_) + " (" + status_names_ + ")");
        if (status_of(q) == kOk)
          for (PointField fld : {kActband, kRmin, kRmax, kFuel, kFktFuel, kBurns, kSlides, kThrustTime})
            if (!std::isfinite(q[fld]))
              fail(std::string(kPointFieldNames[fld]) + where + " is not finite although its status is ok");
        if (settled) {
          q[kActband] = mis[b][kSettledActband];
          if (!std::isfinite(q[kActband])) q[kStatus] = static_cast<double>(kBudgetExhausted);
        }
      }
      points.insert(points.end(), rec.begin(), rec.end());
      mission.insert(mission.end(), mis.begin(), mis.end());
      slot_[config] = configs.size();
      configs.push_back(config);
    }
  } catch (const std::runtime_error& e) {  // an HDF5 call failed on a damaged file
    fail(std::string("cannot be read as a catalogue (") + e.what() + ")");
  }
}

void Catalogue::read_all() {
  std::vector<std::size_t> all(spec.n_config());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  read(all);
}

Catalogue Catalogue::from_points(CatalogueSpec spec, std::vector<PointRecord> points) {
  Catalogue c;
  c.spec = std::move(spec);
  if (points.size() != c.spec.n_config() * c.spec.n_band())
    throw std::logic_error("Catalogue::from_points: not one point per configuration and band");
  c.points = std::move(points);
  c.slot_.resize(c.spec.n_config());
  for (std::size_t i = 0; i < c.slot_.size(); ++i) {
    c.slot_[i] = i;
    c.configs.push_back(i);
  }
  return c;
}

Catalogue Catalogue::load(const std::string& path, double horizon_orbits) {
  Catalogue c = open(path, horizon_orbits);
  c.read_all();
  return c;
}

}  // namespace orbmaint::leo
