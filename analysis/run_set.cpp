#include "analysis/run_set.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace granular::analysis {

namespace fs = std::filesystem;

std::vector<std::string> find_run_files(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file() && e.path().extension() == ".h5") files.push_back(e.path().string());
    } else if (fs::exists(p)) {
      files.push_back(p);
    } else {
      throw std::runtime_error(p + ": no such file or directory");
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

RunSet read_run_set(const std::vector<std::string>& paths, const ReadOptions& options) {
  RunSet set;
  // A directory without run files is named too: otherwise `fit DIR` on an empty or wrong
  // directory could only say that nothing was readable, not where it looked.
  for (const auto& p : paths)
    if (fs::is_directory(p) && find_run_files({p}).empty())
      set.skipped.emplace_back(p, p + ": a directory with no *.h5 run files");
  for (const auto& f : find_run_files(paths)) {
    try {
      RunData d = read_run(f, options);
      set.points.insert(set.points.end(), d.points.begin(), d.points.end());
      if (d.qs) set.qs.push_back(*d.qs);
      set.files.push_back(f);
    } catch (const std::exception& e) {
      // Every reason names its file, whatever threw it (h5::Error and file_error do; a
      // TOML parse error of the stored config or a standard-library error do not).
      std::string why = e.what();
      if (why.find(f) == std::string::npos) why = f + ": " + why;
      set.skipped.emplace_back(f, why);
    }
  }
  return set;
}

}  // namespace granular::analysis
