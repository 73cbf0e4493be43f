// `granular paper --scale mini|full [-o DIR]`: plan, run (resuming), fit and draw every figure
// of the paper in one command. Parsing only; the work is figures::run_paper (figures/paper.hpp).
#include <fmt/format.h>

#include <memory>
#include <string>

#include "commands.hpp"
#include "figures/paper.hpp"

void register_paper(CLI::App& app) {
  using namespace granular;
  auto o = std::make_shared<figures::PaperOptions>();
  auto size = std::make_shared<std::string>("800x600");
  CLI::App* sub = app.add_subcommand(
      "paper", "The paper's figures for a scale: plan the runs, run them (resuming), fit, write every figure and the report");
  sub->add_option("--scale", o->scale, "mini (a laptop, ~30 min on 2 cores), full (the paper's protocol), tiny (a test)")
      ->capture_default_str();
  sub->add_option("-o,--output", o->dir, "DIR: runs/ (one folder per plan), fit.json, report.md, the figures")
      ->capture_default_str();
  sub->add_option("--plans", o->plans_root, "folder of scales (one subfolder of plan files each); default: " +
                                                figures::default_plans_root());
  sub->add_option("-j,--jobs", o->jobs, "runs at a time")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--threads", o->threads, "OpenMP threads of each run")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--dry-run", o->dry_run, "print the plans, their runs and cost; run nothing");
  sub->add_option("--size", *size, "figure size WIDTHxHEIGHT in pixels")->capture_default_str();
  sub->add_flag("--svg", o->svg, "also write each figure as SVG (PNG and PDF always)");
  sub->add_option("--bootstrap", o->analysis.fit.bootstrap, "bootstrap replicates of the fits")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--tie-phi-s0", o->analysis.tie_phi_S0, "hold phi_S(0) = phi_C(0), as the paper does");
  auto s_th = sub->add_option("--s-threshold", o->analysis.s_threshold,
                              "S_th of the jammed fraction (default: the scale's analysis.toml, else 1e-7)")
                  ->check(CLI::PositiveNumber);
  sub->callback([o, size, s_th] {
    o->s_threshold_given = s_th->count() > 0;
    granular::cli::g_action = [o, size]() -> int {
      const auto x = size->find_first_of("xX");
      if (x == std::string::npos) throw std::runtime_error("--size: expected WIDTHxHEIGHT");
      o->size = {std::stoi(size->substr(0, x)), std::stoi(size->substr(x + 1))};
      o->command_line = granular::cli::g_command_line;
      const auto r = figures::run_paper(*o);
      return r.farm_status;
    };
  });
}
