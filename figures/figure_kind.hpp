// The figure kinds of `granular figure KIND` and the file names `granular fit` / `granular paper`
// give them (the names AnalysisOptions::figures embeds in report.md).
#pragma once
#include <string>
#include <vector>

namespace granular::figures {

enum class FigureKind {
  flow_curves,      // S(rate) on both branches, one panel per mu (paper Figs. 2-5)
  jammed_fraction,  // f(phi) with its fitted step (Figs. 6, 10)
  phase_diagram,    // phi_C, phi_S, phi_L against mu over the alpha map (Fig. 9)
  solid_collapse,   // S / A and P against phi - phi_S (Fig. 8)
  coordination,     // Z - Z_c against phi - phi_S (Fig. 11)
  liquid_collapse,  // S / (B rate^2) against phi_L - phi (Fig. 12, liquid branch)
  low_shear,        // the three methods' low-shear limits (Fig. 7)
  friction,         // S / P against phi (Figs. 13-15)
};

const std::vector<FigureKind>& all_figure_kinds();
// Command-line name, e.g. "flow-curves".
std::string cli_name(FigureKind k);
// File stem in a report directory, e.g. "flow_curves" (report.md embeds STEM.png).
std::string file_stem(FigureKind k);
// The caption report.md and the CSV give the figure: which paper figure it is, what it shows,
// what the reader should see.
std::string caption(FigureKind k);
// Throws std::invalid_argument listing the valid names.
FigureKind parse_figure_kind(const std::string& name);

}  // namespace granular::figures
