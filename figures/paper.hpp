// `granular paper --scale SCALE -o DIR`: the paper's figures for a scale in one command.
// The scale is a folder of plans (data/paper/<scale>/, docs/FIGURES.md); each plan runs into
// DIR/runs/<plan>/ through the farm (resumable: finished runs are kept), then everything under
// DIR/runs is fitted (analysis::run_fit -> DIR/fit.json, DIR/report.md) and every figure is
// written into DIR, where report.md embeds it.
#pragma once
#include <string>
#include <vector>

#include "analysis/run_fit.hpp"
#include "figures/canvas.hpp"

namespace granular::figures {

struct PaperOptions {
  std::string scale = "mini";
  std::string plans_root;     // folder holding one subfolder of plans per scale (default: data/paper of the source tree)
  std::string dir = "paper";  // output folder
  int jobs = 2;               // runs at a time (local pool)
  int threads = 1;            // OpenMP threads of each run
  std::string executable;     // the `granular` binary that runs each run (default: this process)
  bool dry_run = false;       // print the plan and its cost, run nothing
  FigureSize size{800, 600};
  bool svg = false;  // also write each figure as SVG (PNG and PDF always)
  analysis::AnalysisOptions analysis;
  bool s_threshold_given = false;  // --s-threshold: overrides the scale's analysis.toml
  std::string command_line;
};

struct PaperPlanSummary {
  std::string plan, protocol;
  std::size_t runs = 0, done = 0;
  double particle_steps = 0, core_hours = 0, speed = 0;
};

struct PaperResult {
  std::vector<PaperPlanSummary> plans;
  int farm_status = 0;                                       // 0 every run done (farm.hpp)
  std::vector<std::string> figures;                          // written
  std::vector<std::pair<std::string, std::string>> skipped;  // figure kinds without data, why
  bool fitted = false;
};

// The plan files of a scale, sorted; throws std::runtime_error when the folder has none.
std::vector<std::string> scale_plans(const std::string& plans_root, const std::string& scale);
std::string default_plans_root();

// The scale's own analysis settings, `<plans_root>/<scale>/analysis.toml` (optional): keys
// s_threshold and alpha_threshold (positive numbers; any other key is an error). An
// s_threshold given on the command line wins.
void apply_scale_analysis(const std::string& plans_root, const std::string& scale, analysis::AnalysisOptions& a,
                          bool s_threshold_given);

// Prints progress to stdout. A failing run does not stop the pipeline: what finished is fitted
// (farm_status says so, and the exit status of `granular paper` is the farm's).
PaperResult run_paper(const PaperOptions& options);

}  // namespace granular::figures
