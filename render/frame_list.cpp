#include "frame_list.hpp"

#include <cmath>

namespace granular::render {

std::string sweep_branch(const h5md::Reader& r, long k) {
  if (!r.has_table("sweep")) return "";
  const auto t = r.table("sweep");
  auto f = t.columns.find("frame");
  auto b = t.columns.find("branch");
  if (f == t.columns.end() || b == t.columns.end()) return "";
  for (std::size_t i = 0; i < f->second.size(); ++i)
    if (std::llround(f->second[i]) == k) return std::llround(b->second[i]) == 0 ? "decreasing" : "increasing";
  return "";
}

std::vector<FrameInfo> list_frames(const h5md::Reader& r) {
  // Only the per-frame scalars are read, not the particle rows.
  const auto steps = r.root().group("particles/all/position").read_int("step");
  const auto le = r.root().group("particles/all/lees_edwards");
  const auto strain = le.read_double("strain/value"), rate = le.read_double("shear_rate/value");
  std::vector<FrameInfo> out;
  for (std::size_t k = 0; k < r.frame_count(); ++k)
    out.push_back({long(k), steps.at(k), strain.at(k), rate.at(k), sweep_branch(r, long(k))});
  return out;
}

}  // namespace granular::render
