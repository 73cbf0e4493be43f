// The test side of hold_shim.c: arms a child so that it holds at its n-th commit, waits for
// the hold, and releases it. A run a test must catch in flight is held there by the test,
// whatever the simulator's speed or the machine's load (docs/RELIABILITY.md).
#pragma once
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace granular::reliability {

class Hold {
 public:
  // `dir` is emptied: counters and markers of one start each.
  explicit Hold(std::filesystem::path dir);
  // Sets the shim's environment in `o`. at = 0: count only. event: "commit" or "precommit".
  void arm(ChildOptions& o, long at, const std::string& event = "commit", bool each = false,
           const std::string& match = ".h5") const;
  // Commits counted so far over all processes (the shared counter of `event`).
  long count(const std::string& event = "commit") const;
  std::vector<pid_t> held() const;
  bool signalled(pid_t pid) const;
  void release() const;
  // Waits until `processes` processes hold, or `child` has ended (then false). A hold is a
  // state the child stays in, so the wait is no race; `timeout` only guards against a hang.
  bool wait_held(Child& child, std::size_t processes = 1,
                 std::chrono::milliseconds timeout = std::chrono::minutes(3)) const;
  // Waits until the held `pid` has handled a signal (its stop handler ran).
  bool wait_signalled(pid_t pid, std::chrono::milliseconds timeout = std::chrono::minutes(1)) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// Waits until every child of this process (a sweep's runs re-parented to us, the subreaper)
// has ended and is reaped. False on timeout.
bool wait_all_children(std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace granular::reliability
