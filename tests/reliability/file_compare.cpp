#include "file_compare.hpp"

#include <hdf5.h>

#include <cstring>
#include <map>

#include "h5.hpp"

namespace granular::reliability {
namespace {
using h5::Handle;

struct Object {
  H5O_type_t type;
};

herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* data) {
  auto& out = *static_cast<std::map<std::string, Object>*>(data);
  const std::string path = std::string(name) == "." ? "/" : "/" + std::string(name);
  out[path] = Object{info->type};
  return 0;
}

std::map<std::string, Object> objects(hid_t file) {
  std::map<std::string, Object> out;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, collect, &out, H5O_INFO_BASIC);
  return out;
}

bool ignored(const IgnoreList& ignore, const std::string& path) {
  for (const auto& i : ignore) {
    if (path == i) return true;
    if (i.find('@') == std::string::npos && path.rfind(i + "/", 0) == 0) return true;
    if (i.find('@') == std::string::npos && path.rfind(i + "@", 0) == 0) return true;
  }
  return false;
}

// Reads the whole content (dataset or attribute) as comparable bytes: variable-length
// strings become their characters, everything else its native in-memory representation.
struct Content {
  std::vector<hsize_t> shape;
  std::string type;  // class and size, e.g. "float8"
  std::vector<std::string> strings;
  std::vector<unsigned char> bytes;
};

std::string describe_type(hid_t t) {
  const H5T_class_t c = H5Tget_class(t);
  std::string name = c == H5T_INTEGER ? "int" : c == H5T_FLOAT ? "float" : c == H5T_STRING ? "string" : "class" + std::to_string(c);
  if (c == H5T_STRING && H5Tis_variable_str(t) > 0) return name + "(variable)";
  return name + std::to_string(H5Tget_size(t));
}

Content read_content(hid_t obj, bool attribute) {
  Content out;
  Handle ft(attribute ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  Handle sp(attribute ? H5Aget_space(obj) : H5Dget_space(obj), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(sp.get());
  out.shape.resize(static_cast<std::size_t>(std::max(nd, 0)));
  if (nd > 0) H5Sget_simple_extent_dims(sp.get(), out.shape.data(), nullptr);
  const auto npoints = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp.get()));
  out.type = describe_type(ft.get());
  if (H5Tget_class(ft.get()) == H5T_STRING && H5Tis_variable_str(ft.get()) > 0) {
    Handle mt(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mt.get(), H5T_VARIABLE);
    H5Tset_cset(mt.get(), H5Tget_cset(ft.get()));
    std::vector<char*> p(npoints, nullptr);
    if (npoints > 0) {
      if (attribute)
        H5Aread(obj, mt.get(), p.data());
      else
        H5Dread(obj, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
    }
    for (char* s : p) out.strings.emplace_back(s ? s : "");
    if (npoints > 0) H5Dvlen_reclaim(mt.get(), sp.get(), H5P_DEFAULT, p.data());
    return out;
  }
  Handle mt(H5Tget_native_type(ft.get(), H5T_DIR_DEFAULT), H5Tclose);
  out.bytes.assign(npoints * H5Tget_size(mt.get()), 0);
  if (npoints > 0) {
    if (attribute)
      H5Aread(obj, mt.get(), out.bytes.data());
    else
      H5Dread(obj, mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.bytes.data());
  }
  return out;
}

void compare_content(const std::string& where, const Content& a, const Content& b, std::vector<std::string>& diffs) {
  if (a.type != b.type) {
    diffs.push_back(where + ": type " + a.type + " vs " + b.type);
    return;
  }
  if (a.shape != b.shape) {
    diffs.push_back(where + ": shapes differ");
    return;
  }
  if (a.strings != b.strings) diffs.push_back(where + ": strings differ");
  if (a.bytes != b.bytes) {
    std::size_t k = 0;
    while (k < a.bytes.size() && a.bytes[k] == b.bytes[k]) ++k;
    diffs.push_back(where + ": bytes differ from byte " + std::to_string(k));
  }
}

std::vector<std::string> attribute_names(hid_t obj) {
  std::vector<std::string> names;
  H5O_info_t info;
  H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS);
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    char buf[1024] = {};
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, buf, sizeof buf, H5P_DEFAULT);
    names.emplace_back(buf);
  }
  return names;
}

void compare_attributes(const std::string& path, hid_t a, hid_t b, const IgnoreList& ignore,
                        std::vector<std::string>& diffs) {
  auto na = attribute_names(a), nb = attribute_names(b);
  std::set<std::string> all(na.begin(), na.end());
  all.insert(nb.begin(), nb.end());
  for (const auto& name : all) {
    const std::string where = path + "@" + name;
    if (ignored(ignore, where)) continue;
    const bool in_a = H5Aexists(a, name.c_str()) > 0, in_b = H5Aexists(b, name.c_str()) > 0;
    if (in_a != in_b) {
      diffs.push_back(where + ": only in " + (in_a ? "the first" : "the second") + " file");
      continue;
    }
    Handle aa(H5Aopen(a, name.c_str(), H5P_DEFAULT), H5Aclose), ab(H5Aopen(b, name.c_str(), H5P_DEFAULT), H5Aclose);
    compare_content(where, read_content(aa.get(), true), read_content(ab.get(), true), diffs);
  }
}

}  // namespace

std::vector<std::string> compare_files(const std::string& a, const std::string& b, const IgnoreList& ignore) {
  std::vector<std::string> diffs;
  h5::Location fa = h5::open_file(a, h5::Mode::read), fb = h5::open_file(b, h5::Mode::read);
  auto oa = objects(fa.id()), ob = objects(fb.id());
  std::set<std::string> all;
  for (const auto& [k, v] : oa) all.insert(k);
  for (const auto& [k, v] : ob) all.insert(k);
  for (const auto& path : all) {
    if (ignored(ignore, path)) continue;
    if (!oa.count(path) || !ob.count(path)) {
      diffs.push_back(path + ": only in " + std::string(oa.count(path) ? "the first" : "the second") + " file");
      continue;
    }
    if (oa[path].type != ob[path].type) {
      diffs.push_back(path + ": object kinds differ");
      continue;
    }
    Handle ha(H5Oopen(fa.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
    Handle hb(H5Oopen(fb.id(), path.c_str(), H5P_DEFAULT), H5Oclose);
    compare_attributes(path, ha.get(), hb.get(), ignore, diffs);
    if (oa[path].type == H5O_TYPE_DATASET)
      compare_content(path, read_content(ha.get(), false), read_content(hb.get(), false), diffs);
  }
  return diffs;
}

const IgnoreList& timing_attributes() {
  static const IgnoreList list = {"/parameters/provenance@created_utc", "/summary@particle_steps_per_second"};
  return list;
}

const IgnoreList& call_attributes() {
  static const IgnoreList list = [] {
    IgnoreList l = timing_attributes();
    l.insert("/parameters/provenance@command_line");
    return l;
  }();
  return list;
}

}  // namespace granular::reliability
