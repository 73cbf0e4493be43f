// Ensembles of independent samples ([system] samples = K): sample k starts from its own
// random state with seed = system.seed + k (splitmix64 streams of neighbouring seeds are
// independent) and runs the configured protocol into its own file, so every sample is a
// complete, separately resumable run that the analysis reads like any other. The jammed
// fraction of a phi is the share of its sample files whose final window-averaged S
// (summary@S_mean of a QS run) exceeds S_th.
#pragma once
#include <cstdint>
#include <string>

#include "sim/config/config.hpp"
#include "sim/protocol/run_driver.hpp"

namespace granular {

// File of sample k: "<stem>.sample<k>.h5" next to the base path (k zero-padded to 4 digits),
// e.g. run.h5 -> run.sample0003.h5.
std::string sample_path(const std::string& base, std::int64_t k);

// The config of sample k: system.seed + k and system.sample = k, everything else as given.
RunConfig sample_config(const RunConfig& base, std::int64_t k);

// Runs samples [first, last) one after the other (a finished sample file is skipped, a
// killed one resumed). Returns the first non-zero exit status, or 0.
int run_ensemble(const RunConfig& base, const RunOptions& options, std::int64_t first, std::int64_t last);

}  // namespace granular
