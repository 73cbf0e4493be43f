// The local pool: up to `jobs` child processes at a time on this machine, longest run first.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include "farm/farm.hpp"
#include "farm/ledger.hpp"
#include "sim/protocol/run_driver.hpp"

namespace granular::farm {

int run_local_pool(const Plan& plan, const FarmOptions& o) {
  install_stop_handlers();
  Ledger ledger(plan, o.dir, "local", o.jobs, o.threads, o.command_line);
  const std::string exe = o.executable.empty() ? self_executable() : o.executable;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::map<std::size_t, std::unique_ptr<ChildRun>> running;
  std::size_t next = 0;
  bool stop_sent = false;
  const auto& todo = ledger.todo();
  while (next < todo.size() || !running.empty()) {
    while (!stop_requested() && next < todo.size() && running.size() < std::size_t(std::max(o.jobs, 1))) {
      const std::size_t run = todo[next++];
      const bool resumed = std::filesystem::exists(ledger.output_path(run));
      auto child = std::make_unique<ChildRun>(
          exe, run_arguments(plan, plan.runs[run], ledger.output_path(run), o.threads), ledger.log_path(run), o.threads);
      ledger.started(run, 0, host, child->pid(), resumed);
      running.emplace(run, std::move(child));
    }
    if (stop_requested() && !stop_sent) {  // each child writes its checkpoint and exits 3
      for (auto& [run, child] : running) child->request_stop();
      stop_sent = true;
    }
    if (stop_requested() && running.empty()) break;
    for (auto it = running.begin(); it != running.end();) {
      if (auto outcome = it->second->poll()) {
        ledger.finished(it->first, *outcome);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ledger.close();
}

}  // namespace granular::farm
