// granular plan PLAN.toml [-o DIR] [--speed X]: the runs a plan expands to, each with its
// cost in particle-steps and core-hours at the measured speed (farm/cost.hpp), longest first
// as `granular sweep` hands them out. With -o DIR it also shows which runs are done there.
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <numeric>

#include "commands.hpp"
#include "farm/cost.hpp"
#include "farm/ledger.hpp"
#include "farm/plan.hpp"

namespace {
struct PlanArgs {
  std::string plan, dir;
  double speed = 0;
};

std::string point_text(const granular::farm::PlanRun& r) {
  std::string s;
  for (const auto& [k, v] : r.params) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s.empty() ? "(base)" : s;
}
}  // namespace

void register_plan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "list the runs of a plan file with their cost (see docs/SWEEPS.md)");
  cmd->add_option("plan", args->plan, "plan file (TOML: base, samples, [grid])")->required();
  cmd->add_option("-o,--output", args->dir, "sweep directory: also show which runs are done there");
  cmd->add_option("--speed", args->speed, "particle-steps per second per core (default: [cost] of the plan, else measured)");
  cmd->callback([args] {
    granular::cli::g_action = [args]() -> int {
      using namespace granular::farm;
      const Plan plan = load_plan(args->plan);
      std::vector<RunCost> costs;
      for (const auto& r : plan.runs) costs.push_back(estimate_cost(r.config, plan.cost));
      std::vector<std::size_t> order(plan.runs.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return costs[a].particle_steps > costs[b].particle_steps; });
      double speed = args->speed > 0 ? args->speed : plan.cost.particle_steps_per_second;
      std::string speed_basis = args->speed > 0 ? "--speed" : "[cost] of the plan";
      if (!(speed > 0)) {
        const auto& c = plan.runs[order.front()].config;
        speed = measure_speed(c);
        speed_basis = fmt::format("measured here: {} disks, phi = {}, mu = {}, 2000 SL steps, 1 thread",
                                  std::min<std::int64_t>(c.system.N, 1024) / 4 * 4, c.system.phi, c.contact.mu);
      }
      fmt::print("plan {}: base {}, {} runs ({} grid points x {} samples)\n", plan.path, plan.base, plan.runs.size(),
                 plan.runs.size() / std::size_t(plan.samples), plan.samples);
      fmt::print("speed: {:.4g} particle-steps/s per core ({})\n\n", speed, speed_basis);
      fmt::print("{:>5}  {:<40} {:<11} {:>7} {:>14} {:>12} {:>10}  {}\n", "order", "file", "protocol", "N", "steps",
                 "part.-steps", "core-h", args->dir.empty() ? "parameters" : "state  parameters");
      double total = 0, left = 0;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const auto& r = plan.runs[order[k]];
        const auto& c = costs[order[k]];
        std::string state;
        if (!args->dir.empty()) {
          const auto fs = file_state((std::filesystem::path(args->dir) / r.file()).string(), r.config);
          state = fs == FileState::complete ? "done   " : fs == FileState::partial ? "partial" : "-      ";
          if (fs != FileState::complete) left += core_hours(c, speed);
        }
        total += core_hours(c, speed);
        fmt::print("{:>5}  {:<40} {:<11} {:>7} {:>14} {:>12.4g} {:>10.4g}  {}{}  [{}]\n", k + 1, r.file(),
                   r.config.protocol.kind, r.config.system.N, c.steps, c.particle_steps, core_hours(c, speed),
                   state.empty() ? "" : state + "  ", point_text(r), c.basis);
      }
      fmt::print("\ntotal: {:.4g} core-hours", total);
      if (!args->dir.empty()) fmt::print(", {:.4g} core-hours left in {}", left, args->dir);
      fmt::print(" (the initial relaxation of each run is not counted)\n");
      return 0;
    };
  });
}
