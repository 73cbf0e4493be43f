// A run set: the H5MD files named on the command line, directories searched recursively for
// *.h5, read into one pool of data points.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "analysis/data_points.hpp"
#include "analysis/run_reader.hpp"

namespace granular::analysis {

struct RunSet {
  std::vector<std::string> files;       // every file read, sorted
  std::vector<StatePoint> points;       // SL, SC and sweep steady states
  std::vector<QsSample> qs;             // quasi-static samples
  // (path, why) for each unreadable file and each directory without run files; `why` names the path.
  std::vector<std::pair<std::string, std::string>> skipped;
};

// Files named directly must exist; directories contribute their *.h5 files (recursively).
// Throws std::runtime_error for a path that does not exist.
std::vector<std::string> find_run_files(const std::vector<std::string>& paths);

RunSet read_run_set(const std::vector<std::string>& paths, const ReadOptions& options = {});

}  // namespace granular::analysis
