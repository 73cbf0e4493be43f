#include "h5.hpp"

#include <algorithm>
#include <numeric>

namespace granular::h5 {
namespace {

std::string join(const std::string& a, const std::string& b) {
  if (a.empty() || a == "/") return "/" + b;
  return a + "/" + b;
}

hsize_t product(const std::vector<hsize_t>& s) {
  return std::accumulate(s.begin(), s.end(), hsize_t{1}, std::multiplies<>());
}

// A damaged file can claim any extent or element size. Before allocating for a read, refuse a
// claim that the file cannot hold: our datasets are unfiltered, so all their bytes are in the
// file; a filtered one (repacked with deflate elsewhere) may expand up to deflate's ~1032:1.
// Without this a flipped byte in a dimension became a terabyte allocation (fuzz_h5md).
void check_claim(const std::string& file, const std::string& object, hid_t any_id,
                 const std::vector<hsize_t>& extent, std::size_t element_size, bool filtered) {
  hsize_t bytes = element_size;
  bool overflow = false;
  for (hsize_t e : extent) overflow |= __builtin_mul_overflow(bytes, e, &bytes);
  hsize_t file_size = 0;
  hid_t f = H5Iget_file_id(any_id);
  if (f >= 0) {
    H5Fget_filesize(f, &file_size);
    H5Fclose(f);
  }
  const hsize_t limit = filtered ? file_size * 1100 : file_size;
  if (overflow || bytes > limit)
    throw Error(file, object,
                "claims " + (overflow ? std::string("more than 2^64") : std::to_string(bytes)) +
                    " bytes, more than the file's " + std::to_string(file_size) + " can hold (file damaged?)");
}

bool has_filters(hid_t dataset) {
  Handle dcpl(H5Dget_create_plist(dataset), H5Pclose);
  return dcpl && H5Pget_nfilters(dcpl.get()) > 0;
}

// HDF5 prints its error stack to stderr by default; we report our own errors instead.
void silence_hdf5() {
  static bool done = false;
  if (!done) {
    // No flush of still-open files at exit: after a failed write (disk full, ulimit -f) the
    // library's exit handler retries it and crashes. Our commits close their files
    // explicitly; a file left open is one whose commit failed and is discarded anyway.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    done = true;
  }
}

}  // namespace

Error::Error(const std::string& file, const std::string& object, const std::string& what)
    : std::runtime_error(file + (object.empty() ? "" : ": " + object) + ": " + what),
      file_(file),
      object_(object) {}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && closer_) closer_(id_);
  id_ = -1;
}

std::string Location::child_path(const std::string& name) const { return join(path_, name); }

bool Location::exists(const std::string& name) const {
  // Check each component so that "a/b" with a missing "a" is false, not an error.
  std::string partial;
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    partial = name.substr(0, end);
    if (H5Lexists(id(), partial.c_str(), H5P_DEFAULT) <= 0) return false;
    start = end + 1;
  }
  return true;
}

Location Location::group(const std::string& name) const {
  hid_t g = exists(name) ? H5Gopen2(id(), name.c_str(), H5P_DEFAULT) : -1;
  if (g < 0) throw Error(file_, child_path(name), "group not found");
  return Location(file_, child_path(name), Handle(g, H5Gclose));
}

Location Location::require_group(const std::string& name) const {
  if (exists(name)) return group(name);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  hid_t g = H5Gcreate2(id(), name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw Error(file_, child_path(name), "cannot create group");
  return Location(file_, child_path(name), Handle(g, H5Gclose));
}

std::vector<std::string> Location::children() const {
  std::vector<std::string> names;
  H5G_info_t info;
  if (H5Gget_info(id(), &info) < 0) throw Error(file_, path_, "cannot list group");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t n = H5Lget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) continue;
    std::string s(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), n + 1, H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

bool Location::has_attr(const std::string& name) const {
  return H5Aexists(id(), name.c_str()) > 0;
}

std::vector<std::string> Location::attr_names() const {
  std::vector<std::string> names;
  H5O_info_t info;
  if (H5Oget_info2(id(), &info, H5O_INFO_NUM_ATTRS) < 0) throw Error(file_, path_, "cannot list attributes");
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    ssize_t n = H5Aget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) continue;
    std::string s(static_cast<std::size_t>(n), '\0');
    H5Aget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), n + 1, H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

bool Location::attr_is_string(const std::string& name) const {
  if (!has_attr(name)) return false;
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle ft(H5Aget_type(a.get()), H5Tclose);
  return H5Tget_class(ft.get()) == H5T_STRING;
}

namespace {
void write_attr(const Location& loc, const std::string& name, hid_t type, hid_t space,
                const void* data) {
  if (H5Aexists(loc.id(), name.c_str()) > 0) {
    // A number of the same type and count is rewritten where it lies (a checkpoint's
    // attributes, every commit): no object-header churn in a file appended in place.
    Handle old(H5Aopen(loc.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
    Handle ot(H5Aget_type(old.get()), H5Tclose), os(H5Aget_space(old.get()), H5Sclose);
    if (H5Tget_class(ot.get()) != H5T_STRING && H5Tequal(ot.get(), type) > 0 &&
        H5Sget_simple_extent_npoints(os.get()) == H5Sget_simple_extent_npoints(space)) {
      if (H5Awrite(old.get(), type, data) < 0) throw Error(loc.file(), loc.path() + "@" + name, "cannot write attribute");
      return;
    }
    old.reset();
    H5Adelete(loc.id(), name.c_str());
  }
  Handle a(H5Acreate2(loc.id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a || H5Awrite(a.get(), type, data) < 0)
    throw Error(loc.file(), loc.path() + "@" + name, "cannot write attribute");
}
Handle string_type(std::size_t) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}
}  // namespace

void Location::attr(const std::string& name, const std::string& value) const {
  // An unchanged text (a checkpoint's format, every commit) is left as it is: rewriting a
  // variable-length string leaves its old global-heap object behind in the file.
  if (has_attr(name) && attr_is_string(name) && attr_string(name) == value) return;
  Handle t = string_type(value.size());
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  const char* p = value.c_str();
  write_attr(*this, name, t.get(), s.get(), &p);
}

void Location::attr(const std::string& name, double value) const {
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(*this, name, H5T_NATIVE_DOUBLE, s.get(), &value);
}

void Location::attr(const std::string& name, std::int64_t value) const {
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  write_attr(*this, name, H5T_NATIVE_INT64, s.get(), &value);
}

void Location::attr(const std::string& name, const std::vector<int>& value) const {
  hsize_t n = value.size();
  Handle s(H5Screate_simple(1, &n, nullptr), H5Sclose);
  write_attr(*this, name, H5T_NATIVE_INT, s.get(), value.data());
}

void Location::attr(const std::string& name, const std::vector<std::string>& value) const {
  Handle t = string_type(0);
  hsize_t n = value.size();
  Handle s(H5Screate_simple(1, &n, nullptr), H5Sclose);
  std::vector<const char*> p;
  for (const auto& v : value) p.push_back(v.c_str());
  write_attr(*this, name, t.get(), s.get(), p.data());
}

std::string Location::attr_string(const std::string& name) const {
  if (!has_attr(name)) throw Error(file_, path_ + "@" + name, "attribute not found");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle ft(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ft.get()) != H5T_STRING)
    throw Error(file_, path_ + "@" + name, "attribute is not a string");
  if (H5Tis_variable_str(ft.get()) > 0) {
    Handle t = string_type(0);
    char* p = nullptr;
    if (H5Aread(a.get(), t.get(), &p) < 0) throw Error(file_, path_ + "@" + name, "cannot read");
    std::string out = p ? p : "";
    if (p) H5free_memory(p);
    return out;
  }
  std::size_t n = H5Tget_size(ft.get());
  // A zero size (a damaged type) makes libhdf5's read divide by zero (SIGFPE).
  if (n == 0) throw Error(file_, path_ + "@" + name, "string type of size 0 (file damaged?)");
  check_claim(file_, path_ + "@" + name, a.get(), {}, n, false);
  std::string out(n, '\0');
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), n);
  if (H5Aread(a.get(), t.get(), out.data()) < 0) throw Error(file_, path_ + "@" + name, "cannot read");
  out.resize(out.find('\0') == std::string::npos ? n : out.find('\0'));
  return out;
}

double Location::attr_double(const std::string& name) const {
  if (!has_attr(name)) throw Error(file_, path_ + "@" + name, "attribute not found");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle sp(H5Aget_space(a.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(sp.get()) != 1)
    throw Error(file_, path_ + "@" + name, "attribute is not a scalar");
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw Error(file_, path_ + "@" + name, "attribute is not numeric");
  return v;
}

std::int64_t Location::attr_int(const std::string& name) const {
  if (!has_attr(name)) throw Error(file_, path_ + "@" + name, "attribute not found");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle sp(H5Aget_space(a.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(sp.get()) != 1)
    throw Error(file_, path_ + "@" + name, "attribute is not a scalar");
  std::int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0)
    throw Error(file_, path_ + "@" + name, "attribute is not numeric");
  return v;
}

void Location::write_raw(const std::string& name, hid_t memtype, const void* data,
                         const std::vector<hsize_t>& shape) const {
  if (exists(name)) {
    // Same shape and type (a checkpoint's arrays, every commit): overwritten where it lies,
    // so a file appended in place does not grow by a checkpoint per commit.
    Handle old(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (old && product(shape) > 0 && shape == this->shape(name)) {
      Handle ot(H5Dget_type(old.get()), H5Tclose);
      if (H5Tget_class(ot.get()) != H5T_STRING && H5Tget_class(ot.get()) == H5Tget_class(memtype) &&
          H5Tget_size(ot.get()) == H5Tget_size(memtype)) {
        if (H5Dwrite(old.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
          throw Error(file_, child_path(name), "cannot write dataset");
        return;
      }
    }
    old.reset();
    H5Ldelete(id(), name.c_str(), H5P_DEFAULT);
  }
  Handle space(shape.empty() ? H5Screate(H5S_SCALAR)
                             : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
               H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), memtype, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose);
  if (!d) throw Error(file_, child_path(name), "cannot create dataset");
  if (product(shape) > 0 && H5Dwrite(d.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error(file_, child_path(name), "cannot write dataset");
}

void Location::write(const std::string& name, const std::vector<double>& data,
                     const std::vector<hsize_t>& shape) const {
  if (product(shape) != data.size()) throw Error(file_, child_path(name), "shape does not match data");
  write_raw(name, H5T_NATIVE_DOUBLE, data.data(), shape);
}

void Location::write(const std::string& name, const std::vector<std::int64_t>& data,
                     const std::vector<hsize_t>& shape) const {
  if (product(shape) != data.size()) throw Error(file_, child_path(name), "shape does not match data");
  write_raw(name, H5T_NATIVE_INT64, data.data(), shape);
}

void Location::write_string(const std::string& name, const std::string& value) const {
  Handle t = string_type(0);
  const char* p = value.c_str();
  write_raw(name, t.get(), &p, {});
}

std::vector<hsize_t> Location::shape(const std::string& name) const {
  if (!exists(name)) throw Error(file_, child_path(name), "dataset not found");
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d) throw Error(file_, child_path(name), "not a dataset");
  Handle sp(H5Dget_space(d.get()), H5Sclose);
  int nd = H5Sget_simple_extent_ndims(sp.get());
  if (nd < 0) throw Error(file_, child_path(name), "cannot read shape");
  std::vector<hsize_t> s(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(sp.get(), s.data(), nullptr);
  return s;
}

namespace {
template <class T>
std::vector<T> read_all(const Location& loc, const std::string& name, hid_t memtype,
                        std::vector<hsize_t>* shape_out) {
  auto s = loc.shape(name);
  Handle d(H5Dopen2(loc.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle ft(H5Dget_type(d.get()), H5Tclose);
  H5T_class_t c = H5Tget_class(ft.get());
  if (c != H5T_FLOAT && c != H5T_INTEGER)
    throw Error(loc.file(), loc.child_path(name), "dataset is not numeric");
  check_claim(loc.file(), loc.child_path(name), d.get(), s, std::max<std::size_t>(H5Tget_size(ft.get()), 1),
              has_filters(d.get()));
  std::vector<T> out(product(s));
  if (!out.empty() && H5Dread(d.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error(loc.file(), loc.child_path(name), "cannot read dataset (file damaged?)");
  if (shape_out) *shape_out = s;
  return out;
}
}  // namespace

std::vector<double> Location::read_double(const std::string& name, std::vector<hsize_t>* shape) const {
  return read_all<double>(*this, name, H5T_NATIVE_DOUBLE, shape);
}

std::vector<std::int64_t> Location::read_int(const std::string& name, std::vector<hsize_t>* shape) const {
  return read_all<std::int64_t>(*this, name, H5T_NATIVE_INT64, shape);
}

std::string Location::read_string(const std::string& name) const {
  if (!exists(name)) throw Error(file_, child_path(name), "dataset not found");
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle ft(H5Dget_type(d.get()), H5Tclose);
  if (!d || H5Tget_class(ft.get()) != H5T_STRING)
    throw Error(file_, child_path(name), "dataset is not a string");
  Handle sp(H5Dget_space(d.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(sp.get()) != 1)
    throw Error(file_, child_path(name), "dataset is not a scalar string");
  if (H5Tis_variable_str(ft.get()) > 0) {
    Handle t = string_type(0);
    char* p = nullptr;
    if (H5Dread(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
      throw Error(file_, child_path(name), "cannot read string");
    std::string out = p ? p : "";
    if (p) H5free_memory(p);
    return out;
  }
  std::size_t n = H5Tget_size(ft.get());
  if (n == 0) throw Error(file_, child_path(name), "string type of size 0 (file damaged?)");
  check_claim(file_, child_path(name), d.get(), {}, n, has_filters(d.get()));
  std::string out(n, '\0');
  if (H5Dread(d.get(), ft.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error(file_, child_path(name), "cannot read string");
  out.resize(out.find('\0') == std::string::npos ? n : out.find('\0'));
  return out;
}

void Location::create_extendable(const std::string& name, hid_t type,
                                 const std::vector<hsize_t>& row_shape, hsize_t rows_per_chunk) const {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{rows_per_chunk};
  for (auto r : row_shape) {
    dims.push_back(r);
    maxdims.push_back(r);
    chunk.push_back(r);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
           H5Dclose);
  if (!d) throw Error(file_, child_path(name), "cannot create dataset");
}

void Location::append_raw(const std::string& name, hid_t memtype, const void* data, hsize_t rows,
                          hsize_t row_size) const {
  if (rows == 0) return;
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d) throw Error(file_, child_path(name), "dataset not found");
  Handle sp(H5Dget_space(d.get()), H5Sclose);
  int nd = H5Sget_simple_extent_ndims(sp.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(sp.get(), dims.data(), nullptr);
  hsize_t rs = 1;
  for (int i = 1; i < nd; ++i) rs *= dims[static_cast<std::size_t>(i)];
  if (rs != row_size) throw Error(file_, child_path(name), "row size does not match dataset");
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = dims[0];
  count[0] = rows;
  dims[0] += rows;
  if (H5Dset_extent(d.get(), dims.data()) < 0) throw Error(file_, child_path(name), "cannot extend");
  Handle fsp(H5Dget_space(d.get()), H5Sclose);
  H5Sselect_hyperslab(fsp.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle msp(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(d.get(), memtype, msp.get(), fsp.get(), H5P_DEFAULT, data) < 0)
    throw Error(file_, child_path(name), "cannot write (disk full?)");
}

void Location::append(const std::string& name, const double* data, hsize_t rows, hsize_t row_size) const {
  append_raw(name, H5T_NATIVE_DOUBLE, data, rows, row_size);
}

void Location::append(const std::string& name, const std::int64_t* data, hsize_t rows,
                      hsize_t row_size) const {
  append_raw(name, H5T_NATIVE_INT64, data, rows, row_size);
}

std::vector<double> Location::read_rows_double(const std::string& name, hsize_t first,
                                               hsize_t count_rows) const {
  auto dims = shape(name);
  if (dims.empty() || first + count_rows > dims[0])
    throw Error(file_, child_path(name), "rows out of range");
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle fsp(H5Dget_space(d.get()), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = first;
  count[0] = count_rows;
  Handle ft(H5Dget_type(d.get()), H5Tclose);
  check_claim(file_, child_path(name), d.get(), count, std::max<std::size_t>(H5Tget_size(ft.get()), 1),
              has_filters(d.get()));
  H5Sselect_hyperslab(fsp.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle msp(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  std::vector<double> out(product(count));
  if (!out.empty() && H5Dread(d.get(), H5T_NATIVE_DOUBLE, msp.get(), fsp.get(), H5P_DEFAULT, out.data()) < 0)
    throw Error(file_, child_path(name), "cannot read rows (file damaged?)");
  return out;
}

Location open_file(const std::string& path, Mode mode) {
  silence_hdf5();
  hid_t f = -1;
  if (mode == Mode::create) {
    f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) throw Error(path, "", "cannot create file (directory missing or not writable?)");
  } else {
    htri_t is = H5Fis_hdf5(path.c_str());
    if (is < 0) throw Error(path, "", "cannot open file (missing or unreadable)");
    if (is == 0) throw Error(path, "", "not an HDF5 file");
    f = H5Fopen(path.c_str(), mode == Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0) throw Error(path, "", "cannot open HDF5 file (truncated or damaged?)");
  }
  return Location(path, "/", Handle(f, H5Fclose));
}

}  // namespace granular::h5
