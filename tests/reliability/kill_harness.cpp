#include "kill_harness.hpp"

#include <signal.h>

#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "hold.hpp"

namespace granular::reliability {

std::uint64_t kill_seed(std::uint64_t fallback) {
  if (const char* s = std::getenv("GRANULAR_KILL_SEED")) return std::strtoull(s, nullptr, 10);
  return fallback;
}

long count_commits(const std::vector<std::string>& argv, ChildOptions options, const std::filesystem::path& hold_dir) {
  const Hold hold(hold_dir);
  hold.arm(options, 0);
  const ChildResult r = run_child(argv, options);
  if (!r.exited || r.status != 0) throw std::runtime_error("the uninterrupted run failed: " + r.describe());
  if (!wait_all_children()) throw std::runtime_error("processes of the uninterrupted run still run after 60 s");
  return hold.count("commit");
}

namespace {

// One start killed at `commit` (0: at once); nullopt if it ended by itself first.
std::optional<ChildResult> start_and_kill(const KillPlan& plan, long commit, bool before_rename, bool whole_group,
                                          std::optional<ChildResult>& finished) {
  const Hold hold(plan.hold_dir);
  ChildOptions o = plan.options;
  hold.arm(o, commit, before_rename ? "precommit" : "commit");
  Child child(plan.argv, o);
  if (commit > 0 && !hold.wait_held(child, 1, plan.timeout)) {
    finished = child.wait();
    if (!wait_all_children()) throw std::runtime_error("processes of the finished job still run after 60 s");
    return std::nullopt;
  }
  child.signal(SIGKILL, whole_group);
  // A job kill takes the held run too: a sweep's runs are in process groups of their own.
  if (whole_group)
    for (const pid_t pid : hold.held()) ::kill(pid, SIGKILL);
  const ChildResult r = child.wait();
  // A run that outlived its coordinator (parent-only kill) got SIGTERM: let it checkpoint.
  hold.release();
  if (!child.wait_group() || !wait_all_children()) throw std::runtime_error("processes of the killed job still run after 60 s");
  return r;
}

}  // namespace

std::vector<KillEvent> run_kill_chain(const KillPlan& plan, const std::function<void(int)>& after_kill,
                                      const std::function<void()>& after_finish) {
  if (plan.commits <= 0) throw std::logic_error("KillPlan.commits: count the uninterrupted run's commits first");
  std::mt19937_64 rng(plan.seed);
  std::uniform_int_distribution<long> commit(0, plan.commits);
  std::bernoulli_distribution before_rename(0.5);
  std::vector<KillEvent> events;
  int kills = 0;
  // A chain that never gets killed would loop forever; the cap is generous.
  for (int start = 0; kills < plan.kills && start < 20 * plan.kills; ++start) {
    const long at = commit(rng);
    const bool before = before_rename(rng);
    std::optional<ChildResult> done;
    const auto killed = start_and_kill(plan, at, before, !(plan.alternate_parent_only && kills % 2 == 1), done);
    if (!killed) {
      events.push_back({at, before, false, *done});
      if (!done->exited || done->status != 0)
        throw std::runtime_error("the command failed on its own: " + done->describe());
      after_finish();
      continue;
    }
    events.push_back({at, before, true, *killed});
    after_kill(kills++);
  }
  // Run the last chain to its end.
  const ChildResult last = run_child(plan.argv, plan.options, plan.timeout);
  if (!wait_all_children()) throw std::runtime_error("processes of the final resume still run after 60 s");
  events.push_back({-1, false, false, last});
  if (!last.exited || last.status != 0) throw std::runtime_error("the final resume failed: " + last.describe());
  after_finish();
  return events;
}

}  // namespace granular::reliability
