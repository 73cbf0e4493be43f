#include "h5md.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace granular::h5md {
namespace fs = std::filesystem;
using h5::Error;
using h5::Location;

namespace {

constexpr const char* kLength = "sigma_0";
constexpr const char* kTime = "sqrt(m/k_n)";
constexpr const char* kVelocity = "sigma_0/sqrt(m/k_n)";
constexpr const char* kAngular = "1/sqrt(m/k_n)";
constexpr const char* kParticles = "particles/all";
constexpr const char* kLeesEdwards = "particles/all/lees_edwards";

// H5MD time-dependent element: a group with step, time and value (value rows of `row` shape).
void create_element(const Location& parent, const std::string& name, hid_t type,
                    const std::vector<hsize_t>& row, const std::string& unit, hsize_t chunk_rows) {
  Location g = parent.require_group(name);
  g.create_extendable("step", H5T_NATIVE_INT64, {}, chunk_rows);
  g.create_extendable("time", H5T_NATIVE_DOUBLE, {}, chunk_rows);
  g.create_extendable("value", type, row, chunk_rows);
  hid_t v = H5Dopen2(g.id(), "value", H5P_DEFAULT);
  Location vv(g.file(), g.child_path("value"), h5::Handle(v, H5Dclose));
  if (!unit.empty()) vv.attr("unit", unit);
  hid_t tt = H5Dopen2(g.id(), "time", H5P_DEFAULT);
  Location tl(g.file(), g.child_path("time"), h5::Handle(tt, H5Dclose));
  tl.attr("unit", std::string(kTime));
}

Location open_dataset(const Location& parent, const std::string& name) {
  if (!parent.exists(name)) throw Error(parent.file(), parent.child_path(name), "dataset not found");
  hid_t d = H5Dopen2(parent.id(), name.c_str(), H5P_DEFAULT);
  if (d < 0) throw Error(parent.file(), parent.child_path(name), "not a dataset");
  return Location(parent.file(), parent.child_path(name), h5::Handle(d, H5Dclose));
}

void append_element(const Location& parent, const std::string& name, std::int64_t step, double time,
                    const double* value, hsize_t row_size) {
  Location g = parent.group(name);
  g.append("step", &step, 1, 1);
  g.append("time", &time, 1, 1);
  g.append("value", value, 1, row_size);
}

void append_element(const Location& parent, const std::string& name, std::int64_t step, double time,
                    const std::int64_t* value, hsize_t row_size) {
  Location g = parent.group(name);
  g.append("step", &step, 1, 1);
  g.append("time", &time, 1, 1);
  g.append("value", value, 1, row_size);
}

bool fsync_path(const std::string& path, bool directory) {
  int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

// Length along the first axis; a scalar or missing dataset is an error naming it.
hsize_t rows_of(const Location& g, const std::string& name) {
  const auto s = g.shape(name);
  if (s.empty()) throw Error(g.file(), g.child_path(name), "expected an array, found a scalar");
  return s[0];
}

// Length of the "file: object: " prefix of an Error's message.
std::size_t prefix_length(const Error& e) {
  return e.file().size() + (e.object().empty() ? 0 : 2 + e.object().size()) + 2;
}

}  // namespace

std::string spare_path(const std::string& path) { return path + ".tmp"; }

void remove_spare(const std::string& path) {
  std::error_code ec;
  fs::remove(spare_path(path), ec);
}

void (*Writer::commit_stage_hook)(const char*) = nullptr;

Writer::Writer(std::string path, FileHeader header) : path_(std::move(path)) {
  for (const auto& s : header.series) series_names_.push_back(s.name);
  header_ = std::move(header);
}

Writer::Writer(std::string path) : path_(std::move(path)) {
  Reader r(path_);
  series_names_ = r.series_names();
  // A spare left by a kill may be half written: the first commit copies PATH afresh.
  remove_spare(path_);
}

Writer::~Writer() { remove_spare(path_); }

void Writer::add_series(std::int64_t step, double time, const std::vector<double>& values) {
  if (values.size() != series_names_.size())
    throw Error(path_, "observables", "series row has the wrong number of values");
  pending_.series_step.push_back(step);
  pending_.series_time.push_back(time);
  pending_.series_values.insert(pending_.series_values.end(), values.begin(), values.end());
  buffered_bytes_ += (values.size() + 2) * sizeof(double);
}

void Writer::add_frame(const Frame& frame) {
  pending_.frames.push_back(frame);
  buffered_bytes_ += (frame.position.size() + frame.velocity.size() + frame.angular_velocity.size() + 5) * sizeof(double);
}
void Writer::set_checkpoint(Checkpoint checkpoint) { pending_.checkpoint = std::move(checkpoint); }
void Writer::set_table(const std::string& name, Table table) { pending_.tables[name] = std::move(table); }
void Writer::set_attrs(const std::string& group, const std::map<std::string, double>& numbers,
                       const std::map<std::string, std::string>& strings) {
  auto& a = pending_.attrs[group];
  for (const auto& [k, v] : numbers) a.first[k] = v;
  for (const auto& [k, v] : strings) a.second[k] = v;
}

void Writer::create_layout(const Location& root) const {
  const FileHeader& h = *header_;
  const hsize_t n = h.particles.size();
  Location meta = root.require_group("h5md");
  meta.attr("version", std::vector<int>{1, 1});
  Location author = meta.require_group("author");
  author.attr("name", h.provenance.count("author") ? h.provenance.at("author") : std::string("unknown"));
  Location creator = meta.require_group("creator");
  creator.attr("name", std::string("granular"));
  creator.attr("version", h.provenance.count("version") ? h.provenance.at("version") : std::string("unknown"));
  Location le_module = meta.require_group("modules/lees_edwards");
  le_module.attr("version", std::vector<int>{1, 0});

  Location all = root.require_group(kParticles);
  Location box = all.require_group("box");
  box.attr("dimension", std::int64_t{2});
  box.attr("boundary", std::vector<std::string>{"periodic", "periodic"});
  box.write("edges", std::vector<double>{h.box_length, h.box_length}, {2});
  open_dataset(box, "edges").attr("unit", std::string(kLength));

  all.write("diameter", h.particles.diameter, {n});
  open_dataset(all, "diameter").attr("unit", std::string(kLength));
  all.write("mass", h.particles.mass, {n});
  open_dataset(all, "mass").attr("unit", std::string("m"));
  all.write("species", h.particles.species, {n});
  all.write("id", h.particles.id, {n});

  create_element(all, "position", H5T_NATIVE_DOUBLE, {n, 2}, kLength, 1);
  create_element(all, "velocity", H5T_NATIVE_DOUBLE, {n, 2}, kVelocity, 1);
  open_dataset(all.group("velocity"), "value").attr("frame", std::string("lab"));
  create_element(all, "angular_velocity", H5T_NATIVE_DOUBLE, {n}, kAngular, 1);

  Location le = root.require_group(kLeesEdwards);
  create_element(le, "offset", H5T_NATIVE_DOUBLE, {}, kLength, 64);
  create_element(le, "direction", H5T_NATIVE_INT64, {}, "", 64);
  create_element(le, "normal", H5T_NATIVE_INT64, {}, "", 64);
  create_element(le, "strain", H5T_NATIVE_DOUBLE, {}, "1", 64);
  create_element(le, "shear_rate", H5T_NATIVE_DOUBLE, {}, kAngular, 64);

  Location obs = root.require_group("observables");
  std::string order;
  for (const auto& s : h.series) {
    create_element(obs, s.name, H5T_NATIVE_DOUBLE, {}, s.unit, 1024);
    order += (order.empty() ? "" : ",") + s.name;
  }
  obs.attr("series_order", order);  // the column order of Writer::add_series

  Location params = root.require_group("parameters");
  params.write_string("config", h.config_toml);
  Location prov = params.require_group("provenance");
  for (const auto& [k, v] : h.provenance) prov.attr(k, v);
  Location run = params.require_group("run");
  for (const auto& [k, v] : h.run_numbers) run.attr(k, v);
  for (const auto& [k, v] : h.run_strings) run.attr(k, v);
}

namespace {

void write_series(const Location& root, const std::vector<std::string>& names, const Writer::Batch& b) {
  if (b.series_step.empty()) return;
  Location obs = root.group("observables");
  const std::size_t rows = b.series_step.size(), cols = names.size();
  std::vector<double> column(rows);
  for (std::size_t c = 0; c < cols; ++c) {
    Location g = obs.group(names[c]);
    for (std::size_t r = 0; r < rows; ++r) column[r] = b.series_values[r * cols + c];
    g.append("step", b.series_step.data(), rows, 1);
    g.append("time", b.series_time.data(), rows, 1);
    g.append("value", column.data(), rows, 1);
  }
}

void write_frames(const Location& root, const std::string& path, const std::vector<Frame>& frames) {
  if (frames.empty()) return;
  Location all = root.group(kParticles);
  Location le = root.group(kLeesEdwards);
  const hsize_t n = rows_of(all, "id");
  for (const Frame& f : frames) {
    if (f.size() != n || f.position.size() != 2 * n || f.velocity.size() != 2 * n)
      throw Error(path, "particles/all", "frame has the wrong particle count");
    append_element(all, "position", f.step, f.time, f.position.data(), 2 * n);
    append_element(all, "velocity", f.step, f.time, f.velocity.data(), 2 * n);
    append_element(all, "angular_velocity", f.step, f.time, f.angular_velocity.data(), n);
    const std::int64_t direction = 0, normal = 1;  // flow along x, gradient along y
    append_element(le, "offset", f.step, f.time, &f.lees_edwards_offset, 1);
    append_element(le, "direction", f.step, f.time, &direction, 1);
    append_element(le, "normal", f.step, f.time, &normal, 1);
    append_element(le, "strain", f.step, f.time, &f.strain, 1);
    append_element(le, "shear_rate", f.step, f.time, &f.shear_rate, 1);
  }
}

void write_checkpoint(const Location& root, const Checkpoint& cp) {
  // Kept group: datasets of an unchanged shape are overwritten where they lie (h5::Location::
  // write), so the file does not grow by a checkpoint per commit.
  Location c = root.require_group("checkpoint");
  for (const auto& name : c.children())
    if (!cp.real.count(name) && !cp.integer.count(name)) H5Ldelete(c.id(), name.c_str(), H5P_DEFAULT);
  for (const auto& name : c.attr_names())
    if (!cp.scalar.count(name) && !cp.text.count(name)) H5Adelete(c.id(), name.c_str());
  for (const auto& [k, v] : cp.real) c.write(k, v, {v.size()});
  for (const auto& [k, v] : cp.integer) c.write(k, v, {v.size()});
  for (const auto& [k, v] : cp.scalar) c.attr(k, v);
  for (const auto& [k, v] : cp.text) c.attr(k, v);
}

void stage(const char* name) {
  if (Writer::commit_stage_hook) Writer::commit_stage_hook(name);
}

// Swaps the two names atomically; false where that fails (then nothing moved).
bool exchange(const std::string& a, const std::string& b) {
#ifdef RENAME_EXCHANGE
  // Any refusal (EINVAL: a file system without it) falls back to a rename, which reports.
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
  (void)a;
  (void)b;
  return false;
#endif
}

// True if no other process holds `path` open through HDF5 (which takes a shared flock for
// reading): only then may the spare be written in place under nobody's feet.
bool nobody_reading(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

}  // namespace

void Writer::write_batch(const Location& root, const Batch& b, bool with_checkpoint) const {
  write_series(root, series_names_, b);
  write_frames(root, path_, b.frames);
  if (with_checkpoint && b.checkpoint) write_checkpoint(root, *b.checkpoint);
  for (const auto& [name, table] : b.tables) {
    if (root.exists(name)) H5Ldelete(root.id(), name.c_str(), H5P_DEFAULT);
    Location g = root.require_group(name);
    for (const auto& [col, v] : table.columns) {
      g.write(col, v, {v.size()});
      auto u = table.units.find(col);
      if (u != table.units.end()) open_dataset(g, col).attr("unit", u->second);
    }
  }
  for (const auto& [group, a] : b.attrs) {
    Location g = root.require_group(group);
    for (const auto& [k, v] : a.first) g.attr(k, v);
    for (const auto& [k, v] : a.second) g.attr(k, v);
  }
}

// The spare, brought up to PATH's last commit: in place if it is one commit behind and
// nobody reads it, else a fresh copy of PATH (a new inode: a reader of the old one keeps it).
Location Writer::open_spare(const std::string& spare) {
  if (spare_valid_ && nobody_reading(spare)) {
    try {
      Location root = h5::open_file(spare, h5::Mode::read_write);
      write_batch(root, previous_, !pending_.checkpoint);
      return root;
    } catch (const Error&) {
      // Opened but not caught up (e.g. HDF5's own lock refused it): copy instead.
    }
  }
  std::error_code ec;
  fs::remove(spare, ec);
  fs::copy_file(path_, spare, fs::copy_options::overwrite_existing, ec);
  if (ec) throw Error(path_, "", "cannot copy to " + spare + " for an atomic commit: " + ec.message());
  ++full_copies_;
  return h5::open_file(spare, h5::Mode::read_write);
}

void Writer::commit() {
  const std::string spare = spare_path(path_);
  std::error_code ec;
  // Whatever fails below (disk full, file size limit, unwritable directory), PATH keeps its
  // last commit and the partial spare is removed.
  errno = 0;
  const bool created = header_.has_value();
  try {
    stage("begin");
    std::optional<Location> root;
    if (created) {
      fs::remove(spare, ec);
      root.emplace(h5::open_file(spare, h5::Mode::create));
      create_layout(*root);
      if (H5Fflush(root->id(), H5F_SCOPE_GLOBAL) < 0) throw Error(spare, "", "cannot write (disk full?)");
    } else {
      root.emplace(open_spare(spare));
    }
    stage("caught_up");
    write_batch(*root, pending_, true);
    stage("appended");
    if (H5Fflush(root->id(), H5F_SCOPE_GLOBAL) < 0) throw Error(spare, "", "cannot flush (disk full?)");
    root.reset();  // closes the file before it is checked
    // Only a file that reads back replaces the last commit.
    Reader check(spare);
    if (!fsync_path(spare, false)) throw Error(spare, "", "cannot sync to disk");
    stage("synced");
  } catch (const Error& e) {
    const int err = errno;  // the system's reason, from the write() inside HDF5
    fs::remove(spare, ec);
    spare_valid_ = false;
    const bool disk = err == ENOSPC || err == EFBIG || err == EDQUOT || err == EACCES || err == EROFS || err == EIO;
    const std::string what = e.what();
    if (disk && what.find(std::strerror(err)) == std::string::npos)
      throw Error(e.file(), e.object(), what.substr(std::min(what.size(), prefix_length(e))) + ": " + std::strerror(err));
    throw;
  } catch (...) {
    fs::remove(spare, ec);
    spare_valid_ = false;
    throw;
  }
  // A new file has no old commit to keep as the spare; elsewhere the old commit becomes it.
  spare_valid_ = !created && exchange(spare, path_);
  if (!spare_valid_ && std::rename(spare.c_str(), path_.c_str()) != 0) {
    std::string why = std::strerror(errno);
    fs::remove(spare, ec);
    throw Error(path_, "", "cannot replace file: " + why);
  }
  stage("exchanged");
  fs::path parent = fs::path(path_).parent_path();
  fsync_path(parent.empty() ? "." : parent.string(), true);
  header_.reset();
  previous_ = std::move(pending_);
  pending_ = Batch();
  buffered_bytes_ = 0;
  stage("done");
}

// ----------------------------------------------------------------------------------------

Reader::Reader(const std::string& path) : path_(path), root_(h5::open_file(path, h5::Mode::read)) {
  if (!root_.exists("h5md")) throw Error(path_, "/h5md", "not an H5MD file (group missing)");
  {
    // H5MD 1.x only: another major version may lay the file out differently.
    Location meta = root_.group("h5md");
    if (!meta.has_attr("version")) throw Error(path_, "/h5md@version", "attribute missing (not an H5MD file?)");
    h5::Handle a(H5Aopen(meta.id(), "version", H5P_DEFAULT), H5Aclose);
    h5::Handle sp(H5Aget_space(a.get()), H5Sclose);
    int v[2] = {0, 0};
    if (H5Sget_simple_extent_npoints(sp.get()) != 2 || H5Aread(a.get(), H5T_NATIVE_INT, v) < 0)
      throw Error(path_, "/h5md@version", "expected two integers [major, minor]");
    if (v[0] != 1)
      throw Error(path_, "/h5md@version", "H5MD version " + std::to_string(v[0]) + "." + std::to_string(v[1]) +
                                              " is not supported (this reader knows 1.x)");
  }
  if (!root_.exists(kParticles)) throw Error(path_, std::string("/") + kParticles, "group missing");
  Location all = root_.group(kParticles);
  std::vector<hsize_t> shape;
  particles_.id = all.read_int("id", &shape);
  if (shape.size() != 1) throw Error(path_, all.child_path("id"), "expected shape [N]");
  const std::size_t n = particles_.id.size();
  auto check1 = [&](const char* name) {
    auto s = all.shape(name);
    if (s.size() != 1 || s[0] != n)
      throw Error(path_, all.child_path(name), "expected shape [" + std::to_string(n) + "], the length of /particles/all/id");
  };
  check1("diameter");
  check1("mass");
  check1("species");
  particles_.diameter = all.read_double("diameter");
  particles_.mass = all.read_double("mass");
  particles_.species = all.read_int("species");
  // Rows are in id order (docs/FORMAT.md): row k is particle k.
  for (std::size_t k = 0; k < n; ++k)
    if (particles_.id[k] != static_cast<std::int64_t>(k))
      throw Error(path_, all.child_path("id"), "row " + std::to_string(k) + " holds id " +
                                                   std::to_string(particles_.id[k]) + " (rows must be in id order)");
  for (std::size_t k = 0; k < n; ++k) {
    if (!(std::isfinite(particles_.diameter[k]) && particles_.diameter[k] > 0))
      throw Error(path_, all.child_path("diameter"), "row " + std::to_string(k) + " is not a positive number");
    if (!(std::isfinite(particles_.mass[k]) && particles_.mass[k] > 0))
      throw Error(path_, all.child_path("mass"), "row " + std::to_string(k) + " is not a positive number");
  }
  Location box = all.group("box");
  auto edges = box.read_double("edges");
  if (edges.size() != 2 || !(edges[0] > 0) || !std::isfinite(edges[0]) || edges[0] != edges[1])
    throw Error(path_, box.child_path("edges"), "expected two equal positive box edges");
  box_length_ = edges[0];
  auto ps = all.shape("position/value");
  if (ps.size() != 3 || ps[1] != n || ps[2] != 2)
    throw Error(path_, all.child_path("position/value"), "expected shape [T, N, 2]");
  frame_count_ = ps[0];
  for (const char* name : {"position/step", "position/time"}) {
    const auto s = all.shape(name);
    if (s.size() != 1 || s[0] != frame_count_)
      throw Error(path_, all.child_path(name), "expected shape [" + std::to_string(frame_count_) +
                                                   "] like position/value");
  }
  auto as = all.shape("angular_velocity/value");
  if (as.size() != 2 || as[0] != frame_count_ || as[1] != n)
    throw Error(path_, all.child_path("angular_velocity/value"), "expected shape [T, N]");
  Location g = root_.group(kLeesEdwards);
  for (const char* le : {"offset/value", "strain/value", "shear_rate/value"}) {
    const auto s = g.shape(le);
    if (s.size() != 1 || s[0] != frame_count_)
      throw Error(path_, g.child_path(le), "expected shape [" + std::to_string(frame_count_) +
                                               "] (one value per frame)");
  }
}

bool Reader::has_velocity() const {
  Location all = root_.group(kParticles);
  if (!all.exists("velocity/value")) return false;
  auto vs = all.shape("velocity/value");
  return vs.size() == 3 && vs[0] == frame_count_ && vs[1] == particles_.size() && vs[2] == 2;
}

Frame Reader::frame(long k) const {
  long t = static_cast<long>(frame_count_);
  long idx = k < 0 ? t + k : k;
  if (frame_count_ == 0) throw Error(path_, "particles/all/position", "file holds no frames");
  if (idx < 0 || idx >= t)
    throw Error(path_, "particles/all/position",
                "frame " + std::to_string(k) + " out of range (file has " + std::to_string(t) + " frames)");
  const auto i = static_cast<hsize_t>(idx);
  Location all = root_.group(kParticles);
  Location le = root_.group(kLeesEdwards);
  Frame f;
  auto steps = all.group("position").read_int("step");
  auto times = all.group("position").read_double("time");
  f.step = steps.at(i);
  f.time = times.at(i);
  f.position = all.read_rows_double("position/value", i, 1);
  if (!has_velocity()) throw Error(path_, all.child_path("velocity/value"), "expected shape [T, N, 2]");
  f.velocity = all.read_rows_double("velocity/value", i, 1);
  f.angular_velocity = all.read_rows_double("angular_velocity/value", i, 1);
  f.lees_edwards_offset = le.read_rows_double("offset/value", i, 1).at(0);
  f.strain = le.read_rows_double("strain/value", i, 1).at(0);
  f.shear_rate = le.read_rows_double("shear_rate/value", i, 1).at(0);
  // Values no run writes: a damaged file, not a state to continue from.
  const std::string at = " at frame " + std::to_string(idx);
  for (double x : f.position)
    if (!std::isfinite(x)) throw Error(path_, all.child_path("position/value"), "not a finite number" + at);
  for (double v : f.velocity)
    if (!std::isfinite(v)) throw Error(path_, all.child_path("velocity/value"), "not a finite number" + at);
  for (double w : f.angular_velocity)
    if (!std::isfinite(w)) throw Error(path_, all.child_path("angular_velocity/value"), "not a finite number" + at);
  if (!std::isfinite(f.lees_edwards_offset))
    throw Error(path_, le.child_path("offset/value"), "not a finite number" + at);
  if (!std::isfinite(f.strain)) throw Error(path_, le.child_path("strain/value"), "not a finite number" + at);
  if (!std::isfinite(f.shear_rate)) throw Error(path_, le.child_path("shear_rate/value"), "not a finite number" + at);
  return f;
}

std::string Reader::config_toml() const { return root_.group("parameters").read_string("config"); }

std::map<std::string, std::string> Reader::provenance() const { return string_attrs("parameters/provenance"); }

std::optional<double> Reader::run_number_if(const std::string& key) const {
  if (!root_.exists("parameters/run")) return std::nullopt;
  Location run = root_.group("parameters/run");
  if (!run.has_attr(key) || run.attr_is_string(key)) return std::nullopt;
  return run.attr_double(key);
}

double Reader::run_number(const std::string& key) const {
  return root_.group("parameters/run").attr_double(key);
}

std::string Reader::run_string(const std::string& key) const {
  return root_.group("parameters/run").attr_string(key);
}

std::vector<std::string> Reader::series_names() const {
  if (!root_.exists("observables")) return {};
  Location obs = root_.group("observables");
  if (!obs.has_attr("series_order")) return obs.children();
  std::vector<std::string> names;
  std::string order = obs.attr_string("series_order");
  std::size_t start = 0;
  while (start < order.size()) {
    std::size_t end = order.find(',', start);
    if (end == std::string::npos) end = order.size();
    names.push_back(order.substr(start, end - start));
    start = end + 1;
  }
  for (const auto& name : names)
    if (name.empty() || !obs.exists(name + "/value"))
      throw Error(path_, "/observables@series_order", "names series \"" + name + "\" that the file does not hold");
  return names;
}

bool Reader::has_series(const std::string& name) const { return root_.exists("observables/" + name + "/value"); }

Series Reader::series(const std::string& name) const {
  if (!has_series(name)) throw Error(path_, "/observables/" + name, "series not found");
  Location g = root_.group("observables/" + name);
  Series s;
  s.step = g.read_int("step");
  s.time = g.read_double("time");
  s.value = g.read_double("value");
  if (s.step.size() != s.value.size() || s.time.size() != s.value.size())
    throw Error(path_, g.path(), "step, time and value differ in length");
  return s;
}

bool Reader::has_table(const std::string& name) const { return root_.exists(name); }

Table Reader::table(const std::string& name) const {
  Location g = root_.group(name);
  Table t;
  std::size_t len = 0;
  bool first = true;
  for (const auto& col : g.children()) {
    std::vector<hsize_t> shape;
    auto v = g.read_double(col, &shape);
    if (shape.size() != 1) throw Error(path_, g.child_path(col), "expected a column of shape [M]");
    if (!first && v.size() != len) throw Error(path_, g.child_path(col), "column length differs");
    len = v.size();
    first = false;
    t.columns[col] = std::move(v);
  }
  return t;
}

std::map<std::string, double> Reader::attrs(const std::string& group) const {
  std::map<std::string, double> out;
  if (!root_.exists(group)) return out;
  Location g = root_.group(group);
  for (const auto& a : g.attr_names())
    if (!g.attr_is_string(a)) out[a] = g.attr_double(a);
  return out;
}

std::map<std::string, std::string> Reader::string_attrs(const std::string& group) const {
  std::map<std::string, std::string> out;
  if (!root_.exists(group)) return out;
  Location g = root_.group(group);
  for (const auto& a : g.attr_names())
    if (g.attr_is_string(a)) out[a] = g.attr_string(a);
  return out;
}

bool Reader::has_checkpoint() const { return root_.exists("checkpoint"); }

Checkpoint Reader::checkpoint() const {
  Location c = root_.group("checkpoint");
  Checkpoint out;
  // The simulator's restart state; another version's may mean something else.
  if (c.attr_is_string("format") && c.attr_string("format") != kCheckpointFormat &&
      c.attr_string("format") != kCheckpointFormat1)
    throw Error(path_, "/checkpoint@format",
                "\"" + c.attr_string("format") + "\" is written by another version (this one reads " +
                    kCheckpointFormat + " and " + kCheckpointFormat1 + ")");
  for (const auto& name : c.children()) {
    hid_t d = H5Dopen2(c.id(), name.c_str(), H5P_DEFAULT);
    h5::Handle dh(d, H5Dclose);
    if (d < 0) throw Error(path_, c.child_path(name), "not a dataset");
    h5::Handle t(H5Dget_type(d), H5Tclose);
    if (H5Tget_class(t.get()) == H5T_INTEGER)
      out.integer[name] = c.read_int(name);
    else
      out.real[name] = c.read_double(name);
  }
  for (const auto& a : c.attr_names()) {
    if (c.attr_is_string(a))
      out.text[a] = c.attr_string(a);
    else
      out.scalar[a] = c.attr_double(a);
  }
  return out;
}

}  // namespace granular::h5md
