// `granular fit RUNS... -o REPORT_DIR`: the analysis toolkit on a run set. Parsing only; the
// work is analysis::run_fit (analysis/run_fit.hpp), which the tests call directly.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "analysis/run_fit.hpp"
#include "commands.hpp"
#ifdef GRANULAR_HAS_FIGURE
#include "figures/figures.hpp"
#endif

void register_fit(CLI::App& app) {
  using namespace granular::analysis;
  struct Args {
    std::vector<std::string> runs;
    std::string out, loss = "huber";
    bool no_figures = false, svg = false;
    int width = 800, height = 600;
    AnalysisOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "fit", "Fit a run set: flow curves, hysteresis area, phi_C, solid/liquid collapses, low-shear limits");
  sub->add_option("runs", a->runs, "RUNS: H5MD run files, or directories searched recursively for *.h5")->required();
  sub->add_option("-o,--output", a->out, "REPORT_DIR: receives fit.json, report.md and the figures it embeds")->required();
#ifdef GRANULAR_HAS_FIGURE
  sub->add_flag("--no-figures", a->no_figures, "write fit.json and report.md only, no figures");
  sub->add_flag("--svg", a->svg, "also write each figure as SVG (PNG, PDF and CSV always)");
  sub->add_option("--width", a->width, "figure width in pixels")->capture_default_str()->check(CLI::Range(200, 8000));
  sub->add_option("--height", a->height, "figure height in pixels")->capture_default_str()->check(CLI::Range(150, 8000));
#endif
  sub->add_option("--s-threshold", a->options.s_threshold, "S_th: a QS sample is jammed when S > S_th")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--alpha-threshold", a->options.alpha_threshold, "alpha_th of the hysteretic region")
      ->capture_default_str();
  sub->add_flag("--tie-phi-s0", a->options.tie_phi_S0, "hold phi_S(0) = phi_C(0), as the paper does");
  sub->add_option("--liquid-max-rate", a->options.liquid_max_rate,
                  "use every flowing liquid-branch point up to this shear rate in the Bagnold collapse "
                  "(overrides the automatic Bagnold-regime selection)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--bagnold-tolerance", a->options.bagnold_tolerance,
                  "a liquid point is in the Bagnold regime when |d ln S / d ln rate - 2| <= this + 2 errors")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--min-points", a->options.min_points_per_mu, "points per mu a collapse needs")
      ->capture_default_str()->check(CLI::Range(2, 1000));
  sub->add_flag("--from-series", a->options.read.from_series,
                "recompute every window mean by block averaging the observables instead of reading the run's summary");
  sub->add_option("--bootstrap", a->options.fit.bootstrap, "bootstrap replicates (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", a->options.fit.seed, "seed of the bootstrap")->capture_default_str();
  sub->add_option("--loss", a->loss, "robust loss of the collapse fits")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))->capture_default_str();
  sub->add_option("--loss-scale", a->options.fit.loss_scale, "where the robust loss sets in, in standard errors")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->callback([a] {
    granular::cli::g_action = [a]() -> int {
      AnalysisOptions o = a->options;
      o.fit.loss = a->loss == "none" ? Loss::none : a->loss == "cauchy" ? Loss::cauchy : Loss::huber;
      FitReport r;
      std::size_t figures = 0;
#ifdef GRANULAR_HAS_FIGURE
      if (!a->no_figures) {
        std::vector<std::string> extensions = {"png", "pdf"};
        if (a->svg) extensions.push_back("svg");
        const auto f = granular::figures::fit_with_figures(a->runs, a->out, o, {a->width, a->height}, extensions);
        r = f.report;
        figures = f.figures.files.size();
        for (const auto& [kind, why] : f.figures.skipped) fmt::print("  no {} figure: {}\n", kind, why);
      } else {
        r = run_fit(a->runs, a->out, o);
      }
#else
      r = run_fit(a->runs, a->out, o);
#endif
      fmt::print("read {} run file(s), skipped {}; wrote {}/fit.json, {}/report.md and {} figure file(s)\n", r.files.size(),
                 r.skipped.size(), a->out, a->out, figures);
      for (const auto& [file, why] : r.skipped) fmt::print("  skipped {}: {}\n", file, why);
      for (const auto& m : r.per_mu) {
        auto show = [](const std::optional<Estimate>& e) {
          return e ? fmt::format("{:.4f}({:.0f}){}{}", e->value, 1e4 * e->error, e->fixed ? " held" : "",
                                 e->at_edge ? " at data edge" : "")
                   : std::string("-");
        };
        fmt::print("  mu = {:g}: phi_C {}  phi_S {}  phi_L {}\n", m.mu, show(m.phi_C), show(m.phi_S), show(m.phi_L));
      }
      if (!r.not_fitted.empty()) fmt::print("  {} quantities not fitted (see report.md)\n", r.not_fitted.size());
      return 0;
    };
  });
}
