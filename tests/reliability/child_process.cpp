#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace granular::reliability {

std::string ChildResult::describe() const {
  if (exited) return "exit status " + std::to_string(status);
  return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) + ")";
}

Child::Child(const std::vector<std::string>& argv, const ChildOptions& o) : own_group_(o.own_process_group) {
  // Orphaned grandchildren (a sweep's runs) are re-parented to us, so we can reap them and
  // know when the whole job is gone.
  static const bool subreaper = ::prctl(PR_SET_CHILD_SUBREAPER, 1) == 0;
  (void)subreaper;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child's environment, built before fork (after it only async-signal-safe calls).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (!o.env.count(kv.substr(0, kv.find('=')))) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : o.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& kv : env_strings) envp.push_back(kv.data());
  envp.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    if (o.own_process_group) ::setpgid(0, 0);
    if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) ::_exit(126);
    const int fd = o.log.empty() ? ::open("/dev/null", O_WRONLY)
                                 : ::open(o.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    if (o.file_size_limit) {
      // With `ulimit -f` the kernel sends SIGXFSZ on the first write past the limit; ignored,
      // write() fails with EFBIG instead, which is the path whose message we check.
      ::signal(SIGXFSZ, SIG_IGN);
      rlimit lim{static_cast<rlim_t>(*o.file_size_limit), static_cast<rlim_t>(*o.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    if (o.run_as_uid) {
      if (::setgid(*o.run_as_uid) != 0 || ::setuid(*o.run_as_uid) != 0) ::_exit(125);
    }
    ::execve(args[0], args.data(), envp.data());
    ::_exit(127);
  }
  if (o.own_process_group) ::setpgid(pid_, pid_);  // both sides, so there is no race
}

Child::~Child() {
  if (pid_ > 0 && !result_) {
    signal(SIGKILL);
    wait();
  }
}

namespace {
ChildResult decode(int wstatus) {
  ChildResult r;
  if (WIFEXITED(wstatus)) {
    r.exited = true;
    r.status = WEXITSTATUS(wstatus);
  } else if (WIFSIGNALED(wstatus)) {
    r.signal = WTERMSIG(wstatus);
  }
  return r;
}
}  // namespace

std::optional<ChildResult> Child::poll() {
  if (result_) return result_;
  int ws = 0;
  const pid_t r = ::waitpid(pid_, &ws, WNOHANG);
  if (r == pid_) result_ = decode(ws);
  return result_;
}

ChildResult Child::wait() {
  if (result_) return *result_;
  int ws = 0;
  while (::waitpid(pid_, &ws, 0) < 0 && errno == EINTR) {
  }
  result_ = decode(ws);
  return *result_;
}

ChildResult Child::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (auto r = poll()) return *r;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  signal(SIGKILL);
  return wait();
}

void Child::signal(int sig, bool whole_group) {
  if (result_ || pid_ <= 0) return;
  if (whole_group && own_group_)
    ::kill(-pid_, sig);
  else
    ::kill(pid_, sig);
}

bool Child::wait_group(std::chrono::milliseconds timeout) {
  wait();
  if (!own_group_) return true;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int ws = 0;
    while (::waitpid(-pid_, &ws, WNOHANG) > 0) {
    }
    if (::kill(-pid_, 0) != 0 && errno == ESRCH) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

ChildResult run_child(const std::vector<std::string>& argv, const ChildOptions& options,
                      std::chrono::milliseconds timeout) {
  Child c(argv, options);
  return c.wait_for(timeout);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace granular::reliability
