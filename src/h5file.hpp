// src/h5file.hpp: the few HDF5 operations orbmaint needs, with RAII handles and errors as exceptions.
//
// Every id is owned by a Handle, so an error anywhere closes everything opened so far; HDF5's own
// error-stack printing is off (errors are reported once, as the exception's message).
//
// Layout conventions shared by every study (netCDF-4 compatible, so xarray/h5netcdf and h5py read
// the files with named dimensions): each dimension is a 1-D integer dataset made a dimension
// scale with its own name; every variable attaches the scales of its dimensions and carries
// `units` and `long_name`; coordinates along a dimension are listed in the 2-D variables'
// `coordinates` attribute. No object carries creation or modification times, so the same content
// gives the same bytes.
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
  // Closes now, throwing if HDF5 reports an error (the destructor cannot).
  void close_now(const std::string& what);

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

class File {
 public:
  // A new file held in memory (HDF5's core driver): nothing touches the disk until image() is
  // written out by the caller, so a full disk is an ordinary write error and never an HDF5 one.
  static File create_in_memory();
  // A new file on disk at `path` (replaced if it exists), written as the calls come.
  static File create(const std::string& path);
  static File open_read(const std::string& path);
  hid_t id() const { return h_.get(); }
  void flush() const;
  // Flushes and closes the file, so that a write error (a full disk) is an exception here rather
  // than lost in a destructor. Nothing may be called after it.
  void close();
  // The bytes of the complete file (flushed), as it would be on disk.
  std::string image() const;

  // A dimension of n without coordinate values (netCDF's "dimension but not a variable").
  void add_dimension(const std::string& name, std::size_t n);
  // A dimension whose scale holds its coordinate values (float64, with units and long_name).
  void add_dimension(const std::string& name, const std::vector<double>& values, const std::string& units,
                     const std::string& long_name);
  // Variables along dimensions (names of earlier add_dimension calls).
  void write(const std::string& name, const std::vector<double>& data, const std::vector<std::string>& dims,
             const std::string& units, const std::string& long_name);
  void write(const std::string& name, const std::vector<std::string>& data, const std::string& dim,
             const std::string& long_name);
  // Strings as netCDF's character arrays (NC_CHAR): one-byte characters along dims plus a last
  // dimension length_dim as long as the longest string (added here), NUL-padded, data in C order.
  // netCDF-C reads them (it cannot read fixed-length HDF5 strings), and xarray joins the last
  // dimension into fixed-width bytes, which it carries through interp (variable-length strings
  // along an interpolated dimension make Dataset.interp fail).
  void write_chars(const std::string& name, const std::vector<std::string>& data, const std::vector<std::string>& dims,
                   const std::string& length_dim, const std::string& long_name);
  // One variable-length string as a scalar dataset: no size limit, unlike an attribute's 64 KiB.
  void write_scalar_string(const std::string& name, const std::string& value, const std::string& long_name);

  // Chunks of fewer values are stored as they are: deflating the thesis catalogue's 21-value chunks
  // shrinks the file by a fifth, while setting up zlib for each of its 1250 chunks took 3 % of the
  // whole catalogue's time.
  static constexpr std::size_t kMinDeflatedChunkValues = 512;
  // A variable written piece by piece (write_slab): chunked as `chunk`, and shuffled and deflated
  // when a chunk holds at least kMinDeflatedChunkValues values. `fill`: the value where nothing is
  // written, also stored as the netCDF `_FillValue` (float datasets only; nullptr for none).
  void create_chunked(const std::string& name, hid_t file_type, const std::vector<std::string>& dims,
                      const std::vector<std::size_t>& chunk, const std::string& units, const std::string& long_name,
                      const double* fill = nullptr);
  // The box [offset, offset + count) of a dataset, from or into contiguous memory of mem_type (C order).
  void write_slab(const std::string& name, hid_t mem_type, const std::vector<std::size_t>& offset,
                  const std::vector<std::size_t>& count, const void* data);
  void read_slab(const std::string& name, hid_t mem_type, const std::vector<std::size_t>& offset,
                 const std::vector<std::size_t>& count, void* data) const;
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, const std::vector<std::int32_t>& value);

  std::vector<double> read_doubles(const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  // A scalar (or one-element) string dataset, fixed-length or variable-length.
  std::string read_scalar_string(const std::string& name) const;
  std::vector<std::size_t> shape(const std::string& name) const;
  bool has(const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  H5T_class_t type_class(const std::string& name) const;

 private:
  explicit File(Handle h) : h_(std::move(h)) {}
  Handle make_dataset(const std::string& name, hid_t type, const std::vector<std::string>& dims,
                      hid_t dcpl = H5P_DEFAULT);
  hid_t dataset(const std::string& name) const;  // opened once, kept for the slabs
  void write_numeric(const std::string& name, const void* data, hid_t file_type, hid_t mem_type,
                     const std::vector<std::string>& dims, const std::string& units, const std::string& long_name);
  void attach(hid_t dataset, const std::vector<std::string>& dims);
  Handle h_;
  std::vector<std::pair<std::string, std::size_t>> dims_;
  mutable std::vector<std::pair<std::string, Handle>> open_;  // datasets of write_slab / read_slab
};

}  // namespace orbmaint::h5
