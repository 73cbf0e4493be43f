// A plan: the grid of runs of a parameter study over one base config (docs/SWEEPS.md).
//
//   base = "run.toml"                  # the base config, relative to the plan file
//   samples = 2                        # runs per grid point: system.sample = k, seed = seed + k
//   [grid]                             # product over the values, keys in alphabetical order
//   "contact.mu" = [0.0, 2.0]
//   "system.phi" = {start = 0.80, stop = 0.84, step = 0.02}          # arithmetic, stop included
//   "protocol.shear_rate" = {start = 1e-3, stop = 1e-5, factor = 0.1} # geometric
//   [set]                              # optional: overrides shared by every run
//   "output.series_interval" = 50
//   [cost]                             # optional: inputs of the cost estimate (cost.hpp)
//
// Every run of the plan is validated through parse_config before anything runs.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/config/config.hpp"

namespace granular::farm {

// A plan that cannot be run; the message names the plan file and the offending key.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CostInputs {
  double particle_steps_per_second = 0;  // per core; 0 = measure (cost.hpp)
  double quasistatic_relax_steps = 200;  // assumed MD steps of relaxation per QS strain step
};

struct PlanRun {
  std::size_t index = 0;                                    // position in the expansion
  std::string name;                                         // file stem, from the parameters
  std::vector<std::pair<std::string, std::string>> params;  // grid point: dotted key, TOML value
  std::int64_t sample = 0;
  std::vector<std::string> overrides;                       // every --set of this run, in order
  RunConfig config;                                         // base + overrides, validated
  std::string file() const { return name + ".h5"; }
};

struct Plan {
  std::string path;       // the plan file (empty when parsed from text)
  std::string base;       // absolute path of the base config
  std::int64_t samples = 1;
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;  // key, TOML values
  std::vector<std::string> set;                                        // shared overrides
  CostInputs cost;
  std::vector<PlanRun> runs;
};

// Reads, expands and validates a plan; relative paths are taken from the plan's folder.
Plan load_plan(const std::string& path);
// The same from TOML text; base_dir resolves a relative `base`.
Plan parse_plan(const std::string& toml_text, const std::string& source, const std::string& base_dir);

// The values of a range table {start, stop, step} or {start, stop, factor} as TOML literals
// (integers for integer keys). Throws PlanError for an empty or endless range.
std::vector<std::string> range_values(double start, double stop, double step, bool geometric, bool integer,
                                      const std::string& where);

}  // namespace granular::farm
