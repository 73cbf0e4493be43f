#include "kill_harness.hpp"

#include <signal.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace granular::reliability {

std::uint64_t kill_seed(std::uint64_t fallback) {
  if (const char* s = std::getenv("GRANULAR_KILL_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

std::vector<KillEvent> run_kill_chain(const KillPlan& plan, const std::function<void(int)>& after_kill,
                                      const std::function<void()>& after_finish) {
  std::mt19937_64 rng(plan.seed);
  std::uniform_int_distribution<long> moment(0, std::max<long>(1, plan.span.count() - 1));
  std::vector<KillEvent> events;
  int kills = 0;
  // A chain that never gets killed would loop forever; the cap is generous.
  for (int start = 0; kills < plan.kills && start < 20 * plan.kills; ++start) {
    const std::chrono::milliseconds at(moment(rng));
    Child child(plan.argv, plan.options);
    const auto deadline = std::chrono::steady_clock::now() + at;
    std::optional<ChildResult> done;
    while (std::chrono::steady_clock::now() < deadline && !(done = child.poll()))
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    if (done) {
      events.push_back({at, false, *done});
      if (!done->exited || done->status != 0)
        throw std::runtime_error("the command failed on its own: " + done->describe());
      after_finish();
      continue;
    }
    child.signal(SIGKILL, !(plan.alternate_parent_only && kills % 2 == 1));
    events.push_back({at, true, child.wait()});
    if (!child.wait_group()) throw std::runtime_error("processes of the killed job still run after 30 s");
    after_kill(kills++);
  }
  // Run the last chain to its end.
  const ChildResult last = run_child(plan.argv, plan.options, plan.timeout);
  events.push_back({std::chrono::milliseconds(-1), false, last});
  if (!last.exited || last.status != 0) throw std::runtime_error("the final resume failed: " + last.describe());
  after_finish();
  return events;
}

}  // namespace granular::reliability
