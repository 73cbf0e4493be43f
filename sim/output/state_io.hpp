// Conversion between the simulator state and the file layer's plain structs: the file
// header, snapshots (id order, lab-frame velocities), the observables row, and the exact
// restart checkpoint (memory order, neighbour list and contact history included).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "h5md.hpp"
#include "sim/config/config.hpp"
#include "sim/core/simulation.hpp"
#include "sim/observe/observables.hpp"

namespace granular {

// Names and units of the observables series, in row order.
const std::vector<h5md::SeriesSpec>& series_specs();
std::vector<double> series_row(const Observables& o, const Simulation& sim);

h5md::FileHeader make_header(const RunConfig& config, const Simulation& sim,
                             const std::map<std::string, std::string>& provenance);
h5md::Frame make_frame(const Simulation& sim);

// protocol_state: the protocol's own progress (e.g. sweep rate index), stored as scalars.
h5md::Checkpoint make_checkpoint(const Simulation& sim, const std::map<std::string, double>& protocol_state);
// Rebuilds the exact simulator state of a checkpoint; fills protocol_state.
Simulation restore_checkpoint(const h5md::Checkpoint& c, const RunConfig& config, double box_length,
                              std::map<std::string, double>& protocol_state);

// A new simulation from the last frame of another file (system.initial = path): positions,
// velocities, Lees-Edwards offset, and contact history if the file has a checkpoint.
Simulation simulation_from_file(const std::string& path, const RunConfig& config);
// A new simulation from a random state with its overlaps relaxed (system.initial = "random").
Simulation simulation_from_seed(const RunConfig& config, std::int64_t* relax_iterations = nullptr);

SimulationParams simulation_params(const RunConfig& config, int threads);

}  // namespace granular
