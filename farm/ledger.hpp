// The coordinator's book of a sweep: which runs are still to do (longest first), which are
// running where, and how each attempt ended; every change is written to DIR/sweep.json.
// The output files are the truth: a run whose file holds the completed run with its config
// is done and never handed out again; one with a checkpoint is resumed by its next attempt.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "farm/cost.hpp"
#include "farm/manifest.hpp"
#include "farm/plan.hpp"
#include "farm/worker.hpp"

namespace granular::farm {

enum class FileState { absent, partial, complete };
// State of a run's output file. Throws if the file exists but holds another config.
FileState file_state(const std::string& path, const RunConfig& config);

class Ledger {
 public:
  // Checks every existing output file of the plan in `dir` (creating dir and dir/logs) and
  // records this invocation; nothing runs yet. Holds DIR/sweep.lock: a second sweep on the
  // same directory at the same time is refused (it would run the same runs into the same files).
  Ledger(const Plan& plan, std::string dir, const std::string& mode, int workers, int threads,
         const std::string& command_line);
  ~Ledger();
  Ledger(const Ledger&) = delete;
  Ledger& operator=(const Ledger&) = delete;

  const std::vector<std::size_t>& todo() const { return todo_; }  // longest first
  std::size_t done_count() const { return done_; }
  std::string output_path(std::size_t run) const;
  std::string log_path(std::size_t run) const;

  // An attempt at `run` began on (rank, host) in process pid; resumed: the worker found a
  // file (a checkpoint) of the run before starting it.
  void started(std::size_t run, int rank, const std::string& host, long pid, bool resumed);
  void finished(std::size_t run, const Outcome& outcome);
  // Closes the invocation; returns the sweep's exit status: 0 if every run is done,
  // kExitInterrupted if the rest was interrupted, 1 if a run failed.
  int close();

 private:
  void save();
  nlohmann::json& entry(std::size_t run) { return manifest_["runs"][run]; }
  const Plan& plan_;
  std::string dir_;
  nlohmann::json manifest_;
  std::vector<RunCost> costs_;
  std::vector<std::size_t> todo_;
  std::size_t done_ = 0, failed_ = 0, interrupted_ = 0;
  int lock_fd_ = -1;
};

}  // namespace granular::farm
