// src/h5file.cpp: see h5file.hpp.
#include "h5file.hpp"

#include <hdf5_hl.h>

#include <stdexcept>

namespace orbmaint::h5 {

namespace {
void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
// HDF5 prints its own error stack by default; orbmaint reports errors itself, in one line.
void quiet() {
  static const bool once = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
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

File File::create_in_memory() {
  quiet();
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
  check(H5Pset_fapl_core(access.get(), 1 << 20, /*backing_store=*/0), "in-memory file driver");
  return File(Handle(H5Fcreate("orbmaint-in-memory.h5", H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), H5Fclose,
                     "creating an in-memory file"));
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

Handle File::make_dataset(const std::string& name, hid_t type, const std::vector<std::string>& dims) {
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
  Handle space(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr), H5Sclose, "dataspace");
  return Handle(H5Dcreate2(id(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                "creating dataset " + name);
}

void File::attach(hid_t dataset, const std::vector<std::string>& dims) {
  for (unsigned i = 0; i < dims.size(); ++i) {
    Handle scale(H5Dopen2(id(), dims[i].c_str(), H5P_DEFAULT), H5Dclose, "opening scale " + dims[i]);
    check(H5DSattach_scale(dataset, scale.get(), i), "attaching scale " + dims[i]);
  }
}

void File::add_dimension(const std::string& name, std::size_t n) {
  dims_.emplace_back(name, n);
  std::vector<std::int32_t> index(n);
  for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<std::int32_t>(i);
  Handle ds = make_dataset(name, H5T_NATIVE_INT32, {name});
  check(H5Dwrite(ds.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, index.data()), "writing " + name);
  check(H5DSset_scale(ds.get(), name.c_str()), "making " + name + " a dimension scale");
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

void File::write(const std::string& name, const std::vector<std::int32_t>& data, const std::vector<std::string>& dims,
                 const std::string& units, const std::string& long_name) {
  write_numeric(name, data.data(), H5T_STD_I32LE, H5T_NATIVE_INT32, dims, units, long_name);
}

void File::write(const std::string& name, const std::vector<std::string>& data, const std::string& dim,
                 const std::string& long_name) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "string size");
  Handle ds = make_dataset(name, type.get(), {dim});
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  check(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "writing " + name);
  attach(ds.get(), {dim});
  set_attribute(name, "long_name", long_name);
}

void File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type.get(), value.empty() ? 1 : value.size()), "string size");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "string padding");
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

std::vector<std::int32_t> File::read_ints(const std::string& name) const {
  std::size_t n = 1;
  for (std::size_t d : shape(name)) n *= d;
  std::vector<std::int32_t> out(n);
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, "opening dataset " + name);
  check(H5Dread(ds.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + name);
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
