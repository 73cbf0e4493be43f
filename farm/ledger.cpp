#include "farm/ledger.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "h5md.hpp"
#include "sim/protocol/run_driver.hpp"

namespace granular::farm {
namespace fs = std::filesystem;

FileState file_state(const std::string& path, const RunConfig& config) {
  if (!fs::exists(path)) return FileState::absent;
  h5md::Reader r(path);
  const RunConfig stored = parse_config(r.config_toml(), path + ":/parameters/config");
  if (stored.resolved_toml != config.resolved_toml)
    throw PlanError(path + ": exists and was written with a different config than the plan gives it "
                    "(move it away, or use another sweep directory)");
  const auto summary = r.attrs("summary");
  const auto it = summary.find("completed");
  return it != summary.end() && it->second == 1.0 ? FileState::complete : FileState::partial;
}

Ledger::Ledger(const Plan& plan, std::string dir, const std::string& mode, int workers, int threads,
               const std::string& command_line)
    : plan_(plan), dir_(std::move(dir)) {
  fs::create_directories(fs::path(dir_) / "logs");
  const std::string lock = (fs::path(dir_) / "sweep.lock").string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error(lock + ": cannot create the sweep lock");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(dir_ + ": another `granular sweep` is running on this directory");
  }
  for (const auto& run : plan.runs) costs_.push_back(estimate_cost(run.config, plan.cost));
  manifest_ = make_manifest(plan, costs_, read_manifest(dir_));
  for (const auto& run : plan.runs) {
    auto& e = entry(run.index);
    // An attempt without an end lost its coordinator (a killed rank 0 or sweep process).
    for (auto& a : e["attempts"])
      if (!a.contains("end")) a["lost"] = true;
    const FileState fsx = file_state(output_path(run.index), run.config);
    if (fsx == FileState::complete) {
      e["state"] = "done";
      ++done_;
      continue;
    }
    // Not complete on disk: whatever the old manifest said, it is to do again.
    if (fsx == FileState::absent) e["state"] = "pending";
    else if (e["state"] == "done" || e["state"] == "pending") e["state"] = "interrupted";
    todo_.push_back(run.index);
  }
  // Longest first, so the slowest runs do not start last and leave the other workers idle.
  std::stable_sort(todo_.begin(), todo_.end(), [&](std::size_t a, std::size_t b) {
    return costs_[a].particle_steps > costs_[b].particle_steps;
  });
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  manifest_["invocations"].push_back({{"command", command_line}, {"host", host}, {"mode", mode},
                                      {"workers", workers}, {"threads_per_run", threads},
                                      {"start", utc_text(now_epoch())}, {"runs_to_do", todo_.size()},
                                      {"runs_already_done", done_}});
  save();
}

Ledger::~Ledger() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::string Ledger::output_path(std::size_t run) const { return (fs::path(dir_) / plan_.runs.at(run).file()).string(); }
std::string Ledger::log_path(std::size_t run) const {
  return (fs::path(dir_) / "logs" / (plan_.runs.at(run).name + ".log")).string();
}

void Ledger::started(std::size_t run, int rank, const std::string& host, long pid, bool resumed) {
  Attempt a;
  a.host = host;
  a.rank = rank;
  a.pid = pid;
  a.start = now_epoch();
  a.resumed = resumed;
  auto& e = entry(run);
  e["state"] = "running";
  e["attempts"].push_back(to_json(a));
  save();
}

void Ledger::finished(std::size_t run, const Outcome& outcome) {
  auto& e = entry(run);
  Attempt a = attempt_from(e["attempts"].back());
  a.end = now_epoch();
  a.exit_status = outcome.exit_status;
  a.signal = outcome.signal;
  e["attempts"].back() = to_json(a);
  // The exit status says how it ended, the file says whether the run is complete.
  FileState fsx = FileState::absent;
  try {
    fsx = file_state(output_path(run), plan_.runs.at(run).config);
  } catch (const std::exception&) {
  }
  std::string state = "failed";
  if (outcome.exit_status == 0 && fsx == FileState::complete) state = "done";
  // A run signalled before it installed its handlers dies of the signal it would have obeyed.
  else if (outcome.exit_status == kExitInterrupted || outcome.signal == SIGTERM || outcome.signal == SIGINT)
    state = "interrupted";
  e["state"] = state;
  if (state == "done") ++done_;
  if (state == "failed") ++failed_;
  if (state == "interrupted") ++interrupted_;
  save();
  fmt::print("granular sweep: [{}/{}] {} {} (rank {}, {}, {:.1f} s, exit {}{})\n", done_, plan_.runs.size(),
             state, plan_.runs.at(run).name, a.rank, a.host, a.end - a.start, a.exit_status,
             a.signal ? fmt::format(", signal {}", a.signal) : "");
  std::fflush(stdout);
}

int Ledger::close() {
  auto& inv = manifest_["invocations"].back();
  inv["end"] = utc_text(now_epoch());
  inv["runs_done"] = done_;
  inv["runs_failed"] = failed_;
  inv["runs_interrupted"] = interrupted_;
  save();
  const std::size_t n = plan_.runs.size();
  fmt::print("granular sweep: {} of {} runs done, {} failed, {} interrupted; manifest {}\n", done_, n, failed_,
             interrupted_, manifest_path(dir_));
  if (done_ == n) return 0;
  if (failed_ > 0) return 1;
  return kExitInterrupted;
}

void Ledger::save() { write_manifest(dir_, manifest_); }

}  // namespace granular::farm
