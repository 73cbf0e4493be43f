#include "farm/worker.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

extern char** environ;

namespace granular::farm {

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot resolve /proc/self/exe: " + ec.message());
  return p.string();
}

std::vector<std::string> run_arguments(const Plan& plan, const PlanRun& run, const std::string& output, int threads) {
  std::vector<std::string> a = {"run", plan.base};
  for (const auto& o : run.overrides) {
    a.push_back("--set");
    a.push_back(o);
  }
  a.insert(a.end(), {"-o", output, "--threads", std::to_string(threads)});
  return a;
}

ChildRun::ChildRun(const std::string& exe, const std::vector<std::string>& args, const std::string& log, int threads) {
  // Everything the child needs is built before fork: after it only async-signal-safe calls.
  std::vector<std::string> strings = {exe};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_strings.emplace_back(*e);
  env_strings.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(log + ": cannot open the run log: " + std::strerror(errno));
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(fd);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    // A process group of its own: when a rank dies, the MPI launcher tears the job down by
    // process group (SIGTERM then, soon after, SIGKILL), which would kill the run before it
    // writes its checkpoint. The run learns of its worker's death from the parent-death
    // signal instead, and the worker forwards SIGINT/SIGTERM itself (request_stop).
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, STDIN_FILENO);
    ::execve(exe.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(fd);
}

ChildRun::~ChildRun() {
  if (pid_ > 0 && !ended_) {  // never leave a child behind (e.g. after an exception)
    ::kill(pid_, SIGTERM);
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
  }
}

std::optional<Outcome> ChildRun::poll() {
  if (ended_) return std::nullopt;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
  if (r < 0) throw std::runtime_error(fmt::format("waitpid({}) failed: {}", pid_, std::strerror(errno)));
  ended_ = true;
  if (WIFSIGNALED(st)) return Outcome{128 + WTERMSIG(st), WTERMSIG(st)};
  return Outcome{WEXITSTATUS(st), 0};
}

void ChildRun::request_stop() {
  if (pid_ > 0 && !ended_) ::kill(pid_, SIGTERM);
}

}  // namespace granular::farm
