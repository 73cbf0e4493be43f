// The kill harness: starts a command, SIGKILLs its whole process group at a seeded random
// moment, checks what is on disk, starts it again (it resumes), and so on; when a chain of
// restarts reaches the end, the result must equal the uninterrupted run bit for bit.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace granular::reliability {

// The seed of the kill moments: GRANULAR_KILL_SEED if set (to replay a CI failure), else
// `fallback`. Printed by the tests.
std::uint64_t kill_seed(std::uint64_t fallback);

struct KillPlan {
  std::vector<std::string> argv;      // the command (run or sweep), resumable by re-running
  ChildOptions options;
  std::chrono::milliseconds span;     // kill moments are uniform in [0, span)
  int kills = 20;                     // kill points to reach
  // Every other kill hits only the parent process (a sweep's runs then get SIGTERM from
  // the kernel and checkpoint); the others take the whole process group, like a job kill.
  bool alternate_parent_only = false;
  std::uint64_t seed = 1;
  std::chrono::milliseconds timeout = std::chrono::minutes(2);  // per start
};

struct KillEvent {
  std::chrono::milliseconds at;
  bool killed;  // false: the command finished before the moment came
  ChildResult result;
};

// Runs the command repeatedly. After every kill it calls `after_kill(k)`; when the command
// finishes by itself it calls `after_finish()`, which starts a new chain (e.g. removes the
// output). Returns every start's outcome.
std::vector<KillEvent> run_kill_chain(const KillPlan& plan, const std::function<void(int)>& after_kill,
                                      const std::function<void()>& after_finish);

}  // namespace granular::reliability
