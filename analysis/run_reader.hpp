// Reads one run file (docs/FORMAT.md) into data points, knowing only the file format:
// parameters/run for (mu, phi, N, protocol, branch), `summary` for window means, the `sweep`
// table for hysteresis sweeps, and the observables as a fallback when no summary exists.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/data_points.hpp"

namespace granular::analysis {

struct ReadOptions {
  // Warm-up discarded when a file has no summary and no protocol.warmup_strain: this fraction
  // of the series rows.
  double default_warmup_fraction = 0.2;
  std::size_t min_blocks = 8;  // block-averaging floor (block_average.hpp)
  // Recompute every window mean here from the observables (block_average.hpp) instead of
  // taking the simulator's `summary` / `sweep` values: SL, SC, QS after the warm-up, each
  // sweep row over its window [strain_begin, strain_end].
  bool from_series = false;
};

struct RunData {
  std::string path, protocol;
  double mu = 0, phi = 0, N = 0;
  std::vector<StatePoint> points;  // SL, SC: one; sweep: one per (branch, rate)
  std::optional<QsSample> qs;      // quasistatic files
};

// Throws std::runtime_error naming the file when it lacks what its protocol needs.
RunData read_run(const std::string& path, const ReadOptions& options = {});

}  // namespace granular::analysis
