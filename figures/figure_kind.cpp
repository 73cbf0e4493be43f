#include "figures/figure_kind.hpp"

#include <stdexcept>

namespace granular::figures {

namespace {
struct Names {
  FigureKind kind;
  const char* cli;
  const char* stem;
};
// The stems match AnalysisOptions::figures (analysis/run_fit.hpp), which report.md embeds.
constexpr Names kNames[] = {
    {FigureKind::flow_curves, "flow-curves", "flow_curves"},
    {FigureKind::jammed_fraction, "jammed-fraction", "jammed_fraction"},
    {FigureKind::phase_diagram, "phase-diagram", "phase_diagram"},
    {FigureKind::solid_collapse, "solid-collapse", "solid_collapse"},
    {FigureKind::coordination, "coordination", "coordination"},
    {FigureKind::liquid_collapse, "liquid-collapse", "liquid_collapse"},
    {FigureKind::low_shear, "low-shear", "low_shear_limits"},
    {FigureKind::friction, "friction", "macroscopic_friction"},
};
const Names& names(FigureKind k) {
  for (const auto& n : kNames)
    if (n.kind == k) return n;
  throw std::logic_error("unknown figure kind");
}
}  // namespace

const std::vector<FigureKind>& all_figure_kinds() {
  static const std::vector<FigureKind> kinds = [] {
    std::vector<FigureKind> v;
    for (const auto& n : kNames) v.push_back(n.kind);
    return v;
  }();
  return kinds;
}

std::string cli_name(FigureKind k) { return names(k).cli; }
std::string file_stem(FigureKind k) { return names(k).stem; }

std::string caption(FigureKind k) {
  switch (k) {
    case FigureKind::flow_curves:
      return "Flow curves S(shear rate), one panel per mu (paper Figs. 2-5). Filled markers and solid lines: the "
             "solid branch (rate decreasing); open markers, dashed: the liquid branch (rate increasing); dotted: "
             "constant-rate runs. Colour: phi, dark (low) to light (high). Expect Bagnold scaling S ~ rate^2 at low "
             "phi, a yield stress plateau at high phi, and for mu > 0 the two branches apart in between (hysteresis).";
    case FigureKind::jammed_fraction:
      return "Jammed fraction f(phi) of the quasi-static samples with its fitted step (paper Figs. 6, 10), one "
             "colour per mu; error bars the binomial standard error. phi_C(mu) is where f = 1/2 (dotted line); "
             "expect it to fall as mu grows.";
    case FigureKind::phase_diagram:
      return "Phase diagram (paper Fig. 9): phi_C(mu), phi_S(mu) and phi_L(mu) with their errors over the "
             "hysteresis area alpha (grey scale, white 0) at the measured (mu, phi); the black line encloses the "
             "hysteretic region alpha > alpha_th. Expect phi_S <= phi_C < phi_L, the hysteretic region between "
             "phi_S and phi_C, and all three falling with mu.";
    case FigureKind::solid_collapse:
      return "Solid-branch collapse (paper Fig. 8): S / A(mu) and P against phi - phi_S(mu), one colour "
             "per mu, with the fitted power law (dashed). Expect every mu on one line of slope beta near 1.";
    case FigureKind::coordination:
      return "Coordination number on the solid branch (paper Fig. 11): Z - Z_c(mu) against phi - phi_S(mu), "
             "one colour per mu, with the fitted d x^zeta (dashed). Expect one line of slope zeta near 1/2.";
    case FigureKind::liquid_collapse:
      return "Liquid-branch (Bagnold) collapse (paper Fig. 12): S / (B_S rate^2) and P / (B_P rate^2) against "
             "phi_L(mu) - phi, one colour per mu, with the fitted C y^-lambda (dashed). Expect one line of "
             "slope -lambda near -4.";
    case FigureKind::low_shear:
      return "Low-shear limits of S by the paper's three methods (paper Fig. 7): SL at its smallest rate, QS, "
             "SC, against phi, one panel per mu. Expect the three to agree above phi_S.";
    case FigureKind::friction:
      return "Macroscopic friction coefficient S / P at each flow curve's smallest rate against phi (paper "
             "Figs. 13-15), one colour per mu; filled: solid branch, open: liquid branch; dashed: the "
             "solid-branch level. Expect S / P to rise with mu and to be nearly flat in phi on the solid branch.";
  }
  return "";
}

FigureKind parse_figure_kind(const std::string& name) {
  std::string valid;
  for (const auto& n : kNames) {
    if (name == n.cli || name == n.stem) return n.kind;
    valid += std::string(valid.empty() ? "" : ", ") + n.cli;
  }
  throw std::invalid_argument("unknown figure kind '" + name + "' (one of: " + valid + ")");
}

}  // namespace granular::figures
