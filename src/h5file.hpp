// src/h5file.hpp: the few HDF5 operations orbmaint needs, with RAII handles and errors as exceptions.
//
// Every id is owned by a Handle, so an error anywhere closes everything opened so far; HDF5's own
// error-stack printing is off (errors are reported once, as the exception's message).
//
// Layout conventions shared by every study (netCDF-4 compatible, so xarray/h5netcdf and h5py read
// the files with named dimensions): each dimension is a 1-D integer dataset made a dimension
// scale with its own name; every variable attaches the scales of its dimensions and carries
// `units` and `long_name`; coordinates along a dimension are listed in the 2-D variables'
// `coordinates` attribute.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

namespace orbmaint::h5 {

// Owns one hid_t and closes it with the right H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close, const std::string& what);
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t get() const { return id_; }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

class File {
 public:
  // A new file held in memory (HDF5's core driver): nothing touches the disk until image() is
  // written out by the caller, so a full disk is an ordinary write error and never an HDF5 one.
  static File create_in_memory();
  static File open_read(const std::string& path);
  hid_t id() const { return h_.get(); }
  void flush() const;
  // The bytes of the complete file (flushed), as it would be on disk.
  std::string image() const;

  // A dimension: a 1-D int32 dataset 0..n-1 that is a dimension scale named `name`.
  void add_dimension(const std::string& name, std::size_t n);
  // A dimension whose scale holds its coordinate values (float64, with units and long_name).
  void add_dimension(const std::string& name, const std::vector<double>& values, const std::string& units,
                     const std::string& long_name);
  // Variables along dimensions (names of earlier add_dimension calls).
  void write(const std::string& name, const std::vector<double>& data, const std::vector<std::string>& dims,
             const std::string& units, const std::string& long_name);
  void write(const std::string& name, const std::vector<std::int32_t>& data, const std::vector<std::string>& dims,
             const std::string& units, const std::string& long_name);
  void write(const std::string& name, const std::vector<std::string>& data, const std::string& dim,
             const std::string& long_name);
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, const std::vector<std::int32_t>& value);

  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<std::int32_t> read_ints(const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::size_t> shape(const std::string& name) const;

 private:
  explicit File(Handle h) : h_(std::move(h)) {}
  Handle make_dataset(const std::string& name, hid_t type, const std::vector<std::string>& dims);
  void write_numeric(const std::string& name, const void* data, hid_t file_type, hid_t mem_type,
                     const std::vector<std::string>& dims, const std::string& units, const std::string& long_name);
  void attach(hid_t dataset, const std::vector<std::string>& dims);
  Handle h_;
  std::vector<std::pair<std::string, std::size_t>> dims_;
};

}  // namespace orbmaint::h5
