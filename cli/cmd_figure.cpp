// `granular figure KIND RUNS... -o FILE`: one of the paper's figures from a run set. The run
// set is analysed as `granular fit` does (analysis::analyze), then figures::write_figure draws
// the kind; the format follows FILE's extension (.png, .pdf, .svg).
#include <fmt/format.h>

#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "commands.hpp"
#include "figures/figures.hpp"

namespace {
granular::figures::FigureSize parse_size(const std::string& s) {
  static const std::regex wxh(R"((\d+)[xX](\d+))");
  std::smatch m;
  if (!std::regex_match(s, m, wxh)) throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT, e.g. 800x600");
  return {std::stoi(m[1]), std::stoi(m[2])};
}
}  // namespace

void register_figure(CLI::App& app) {
  using namespace granular;
  struct Args {
    std::string kind, out, size = "800x600";
    std::vector<std::string> runs;
    analysis::AnalysisOptions options;
  };
  auto a = std::make_shared<Args>();
  a->options.fit.bootstrap = 0;  // the errors drawn are ceres::Covariance's; the bootstrap is fit's job
  std::string kinds;
  for (auto k : figures::all_figure_kinds()) kinds += (kinds.empty() ? "" : ", ") + figures::cli_name(k);
  CLI::App* sub = app.add_subcommand("figure", "Draw one of the paper's figures from a run set (PNG, PDF or SVG)");
  sub->add_option("kind", a->kind, "KIND: " + kinds)->required();
  sub->add_option("runs", a->runs, "RUNS: H5MD run files, or directories searched recursively for *.h5")->required();
  sub->add_option("-o,--output", a->out, "FILE: .png, .pdf or .svg")->required();
  sub->add_option("--size", a->size, "WIDTHxHEIGHT in pixels (PNG) or points (PDF, SVG)")->capture_default_str();
  sub->add_option("--s-threshold", a->options.s_threshold, "S_th: a QS sample is jammed when S > S_th")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--alpha-threshold", a->options.alpha_threshold, "alpha_th: the contour of the phase diagram")
      ->capture_default_str();
  sub->add_flag("--tie-phi-s0", a->options.tie_phi_S0, "hold phi_S(0) = phi_C(0), as the paper does");
  sub->add_flag("--from-series", a->options.read.from_series, "recompute the window means from the observables");
  sub->callback([a] {
    granular::cli::g_action = [a]() -> int {
      const auto kind = figures::parse_figure_kind(a->kind);
      const auto size = parse_size(a->size);
      figures::device_for(a->out);
      const auto set = analysis::read_run_set(a->runs, a->options.read);
      if (set.files.empty()) throw std::runtime_error("no run files could be read");
      const auto report = analysis::analyze(set, a->options);
      figures::write_figure(kind, report, a->out, size);
      fmt::print("read {} run file(s), skipped {}; wrote {} ({}x{})\n", set.files.size(), set.skipped.size(), a->out,
                 size.width, size.height);
      return 0;
    };
  });
}
