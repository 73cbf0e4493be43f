// One run of a plan as a child process: `granular run BASE --set ... -o DIR/NAME.h5
// --threads T`, the same binary re-executed (/proc/self/exe). A process per run keeps the
// OpenMP runtime of each run to itself and confines a crash, an out-of-memory kill or a
// SIGKILL to that run: its worker (pool slot or MPI rank) reports it and goes on.
#pragma once
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "farm/plan.hpp"

namespace granular::farm {

// Path of the running executable (the worker binary of a sweep).
std::string self_executable();

// Arguments (after the executable) that run `run` into `output` with `threads` threads.
std::vector<std::string> run_arguments(const Plan& plan, const PlanRun& run, const std::string& output, int threads);

struct Outcome {
  int exit_status = 0;  // the child's status, or 128 + signal
  int signal = 0;       // the signal that killed it, 0 if it exited
};

class ChildRun {
 public:
  // Starts the child with stdout and stderr appended to `log`. The child gets SIGTERM if
  // this process dies (so it writes its checkpoint instead of running on orphaned).
  ChildRun(const std::string& exe, const std::vector<std::string>& args, const std::string& log, int threads);
  ChildRun(const ChildRun&) = delete;
  ChildRun& operator=(const ChildRun&) = delete;
  ~ChildRun();
  pid_t pid() const { return pid_; }
  // The outcome once the child has ended (non-blocking).
  std::optional<Outcome> poll();
  // Asks the child to stop at its next step (it checkpoints and exits with status 3).
  void request_stop();

 private:
  pid_t pid_ = -1;
  bool ended_ = false;
};

}  // namespace granular::farm
