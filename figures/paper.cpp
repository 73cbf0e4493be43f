#include "figures/paper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "figures/figures.hpp"

#ifdef GRANULAR_FIGURES_HAVE_FARM
#include "farm/cost.hpp"
#include "farm/farm.hpp"
#include "farm/ledger.hpp"
#include "farm/plan.hpp"
#endif

namespace granular::figures {

namespace fs = std::filesystem;

std::string default_plans_root() { return GRANULAR_PAPER_PLANS; }

std::vector<std::string> scale_plans(const std::string& plans_root, const std::string& scale) {
  const fs::path dir = fs::path(plans_root.empty() ? default_plans_root() : plans_root) / scale;
  if (!fs::is_directory(dir)) throw std::runtime_error("no plans for scale '" + scale + "': " + dir.string() + " is not a folder");
  std::vector<std::string> plans;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    // A plan has a [grid] table; the other .toml files of the folder are its base configs.
    std::ifstream in(e.path());
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("[grid]", 0) == 0) {
        plans.push_back(e.path().string());
        break;
      }
  }
  std::sort(plans.begin(), plans.end());
  if (plans.empty()) throw std::runtime_error("no plan files (with a [grid]) in " + dir.string());
  return plans;
}

void apply_scale_analysis(const std::string& plans_root, const std::string& scale, analysis::AnalysisOptions& a,
                          bool s_threshold_given) {
  const fs::path file = fs::path(plans_root.empty() ? default_plans_root() : plans_root) / scale / "analysis.toml";
  if (!fs::exists(file)) return;
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", file.string(), e.description()));
  }
  for (const auto& [key, value] : t) {
    const std::string k(key.str());
    if (k != "s_threshold" && k != "alpha_threshold")
      throw std::runtime_error(fmt::format("{}: unknown key '{}' (known: s_threshold, alpha_threshold)", file.string(), k));
    const auto v = value.value<double>();
    if (!v || !(*v > 0)) throw std::runtime_error(fmt::format("{}: {} must be a positive number", file.string(), k));
    if (k == "s_threshold" && !s_threshold_given) a.s_threshold = *v;
    if (k == "alpha_threshold") a.alpha_threshold = *v;
  }
}

#ifdef GRANULAR_FIGURES_HAVE_FARM
PaperResult run_paper(const PaperOptions& options) {
  PaperResult result;
  PaperOptions o = options;
  apply_scale_analysis(o.plans_root, o.scale, o.analysis, o.s_threshold_given);  // before anything runs
  const auto plan_files = scale_plans(o.plans_root, o.scale);
  std::vector<farm::Plan> plans;
  for (const auto& f : plan_files) plans.push_back(farm::load_plan(f));  // validates every run first
  const fs::path runs_root = fs::path(o.dir) / "runs";
  double total = 0, left = 0;
  fmt::print("granular paper --scale {}: {} plan(s) from {}\n", o.scale, plans.size(), fs::path(plan_files[0]).parent_path().string());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const auto& plan = plans[i];
    PaperPlanSummary s;
    s.plan = fs::path(plan_files[i]).stem().string();
    s.runs = plan.runs.size();
    s.protocol = plan.runs.empty() ? "" : plan.runs.front().config.protocol.kind;
    // The plan's [cost] speed, else one measured here (farm/cost.hpp).
    s.speed = plan.cost.particle_steps_per_second > 0 ? plan.cost.particle_steps_per_second
                                                       : farm::measure_speed(plan.runs.front().config);
    double plan_left = 0;
    for (const auto& r : plan.runs) {
      const auto c = farm::estimate_cost(r.config, plan.cost);
      s.particle_steps += c.particle_steps;
      s.core_hours += farm::core_hours(c, s.speed);
      const bool done =
          farm::file_state((runs_root / s.plan / r.file()).string(), r.config) == farm::FileState::complete;
      s.done += done;
      if (!done) plan_left += farm::core_hours(c, s.speed);
    }
    total += s.core_hours;
    left += plan_left;
    const auto& c0 = plan.runs.front().config;
    fmt::print("  {:<14} {:>5} runs ({} done)  {:<11} N = {:<6} {:.3g} particle-steps  {:.3g} core-h at {:.3g}/s\n", s.plan,
               s.runs, s.done, s.protocol, c0.system.N, s.particle_steps, s.core_hours, s.speed);
    result.plans.push_back(s);
  }
  fmt::print("analysis: S_th = {:g}, alpha_th = {:g}\n", o.analysis.s_threshold, o.analysis.alpha_threshold);
  const int jobs = std::max(1, o.jobs);
  fmt::print("total {:.3g} core-hours, {:.3g} left: about {:.3g} h of wall time with {} job(s) of {} thread(s)\n", total,
             left, left / jobs, jobs, o.threads);
  if (o.dry_run) return result;

  for (std::size_t i = 0; i < plans.size(); ++i) {
    farm::FarmOptions fo;
    fo.dir = (runs_root / result.plans[i].plan).string();
    fo.jobs = jobs;
    fo.threads = o.threads;
    fo.mode = farm::FarmMode::local;
    fo.executable = o.executable;
    fo.command_line = o.command_line;
    fmt::print("running plan {} into {}\n", result.plans[i].plan, fo.dir);
    std::fflush(stdout);
    const int status = farm::run_plan(plans[i], fo);
    if (status != 0) result.farm_status = status;
    if (status == 3) return result;  // interrupted: resume with the same command
  }

  // One read and analysis: the figures, then fit.json and report.md embedding them.
  std::vector<std::string> extensions = {"png", "pdf"};
  if (o.svg) extensions.push_back("svg");
  const auto fitted = fit_with_figures({runs_root.string()}, o.dir, o.analysis, o.size, extensions);
  result.figures = fitted.figures.files;
  result.skipped = fitted.figures.skipped;
  result.fitted = true;
  fmt::print("wrote {}/fit.json, {}/report.md and {} figure file(s)\n", o.dir, o.dir, result.figures.size());
  for (const auto& [kind, why] : result.skipped) fmt::print("  no {} figure: {}\n", kind, why);
  return result;
}
#else
PaperResult run_paper(const PaperOptions&) {
  throw std::runtime_error("granular paper needs the farm (built without farm/)");
}
#endif

}  // namespace granular::figures
