// DIR/sweep.json: the record of a sweep (docs/SWEEPS.md). One entry per run of the plan with
// its parameters, the overrides it runs with, its cost estimate, its state and every attempt
// at it (host, rank, pid, start/end time UTC, wall time, exit status, whether it resumed).
// Written only by the coordinating process, atomically (PATH.tmp + rename), at each change,
// so a reader never sees half a manifest and a kill loses at most the last event.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "farm/cost.hpp"
#include "farm/plan.hpp"

namespace granular::farm {

// pending: not started; running: an attempt is under way (or its process was lost);
// done: the file holds the completed run; failed: the last attempt ended with an error or a
// signal; interrupted: stopped by SIGINT/SIGTERM after a checkpoint (exit status 3).
enum class RunState { pending, running, done, failed, interrupted };
std::string to_string(RunState s);
RunState run_state_from(const std::string& s);

struct Attempt {
  std::string host;
  int rank = 0;  // MPI rank of the worker (0 for the local pool)
  long pid = 0;  // process that ran it
  double start = 0, end = 0;  // seconds since the epoch, UTC
  int exit_status = -1;       // 128 + signal when killed
  int signal = 0;
  bool resumed = false;       // the file held a checkpoint of this run when it started
};

// The manifest of `plan` in `dir`: entries of a previous manifest (same run name and the
// same overrides) keep their state and attempts; runs whose file is complete are done.
nlohmann::json make_manifest(const Plan& plan, const std::vector<RunCost>& costs, const nlohmann::json& previous);
nlohmann::json read_manifest(const std::string& dir);  // null if DIR/sweep.json does not exist
void write_manifest(const std::string& dir, const nlohmann::json& m);
std::string manifest_path(const std::string& dir);

nlohmann::json to_json(const Attempt& a);
Attempt attempt_from(const nlohmann::json& j);
std::string utc_text(double epoch_seconds);  // 2026-12-13T21:30:05.123Z
double now_epoch();

// A finished run of a sweep directory, for the analysis (`granular fit DIR`, `paper DIR`).
struct SweepRun {
  std::string name, file;  // file: path of the H5MD file
  std::vector<std::pair<std::string, std::string>> params;
  std::int64_t sample = 0;
  RunState state = RunState::pending;
};
std::vector<SweepRun> sweep_runs(const std::string& dir);

}  // namespace granular::farm
