// `granular fit` with its figures: the run set is read and analysed once, every figure is
// drawn into the report directory, then fit.json and report.md are written, embedding them,
// and the figures' captions are added to report.md.
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "figures/figures.hpp"

namespace granular::figures {

namespace fs = std::filesystem;

void append_captions(const std::string& dir, const WrittenFigures& written) {
  std::set<std::string> files;
  for (const auto& f : written.files) files.insert(fs::path(f).filename().string());
  std::string text = "\n## Figures: captions and data\n\n";
  int n = 0;
  for (FigureKind k : all_figure_kinds()) {
    const std::string stem = file_stem(k);
    std::string links;
    for (const char* ext : {".png", ".pdf", ".svg"})
      if (files.count(stem + ext)) links += fmt::format("{}[{}]({}{})", links.empty() ? "" : ", ", ext + 1, stem, ext);
    if (links.empty()) continue;
    links += fmt::format(", [data (CSV)]({}.csv)", stem);
    text += fmt::format("**Figure {}: {}** ({}). {}\n\n", ++n, stem, links, caption(k));
  }
  if (n == 0) return;
  std::ofstream out(fs::path(dir) / "report.md", std::ios::app);
  out << text;
  if (!out) throw std::runtime_error("cannot append the captions to " + (fs::path(dir) / "report.md").string());
}

FitWithFigures fit_with_figures(const std::vector<std::string>& runs, const std::string& dir,
                                const analysis::AnalysisOptions& options, FigureSize size,
                                const std::vector<std::string>& extensions) {
  FitWithFigures out;
  out.report = analysis::read_and_analyze(runs, options);
  out.figures = write_all_figures(out.report, dir, size, extensions);
  analysis::write_fit_files(out.report, dir);
  append_captions(dir, out.figures);
  return out;
}

}  // namespace granular::figures
