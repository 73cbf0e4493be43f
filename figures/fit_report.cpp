// `granular fit` with its figures: the run set is read and analysed once, every figure is
// drawn into the report directory, then fit.json and report.md are written, embedding them.
#include <filesystem>

#include "figures/figures.hpp"

namespace granular::figures {

FitWithFigures fit_with_figures(const std::vector<std::string>& runs, const std::string& dir,
                                const analysis::AnalysisOptions& options, FigureSize size) {
  FitWithFigures out;
  out.report = analysis::read_and_analyze(runs, options);
  out.figures = write_all_figures(out.report, dir, size, "png");
  analysis::write_fit_files(out.report, dir);
  return out;
}

}  // namespace granular::figures
