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

FigureKind parse_figure_kind(const std::string& name) {
  std::string valid;
  for (const auto& n : kNames) {
    if (name == n.cli || name == n.stem) return n.kind;
    valid += std::string(valid.empty() ? "" : ", ") + n.cli;
  }
  throw std::invalid_argument("unknown figure kind '" + name + "' (one of: " + valid + ")");
}

}  // namespace granular::figures
