// The frames of a snapshot file with what picks one for a figure: step, strain, shear rate
// and, for a hysteresis sweep, the branch (`granular render FILE --list`).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "h5md.hpp"

namespace granular::render {

struct FrameInfo {
  long index = 0;
  std::int64_t step = 0;
  double strain = 0, shear_rate = 0;
  std::string branch;  // "decreasing" / "increasing" for a sweep frame, else ""
};

std::vector<FrameInfo> list_frames(const h5md::Reader& reader);

// The `sweep` table's branch of frame k, or "" (no sweep table, or k is not a sweep frame).
std::string sweep_branch(const h5md::Reader& reader, long k);

}  // namespace granular::render
