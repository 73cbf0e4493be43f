// The kill harness: starts a command, SIGKILLs it at a seeded kill point, checks what is on
// disk, starts it again (it resumes), and so on; when a chain of restarts reaches the end,
// the result must equal the uninterrupted run bit for bit. A kill point is a count of
// commits (the hold shim stops the process there until the kill), so a failure replays from
// GRANULAR_KILL_SEED alone, on any machine at any load.
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace granular::reliability {

// The seed of the kill points: GRANULAR_KILL_SEED if set (to replay a CI failure), else
// `fallback`. Printed by the tests.
std::uint64_t kill_seed(std::uint64_t fallback);

// Runs `argv` to its end under a counting hold shim and returns its commits (over all its
// processes); the kill points are drawn from [0, that].
long count_commits(const std::vector<std::string>& argv, ChildOptions options, const std::filesystem::path& hold_dir);

struct KillPlan {
  std::vector<std::string> argv;      // the command (run or sweep), resumable by re-running
  ChildOptions options;
  long commits = 0;                   // commits of an uninterrupted run (count_commits)
  std::filesystem::path hold_dir;     // scratch folder of the hold shim
  int kills = 20;                     // kill points to reach
  // Every other kill hits only the parent process (a sweep's runs then get SIGTERM from
  // the kernel and checkpoint); the others take the whole process group and the held
  // process (a sweep's run, in a group of its own), like a job kill.
  bool alternate_parent_only = false;
  std::uint64_t seed = 1;
  std::chrono::milliseconds timeout = std::chrono::minutes(2);  // per start
};

struct KillEvent {
  long commit;         // killed at this commit of the start (0: at once, -1: the final run)
  bool before_rename;  // held with PATH.tmp complete, before it replaced PATH
  bool killed;         // false: the command finished before the commit came
  ChildResult result;
};

// Runs the command repeatedly. After every kill it calls `after_kill(k)`; when the command
// finishes by itself it calls `after_finish()`, which starts a new chain (e.g. removes the
// output). Returns every start's outcome.
std::vector<KillEvent> run_kill_chain(const KillPlan& plan, const std::function<void(int)>& after_kill,
                                      const std::function<void()>& after_finish);

}  // namespace granular::reliability
