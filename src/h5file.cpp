// src/h5file.cpp: see h5file.hpp.
#include "h5file.hpp"

#include <hdf5_hl.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace orbmaint::h5 {

namespace {
void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
// HDF5 prints its own error stack by default; orbmaint reports errors itself, in one line. And no
// clean-up at exit: a file whose close failed (a full disk) stays in HDF5's tables, and HDF5 1.10
// crashes closing it again at exit; orbmaint closes its files itself, and the process is ending.
void quiet() {
  static const bool once = [] { return H5dont_atexit() >= 0 && H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)once;
}
const bool quiet_from_start = (quiet(), true);
}  // namespace

Handle::Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}
Handle::~Handle() {
  if (id_ >= 0 && close_) close_(id_);
}
void Handle::close_now(const std::string& what) {
  const hid_t id = id_;
  id_ = -1;
  if (id >= 0 && close_) check(close_(id), what);
}

namespace {
// Creation properties of every object: no access/modification/change/birth times, so two runs
// that write the same content write the same bytes.
Handle untimed(hid_t cls, const char* what) {
  Handle p(H5Pcreate(cls), H5Pclose, what);
  check(H5Pset_obj_track_times(p.get(), 0), "turning off object times");
  return p;
}
std::vector<hsize_t> hsizes(const std::vector<std::size_t>& v) { return {v.begin(), v.end()}; }
}  // namespace

File File::create_in_memory() {
  quiet();
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
  check(H5Pset_fapl_core(access.get(), 1 << 20, /*backing_store=*/0), "in-memory file driver");
  const Handle creation = untimed(H5P_FILE_CREATE, "file creation properties");
  return File(Handle(H5Fcreate("orbmaint-in-memory.h5", H5F_ACC_TRUNC, creation.get(), access.get()), H5Fclose,
                     "creating an in-memory file"));
}
File File::create(const std::string& path) {
  quiet();
  const Handle creation = untimed(H5P_FILE_CREATE, "file creation properties");
  return File(
      Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation.get(), H5P_DEFAULT), H5Fclose, "creating '" + path + "'"));
}
void File::close() {
  open_.clear();
  flush();
  h_.close_now("closing the file");
}
File File::open_read(const std::string& path) {
  quiet();
  return File(Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "opening '" + path + "'"));
}
void File::flush() const { check(H5Fflush(id(), H5F_SCOPE_GLOBAL), "flush"); }

std::string File::image() const {
  flush();
  const ssize_t n = H5Fget_file_image(id(), nullptr, 0);
  if (n < 0) throw std::runtime_error("HDF5: file image size failed");
  std::string bytes(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(id(), bytes.data(), bytes.size()) != n) throw std::runtime_error("HDF5: file image failed");
  return bytes;
}

Handle File::make_dataset(const std::string& name, hid_t type, const std::vector<std::string>& dims, hid_t dcpl) {
  std::vector<hsize_t> extent;
  for (const std::string& d : dims) {
    bool found = false;
    for (const auto& [n, size] : dims_)
      if (n == d) {
        extent.push_back(size);
        found = true;
      }
    if (!found) throw std::logic_error("h5::File: unknown dimension " + d);
  }
  Handle space(extent.empty() ? H5Screate(H5S_SCALAR)
                              : H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr),
               H5Sclose, "dataspace");
  Handle plain;
  if (dcpl == H5P_DEFAULT) {
    plain = untimed(H5P_DATASET_CREATE, "dataset creation properties");
    dcpl = plain.get();
  }
  return Handle(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
                "creating dataset " + name);
}

hid_t File::dataset(const std::string& name) const {
  for (const auto& [n, h] : open_)
    if (n == name) return h.get();
  open_.emplace_back(name, Handle(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name));
  return open_.back().second.get();
}

void File::create_chunked(const std::string& name, hid_t file_type, const std::vector<std::string>& dims,
                          const std::vector<std::size_t>& chunk, const std::string& units, const std::string& long_name,
                          const double* fill) {
  const Handle dcpl = untimed(H5P_DATASET_CREATE, "dataset creation properties");
  const std::vector<hsize_t> c = hsizes(chunk);
  check(H5Pset_chunk(dcpl.get(), static_cast<int>(c.size()), c.data()), "chunking " + name);
  std::size_t values = 1;
  for (std::size_t n : chunk) values *= n;
  if (values >= kMinDeflatedChunkValues) {
    check(H5Pset_shuffle(dcpl.get()), "shuffle filter for " + name);
    check(H5Pset_deflate(dcpl.get(), 4), "deflate filter for " + name);
  }
  if (fill) check(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, fill), "fill value of " + name);
  Handle ds = make_dataset(name, file_type, dims, dcpl.get());
  attach(ds.get(), dims);
  set_attribute(name, "units", units);
  set_attribute(name, "long_name", long_name);
  if (fill) set_attribute(name, "_FillValue", *fill);
}

namespace {
// The file and memory dataspaces of the box [offset, offset + count).
std::pair<Handle, Handle> box(hid_t ds, const std::vector<std::size_t>& offset, const std::vector<std::size_t>& count,
                              const std::string& name) {
  Handle file_space(H5Dget_space(ds), H5Sclose, "dataspace of " + name);
  const std::vector<hsize_t> o = hsizes(offset), n = hsizes(count);
  if (H5Sget_simple_extent_ndims(file_space.get()) != static_cast<int>(n.size()))
    throw std::runtime_error("HDF5: " + name + " has another rank than the slab");
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, o.data(), nullptr, n.data(), nullptr),
        "selecting a slab of " + name);
  if (H5Sselect_valid(file_space.get()) <= 0) throw std::runtime_error("HDF5: the slab is outside " + name);
  Handle mem_space(H5Screate_simple(static_cast<int>(n.size()), n.data(), nullptr), H5Sclose, "memory dataspace");
  return {std::move(file_space), std::move(mem_space)};
}
}  // namespace

void File::write_slab(const std::string& name, hid_t mem_type, const std::vector<std::size_t>& offset,
                      const std::vector<std::size_t>& count, const void* data) {
  const hid_t ds = dataset(name);
  const auto [file_space, mem_space] = box(ds, offset, count, name);
  check(H5Dwrite(ds, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), "writing " + name);
}

void File::read_slab(const std::string& name, hid_t mem_type, const std::vector<std::size_t>& offset,
                     const std::vector<std::size_t>& count, void* data) const {
  const hid_t ds = dataset(name);
  const auto [file_space, mem_space] = box(ds, offset, count, name);
  check(H5Dread(ds, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), "reading " + name);
}

void File::attach(hid_t dataset, const std::vector<std::string>& dims) {
  for (unsigned i = 0; i < dims.size(); ++i) {
    Handle scale(H5Dopen2(id(), dims[i].c_str(), H5P_DEFAULT), H5Dclose, "opening scale " + dims[i]);
    check(H5DSattach_scale(dataset, scale.get(), i), "attaching scale " + dims[i]);
  }
}

void File::add_dimension(const std::string& name, std::size_t n) {
  dims_.emplace_back(name, n);
  // A dimension without a coordinate, as netCDF-4 writes one: a dimension scale with no data
  // written and netCDF's marker for its name, so readers show no index variable that sel() could
  // mistake for values.
  Handle ds = make_dataset(name, H5T_IEEE_F32LE, {name});
  char marker[96];
  std::snprintf(marker, sizeof marker, "This is a netCDF dimension but not a netCDF variable.%10zu", n);
  check(H5DSset_scale(ds.get(), marker), "making " + name + " a dimension scale");
}

void File::add_dimension(const std::string& name, const std::vector<double>& values, const std::string& units,
                         const std::string& long_name) {
  dims_.emplace_back(name, values.size());
  Handle ds = make_dataset(name, H5T_IEEE_F64LE, {name});
  check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "writing " + name);
  check(H5DSset_scale(ds.get(), name.c_str()), "making " + name + " a dimension scale");
  set_attribute(name, "units", units);
  set_attribute(name, "long_name", long_name);
}

void File::write_numeric(const std::string& name, const void* data, hid_t file_type, hid_t mem_type,
                         const std::vector<std::string>& dims, const std::string& units, const std::string& long_name) {
  Handle ds = make_dataset(name, file_type, dims);
  check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  attach(ds.get(), dims);
  set_attribute(name, "units", units);
  set_attribute(name, "long_name", long_name);
}

void File::write(const std::string& name, const std::vector<double>& data, const std::vector<std::string>& dims,
                 const std::string& units, const std::string& long_name) {
  write_numeric(name, data.data(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, units, long_name);
}

void File::write(const std::string& name, const std::vector<std::string>& data, const std::string& dim,
                 const std::string& long_name) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "string size");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string encoding");
  Handle ds = make_dataset(name, type.get(), {dim});
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "writing " + name);
  attach(ds.get(), {dim});
  set_attribute(name, "long_name", long_name);
}

void File::write_chars(const std::string& name, const std::vector<std::string>& data,
                       const std::vector<std::string>& dims, const std::string& length_dim,
                       const std::string& long_name) {
  std::size_t width = 1;
  for (const auto& s : data) width = std::max(width, s.size());
  add_dimension(length_dim, width);
  std::vector<std::string> all = dims;
  all.push_back(length_dim);
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "char type");  // netCDF's NC_CHAR: one-byte strings
  Handle ds = make_dataset(name, type.get(), all);
  std::string packed(width * data.size(), '\0');
  for (std::size_t i = 0; i < data.size(); ++i) data[i].copy(packed.data() + i * width, width);
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "writing " + name);
  attach(ds.get(), all);
  set_attribute(name, "long_name", long_name);
}

void File::write_scalar_string(const std::string& name, const std::string& value, const std::string& long_name) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "string size");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string encoding");
  Handle ds = make_dataset(name, type.get(), {});
  const char* p = value.c_str();
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "writing " + name);
  set_attribute(name, "long_name", long_name);
}

std::string File::read_scalar_string(const std::string& name) const {
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle type(H5Dget_type(ds.get()), H5Tclose, "type of " + name);
  Handle space(H5Dget_space(ds.get()), H5Sclose, "dataspace of " + name);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1)
    throw std::runtime_error(name + " is not one string");
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
    check(H5Tset_size(mem.get(), H5T_VARIABLE), "string size");
    check(H5Tset_cset(mem.get(), H5Tget_cset(type.get())), "string encoding");
    char* text = nullptr;
    check(H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), "reading " + name);
    if (text == nullptr) throw std::runtime_error("HDF5: " + name + " holds no string");
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  std::string out(H5Tget_size(type.get()), '\0');
  check(H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + name);
  const auto nul = out.find('\0');
  if (nul != std::string::npos) out.resize(nul);
  return out;
}

bool File::has(const std::string& name) const { return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0; }

bool File::has_attribute(const std::string& object, const std::string& name) const {
  return H5Aexists_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

H5T_class_t File::type_class(const std::string& name) const {
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle type(H5Dget_type(ds.get()), H5Tclose, "type of " + name);
  return H5Tget_class(type.get());
}

void File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "string size");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "string padding");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string encoding");  // a run file's name may be any text
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle attr(H5Acreate_by_name(id(), object.c_str(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  check(H5Awrite(attr.get(), type.get(), value.c_str()), "writing attribute " + name);
}

void File::set_attribute(const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle attr(H5Acreate_by_name(id(), object.c_str(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
}

void File::set_attribute(const std::string& object, const std::string& name, const std::vector<std::int32_t>& value) {
  const hsize_t n = value.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "attribute space");
  Handle attr(H5Acreate_by_name(id(), object.c_str(), name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "creating attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT32, value.data()), "writing attribute " + name);
}

std::vector<std::size_t> File::shape(const std::string& name) const {
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  Handle space(H5Dget_space(ds.get()), H5Sclose, "dataspace of " + name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> d(rank > 0 ? rank : 0);
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return {d.begin(), d.end()};
}

std::vector<double> File::read_doubles(const std::string& name) const {
  std::size_t n = 1;
  for (std::size_t d : shape(name)) n *= d;
  std::vector<double> out(n);
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + name);
  return out;
}

std::string File::read_string_attribute(const std::string& object, const std::string& name) const {
  Handle attr(H5Aopen_by_name(id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "opening attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "attribute type");
  const std::size_t size = H5Tget_size(type.get());
  std::string s(size, '\0');
  check(H5Aread(attr.get(), type.get(), s.data()), "reading attribute " + name);
  const auto nul = s.find('\0');
  if (nul != std::string::npos) s.resize(nul);
  return s;
}

}  // namespace orbmaint::h5
