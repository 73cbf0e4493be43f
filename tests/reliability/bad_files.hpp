// A catalogue of damaged output files made from one good file: truncated, bytes corrupted,
// foreign (not HDF5, HDF5 but not ours), H5MD with each dataset or group missing, each
// dataset with a wrong shape or type, attributes of the wrong kind, and files of another
// format version. Each variant says which object it damaged, so a test can demand that the
// error names it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace granular::reliability {

struct BadFile {
  std::string kind;    // truncated, corrupted, foreign, missing, shape, type, attribute, version
  std::string path;    // where the variant was written
  std::string object;  // the damaged object ("" for whole-file damage)
  std::string detail;  // what was done, for messages
};

// Writes the variants of `good` into `dir`; `seed` drives the corrupted bytes.
std::vector<BadFile> make_bad_files(const std::string& good, const std::string& dir, std::uint64_t seed);

}  // namespace granular::reliability
