// Runs the real `granular` binary as a child process, the way a cluster job does, so that the
// reliability tests can kill it at any moment (SIGKILL, SIGTERM) or starve it of disk space
// (RLIMIT_FSIZE) and then look at what it left on disk.
#pragma once
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granular::reliability {

struct ChildOptions {
  std::string cwd;                         // working directory of the child ("" = ours)
  std::string log;                         // stdout + stderr go here ("" = /dev/null)
  std::optional<long long> file_size_limit;  // RLIMIT_FSIZE in bytes (like `ulimit -f`)
  bool own_process_group = true;           // so a kill can take the whole job (sweep + runs)
  std::optional<unsigned> run_as_uid;      // drop root to this user (read-only paths bind root too)
  std::map<std::string, std::string> env;  // set in the child before exec (e.g. the hold shim's)
};

struct ChildResult {
  bool exited = false;  // true: normal exit with `status`; false: killed by `signal`
  int status = -1;
  int signal = 0;
  std::string describe() const;
};

class Child {
 public:
  Child(const std::vector<std::string>& argv, const ChildOptions& options = {});
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();  // a child still running is SIGKILLed and reaped
  pid_t pid() const { return pid_; }
  // Non-blocking: the result once the child has ended.
  std::optional<ChildResult> poll();
  ChildResult wait();
  // Waits at most `timeout`; then SIGKILLs and reports the kill.
  ChildResult wait_for(std::chrono::milliseconds timeout);
  // Sends `sig` to the child (or its whole process group).
  void signal(int sig, bool whole_group = true);
  // After the child has ended: waits until every process of its group (e.g. the runs of a
  // sweep, orphaned when the sweep was killed) has ended too. False on timeout.
  bool wait_group(std::chrono::milliseconds timeout = std::chrono::seconds(30));

 private:
  pid_t pid_ = -1;
  bool own_group_ = true;
  std::optional<ChildResult> result_;
};

// Runs to completion (with a generous timeout) and returns the result.
ChildResult run_child(const std::vector<std::string>& argv, const ChildOptions& options = {},
                      std::chrono::milliseconds timeout = std::chrono::minutes(5));

std::string read_text(const std::string& path);

}  // namespace granular::reliability
