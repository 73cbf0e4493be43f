#include "sim/protocol/ensemble.hpp"

#include <filesystem>
#include <fmt/format.h>

#include "sim/protocol/protocols.hpp"

namespace granular {

std::string sample_path(const std::string& base, std::int64_t k) {
  const std::filesystem::path p(base);
  const std::string ext = p.has_extension() ? p.extension().string() : ".h5";
  const std::filesystem::path file = p.parent_path() / fmt::format("{}.sample{:04d}{}", p.stem().string(), k, ext);
  return file.string();
}

RunConfig sample_config(const RunConfig& base, std::int64_t k) {
  return parse_config(base.resolved_toml, fmt::format("ensemble sample {}", k),
                      {fmt::format("system.seed={}", base.system.seed + k), fmt::format("system.sample={}", k)});
}

int run_ensemble(const RunConfig& base, const RunOptions& options, std::int64_t first, std::int64_t last) {
  const std::string out = options.output.empty() ? base.output.file : options.output;
  for (std::int64_t k = first; k < last; ++k) {
    RunOptions o = options;
    o.output = sample_path(out, k);
    RunDriver driver(sample_config(base, k), o);
    if (!options.quiet) fmt::print(stderr, "granular: sample {} of {} (seed {}) -> {}\n", k + 1, base.system.samples,
                                   base.system.seed + k, o.output);
    if (!driver.prepare()) {
      if (!options.quiet) fmt::print("granular: {} already complete; skipped\n", o.output);
      continue;
    }
    const int rc = run_protocol(driver);
    if (rc != 0) return rc;
  }
  return 0;
}

}  // namespace granular
