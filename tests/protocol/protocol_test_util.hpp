// Runs a protocol from TOML text into a temporary file, as `granular run` would.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "h5md.hpp"
#include "sim/config/config.hpp"
#include "sim/protocol/protocols.hpp"
#include "sim/protocol/run_driver.hpp"

namespace granular::test {

inline std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

inline RunOptions quiet_options(const std::string& path, bool overwrite = true) {
  RunOptions o;
  o.output = path;
  o.threads = 1;
  o.quiet = true;
  o.overwrite = overwrite;
  return o;
}

// Runs the config to completion (or resumes `path` when overwrite is false); returns the
// exit status of the protocol.
inline int run_config(const RunConfig& config, const std::string& path, bool overwrite = true) {
  RunDriver d(config, quiet_options(path, overwrite));
  if (!d.prepare()) return 0;
  return run_protocol(d);
}

inline double summary(const std::string& path, const std::string& key) {
  h5md::Reader r(path);
  return r.attrs("summary").at(key);
}

}  // namespace granular::test
