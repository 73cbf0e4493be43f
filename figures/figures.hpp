// The paper's figures from a FitReport (analysis/run_fit.hpp): one function per kind, one
// source file each (<kind>_figure.cpp). Each writes one file whose format follows its
// extension (canvas.hpp). A kind whose data the report lacks throws NoFigureData, naming
// what is missing, instead of drawing an empty frame.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_fit.hpp"
#include "figures/canvas.hpp"
#include "figures/figure_kind.hpp"

namespace granular::figures {

class NoFigureData : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using analysis::FitReport;

void draw_flow_curves(const FitReport& r, const std::string& path, FigureSize size);
void draw_jammed_fraction(const FitReport& r, const std::string& path, FigureSize size);
void draw_phase_diagram(const FitReport& r, const std::string& path, FigureSize size);
void draw_solid_collapse(const FitReport& r, const std::string& path, FigureSize size);
void draw_coordination(const FitReport& r, const std::string& path, FigureSize size);
void draw_liquid_collapse(const FitReport& r, const std::string& path, FigureSize size);
void draw_low_shear(const FitReport& r, const std::string& path, FigureSize size);
void draw_friction(const FitReport& r, const std::string& path, FigureSize size);

// The phase diagram's contour grid: alpha[i][j] at (mu[i], phi[j]), phi the union of the phi
// measured at any mu; each mu column is interpolated linearly between its own measured phi and
// held at its end values beyond them (docs/FIGURES.md).
struct PhaseGrid {
  std::vector<double> mu, phi;
  std::vector<std::vector<double>> alpha;
};
PhaseGrid phase_grid(const std::vector<analysis::HysteresisArea>& areas);

// Writes the figure (format from the extension) and its table beside it (table_path).
void write_figure(FigureKind kind, const FitReport& r, const std::string& path, FigureSize size = {});

struct WrittenFigures {
  std::vector<std::string> files;                            // written, in kind order
  std::vector<std::pair<std::string, std::string>> skipped;  // (kind, why)
};
// Every kind into DIR/<file_stem>.<extension> for each extension (and DIR/<file_stem>.csv);
// kinds without data are skipped with the reason, and their files of an earlier fit removed.
WrittenFigures write_all_figures(const FitReport& r, const std::string& dir, FigureSize size = {},
                                 const std::vector<std::string>& extensions = {"png", "pdf"});

// `granular fit` with figures: reads and analyses RUNS once, writes every figure into DIR
// (PNG and PDF, plus SVG when asked), then DIR/fit.json and DIR/report.md, which embeds the
// PNGs, links the PDF and CSV beside each, and gives each figure's caption.
struct FitWithFigures {
  FitReport report;
  WrittenFigures figures;
};
FitWithFigures fit_with_figures(const std::vector<std::string>& runs, const std::string& dir,
                                const analysis::AnalysisOptions& options, FigureSize size = {},
                                const std::vector<std::string>& extensions = {"png", "pdf"});
// Appends the figures' captions (caption()) and links to their PDF/SVG/CSV to DIR/report.md.
void append_captions(const std::string& dir, const WrittenFigures& written);

// Panel grid for n panels: columns, rows.
std::pair<int, int> panel_grid(std::size_t n);

}  // namespace granular::figures
