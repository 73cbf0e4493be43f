#include "bad_files.hpp"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "h5.hpp"

namespace granular::reliability {
namespace fs = std::filesystem;
using h5::Handle;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

struct Entry {
  std::string path;
  H5O_type_t type;
};

herr_t visit(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (std::string(name) != ".") static_cast<std::vector<Entry>*>(data)->push_back({"/" + std::string(name), info->type});
  return 0;
}

std::vector<Entry> entries(const std::string& file) {
  h5::Location f = h5::open_file(file, h5::Mode::read);
  std::vector<Entry> out;
  H5Ovisit2(f.id(), H5_INDEX_NAME, H5_ITER_INC, visit, &out, H5O_INFO_BASIC);
  return out;
}

// Copies `good` to `path` and applies `edit` to the open copy.
template <class Edit>
void edited(const std::string& good, const std::string& path, Edit edit) {
  fs::copy_file(good, path, fs::copy_options::overwrite_existing);
  h5::Location f = h5::open_file(path, h5::Mode::read_write);
  edit(f);
}

std::vector<hsize_t> dims_of(hid_t d) {
  Handle sp(H5Dget_space(d), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(sp.get());
  std::vector<hsize_t> s(static_cast<std::size_t>(std::max(nd, 0)));
  if (nd > 0) H5Sget_simple_extent_dims(sp.get(), s.data(), nullptr);
  return s;
}

// Replaces dataset `name` by a double dataset of `shape` (values 0.5, 1.5, ...).
void replace_numeric(const h5::Location& f, const std::string& name, const std::vector<hsize_t>& shape) {
  H5Ldelete(f.id(), name.c_str(), H5P_DEFAULT);
  hsize_t n = 1;
  for (auto s : shape) n *= s;
  std::vector<double> v(n);
  for (hsize_t k = 0; k < n; ++k) v[k] = 0.5 + double(k);
  f.write(name, v, shape);
}

}  // namespace

std::vector<BadFile> make_bad_files(const std::string& good, const std::string& dir, std::uint64_t seed) {
  std::vector<BadFile> out;
  int serial = 0;
  auto next = [&](const std::string& kind) { return (fs::path(dir) / (kind + "_" + std::to_string(serial++) + ".h5")).string(); };
  const std::string bytes = slurp(good);

  // Truncated: a copy interrupted at many lengths (a full disk, a dead transfer).
  for (double f : {0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 0.99}) {
    const auto len = static_cast<std::size_t>(f * double(bytes.size()));
    const std::string p = next("truncated");
    spit(p, bytes.substr(0, len));
    out.push_back({"truncated", p, "", "first " + std::to_string(len) + " of " + std::to_string(bytes.size()) + " bytes"});
  }
  {
    const std::string p = next("truncated");
    spit(p, bytes.substr(0, bytes.size() - 1));
    out.push_back({"truncated", p, "", "last byte missing"});
  }

  // Corrupted: runs of random bytes at seeded random offsets (bad sectors, bit rot).
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> where(0, bytes.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), run(1, 16);
  for (int k = 0; k < 40; ++k) {
    std::string b = bytes;
    const std::size_t at = where(rng);
    const int len = run(rng);
    for (int i = 0; i < len && at + std::size_t(i) < b.size(); ++i) b[at + std::size_t(i)] = static_cast<char>(byte(rng));
    const std::string p = next("corrupted");
    spit(p, b);
    out.push_back({"corrupted", p, "", std::to_string(len) + " random bytes at offset " + std::to_string(at)});
  }
  // The superblock itself.
  for (std::size_t at : {0ul, 8ul, 24ul, 40ul}) {
    std::string b = bytes;
    for (std::size_t i = at; i < at + 8 && i < b.size(); ++i) b[i] = static_cast<char>(0xff);
    const std::string p = next("corrupted");
    spit(p, b);
    out.push_back({"corrupted", p, "", "superblock bytes " + std::to_string(at) + ".." + std::to_string(at + 7)});
  }

  // Foreign: not HDF5 at all, or HDF5 of somebody else.
  {
    std::string p = next("foreign");
    spit(p, "");
    out.push_back({"foreign", p, "", "empty file"});
    p = next("foreign");
    spit(p, "[system]\nN = 1000\n");
    out.push_back({"foreign", p, "", "a TOML file"});
    p = next("foreign");
    spit(p, std::string("\x89HDF\r\n\x1a\n", 8) + std::string(64, '\0'));
    out.push_back({"foreign", p, "", "an HDF5 signature and nothing else"});
    p = next("foreign");
    { h5::Location f = h5::open_file(p, h5::Mode::create); }
    out.push_back({"foreign", p, "/h5md", "an empty HDF5 file"});
    p = next("foreign");
    {
      h5::Location f = h5::open_file(p, h5::Mode::create);
      f.write("data/values", std::vector<double>{1, 2, 3}, {3});
    }
    out.push_back({"foreign", p, "/h5md", "HDF5 with other content"});
    p = next("foreign");
    {  // H5MD of another program: the metadata but none of our particles group
      h5::Location f = h5::open_file(p, h5::Mode::create);
      f.require_group("h5md").attr("version", std::vector<int>{1, 1});
      f.write("particles/atoms/position/value", std::vector<double>(6, 0.0), {1, 3, 2});
    }
    out.push_back({"foreign", p, "/particles/all", "H5MD of another program"});
    p = (fs::path(dir) / "a_directory.h5").string();
    fs::create_directories(p);
    out.push_back({"foreign", p, "", "a directory"});
    out.push_back({"foreign", (fs::path(dir) / "does_not_exist.h5").string(), "", "a missing file"});
  }

  // Structure: every dataset and group missing in turn, every dataset with a wrong shape
  // or type.
  for (const auto& e : entries(good)) {
    std::string p = next("missing");
    edited(good, p, [&](const h5::Location& f) { H5Ldelete(f.id(), e.path.c_str(), H5P_DEFAULT); });
    out.push_back({"missing", p, e.path, "removed"});
    if (e.type != H5O_TYPE_DATASET) continue;
    std::vector<hsize_t> dims;
    bool is_string = false;
    {
      h5::Location f = h5::open_file(good, h5::Mode::read);
      Handle d(H5Dopen2(f.id(), e.path.c_str(), H5P_DEFAULT), H5Dclose);
      dims = dims_of(d.get());
      Handle t(H5Dget_type(d.get()), H5Tclose);
      is_string = H5Tget_class(t.get()) == H5T_STRING;
    }
    std::vector<std::pair<std::string, std::vector<hsize_t>>> shapes;
    if (!dims.empty() && dims[0] > 0) {
      auto s = dims;
      s[0] -= 1;
      shapes.push_back({"one row fewer", s});
      s = dims;
      s[0] += 1;
      shapes.push_back({"one row more", s});
    }
    if (dims.size() > 1) {
      hsize_t n = 1;
      for (auto d : dims) n *= d;
      shapes.push_back({"flattened", {n}});
      auto s = dims;
      s.back() += 1;
      shapes.push_back({"last axis longer", s});
    } else if (dims.size() == 1) {
      shapes.push_back({"an extra axis", {dims[0], 3}});
    }
    shapes.push_back({"a scalar", {}});
    if (is_string) shapes = {{"a number instead of a string", {}}};
    for (const auto& [what, shape] : shapes) {
      p = next("shape");
      edited(good, p, [&](const h5::Location& f) { replace_numeric(f, e.path.substr(1), shape); });
      out.push_back({"shape", p, e.path, what});
    }
    if (!is_string) {
      p = next("type");
      edited(good, p, [&](const h5::Location& f) {
        H5Ldelete(f.id(), e.path.c_str(), H5P_DEFAULT);
        f.write_string(e.path.substr(1), "not a number");
      });
      out.push_back({"type", p, e.path, "a string instead of numbers"});
    }
  }

  // Values no run can have: ids out of order, non-positive diameters, NaN and escaped positions.
  auto value_edit = [&](const std::string& object, const std::string& detail, auto edit) {
    const std::string p = next("value");
    edited(good, p, edit);
    out.push_back({"value", p, object, detail});
  };
  value_edit("/particles/all/id", "ids not in order", [](const h5::Location& f) {
    auto v = f.read_int("particles/all/id");
    std::swap(v.front(), v.back());
    f.write("particles/all/id", v, {v.size()});
  });
  value_edit("/particles/all/id", "a negative id", [](const h5::Location& f) {
    auto v = f.read_int("particles/all/id");
    v[1] = -5;
    f.write("particles/all/id", v, {v.size()});
  });
  value_edit("/particles/all/diameter", "a negative diameter", [](const h5::Location& f) {
    auto v = f.read_double("particles/all/diameter");
    v[0] = -1;
    f.write("particles/all/diameter", v, {v.size()});
  });
  value_edit("/particles/all/box/edges", "a NaN box edge", [](const h5::Location& f) {
    f.write("particles/all/box/edges", std::vector<double>{NAN, NAN}, {2});
  });
  for (const char* el : {"position", "velocity", "angular_velocity"}) {
    const std::string name = std::string("particles/all/") + el + "/value";
    value_edit("/" + name, "a NaN in the last frame", [&](const h5::Location& f) {
      std::vector<hsize_t> s;
      auto v = f.read_double(name, &s);
      v[v.size() - 1] = NAN;
      f.write(name, v, s);
    });
  }
  value_edit("/particles/all/position/value", "an infinite position", [](const h5::Location& f) {
    const std::string name = "particles/all/position/value";
    std::vector<hsize_t> s;
    auto v = f.read_double(name, &s);
    v[v.size() - 2] = INFINITY;
    f.write(name, v, s);
  });

  // Attributes of the wrong kind or missing.
  auto attr_edit = [&](const std::string& object, const std::string& detail, auto edit) {
    const std::string p = next("attribute");
    edited(good, p, edit);
    out.push_back({"attribute", p, object, detail});
  };
  attr_edit("/observables@series_order", "names a series that is not there", [](const h5::Location& f) {
    f.group("observables").attr("series_order", std::string("shear_stress,,no_such_series"));
  });
  attr_edit("/checkpoint@step", "a string", [](const h5::Location& f) {
    f.group("checkpoint").attr("step", std::string("many"));
  });
  attr_edit("/parameters/run@N", "a string", [](const h5::Location& f) { f.group("parameters/run").attr("N", std::string("x")); });
  attr_edit("/summary@completed", "a vector", [](const h5::Location& f) {
    f.require_group("summary").attr("completed", std::vector<int>{1, 1});
  });
  attr_edit("/h5md@version", "missing", [](const h5::Location& f) { H5Adelete(f.group("h5md").id(), "version"); });

  // Another format version.
  attr_edit("/h5md@version", "H5MD 2.0", [](const h5::Location& f) { f.group("h5md").attr("version", std::vector<int>{2, 0}); });
  out.back().kind = "version";
  attr_edit("/checkpoint@format", "checkpoint of a future version", [](const h5::Location& f) {
    f.group("checkpoint").attr("format", std::string("granular-checkpoint-99"));
  });
  out.back().kind = "version";
  return out;
}

}  // namespace granular::reliability
