// A small RAII layer over the HDF5 C API: handles that close themselves, typed read/write
// of whole datasets and attributes, and errors that name the file and the object.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace granular::h5 {

// Every failure names the file and the object (dataset, group, attribute) it concerns.
class Error : public std::runtime_error {
 public:
  Error(const std::string& file, const std::string& object, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& object() const { return object_; }

 private:
  std::string file_, object_;
};

// Owns one hid_t and closes it with the right H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// A file or group location with the helpers the H5MD layer needs.
class Location {
 public:
  Location(std::string file, std::string path, Handle h)
      : file_(std::move(file)), path_(std::move(path)), h_(std::move(h)) {}
  hid_t id() const { return h_.get(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string child_path(const std::string& name) const;

  bool exists(const std::string& name) const;  // link exists (any depth, "a/b")
  Location group(const std::string& name) const;              // open existing
  Location require_group(const std::string& name) const;      // open or create
  std::vector<std::string> children() const;

  // Attributes on this location.
  bool has_attr(const std::string& name) const;
  std::vector<std::string> attr_names() const;
  bool attr_is_string(const std::string& name) const;
  void attr(const std::string& name, const std::string& value) const;
  void attr(const std::string& name, double value) const;
  void attr(const std::string& name, std::int64_t value) const;
  void attr(const std::string& name, const std::vector<int>& value) const;
  void attr(const std::string& name, const std::vector<std::string>& value) const;
  std::string attr_string(const std::string& name) const;
  double attr_double(const std::string& name) const;
  std::int64_t attr_int(const std::string& name) const;

  // Fixed datasets, written whole. shape empty = scalar.
  void write(const std::string& name, const std::vector<double>& data,
             const std::vector<hsize_t>& shape) const;
  void write(const std::string& name, const std::vector<std::int64_t>& data,
             const std::vector<hsize_t>& shape) const;
  void write_string(const std::string& name, const std::string& value) const;
  std::vector<double> read_double(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::int64_t> read_int(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::string read_string(const std::string& name) const;
  std::vector<hsize_t> shape(const std::string& name) const;

  // Extendable datasets along the first axis (H5MD time series), chunked one row per chunk.
  void create_extendable(const std::string& name, hid_t type, const std::vector<hsize_t>& row_shape,
                         hsize_t rows_per_chunk) const;
  void append(const std::string& name, const double* data, hsize_t rows, hsize_t row_size) const;
  void append(const std::string& name, const std::int64_t* data, hsize_t rows, hsize_t row_size) const;
  // Read rows [first, first+count) of an extendable or fixed dataset, flattened.
  std::vector<double> read_rows_double(const std::string& name, hsize_t first, hsize_t count) const;

 private:
  void write_raw(const std::string& name, hid_t memtype, const void* data,
                 const std::vector<hsize_t>& shape) const;
  void append_raw(const std::string& name, hid_t memtype, const void* data, hsize_t rows,
                  hsize_t row_size) const;
  std::string file_, path_;
  Handle h_;
};

enum class Mode { read, read_write, create };
// Opens a file; HDF5's own error stack printing is silenced, errors become h5::Error.
Location open_file(const std::string& path, Mode mode);

}  // namespace granular::h5
