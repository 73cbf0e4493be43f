// Every figure kind drawn from a planted run set written as the simulator writes it: the file
// must be a decodable image of the requested size with the data series drawn in it, the
// formats follow the extension, kinds without data refuse, and report.md embeds the figures.
#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "figures/figures.hpp"
#include "planted_runs.hpp"
#include "png_image.hpp"

using namespace granular;
using namespace granular::figures;
namespace fs = std::filesystem;

namespace {

class Figures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_dir_ = new std::string(analysis::synth::fresh_dir("figures_runs"));
    test::plant_runs(*runs_dir_);
    analysis::AnalysisOptions o;
    o.fit.bootstrap = 0;
    report_ = new FitReport(analysis::analyze(analysis::read_run_set({*runs_dir_}), o));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*runs_dir_);
    delete runs_dir_;
    delete report_;
  }
  static std::string* runs_dir_;
  static FitReport* report_;
};
std::string* Figures::runs_dir_ = nullptr;
FitReport* Figures::report_ = nullptr;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(Figures, PlantedRunSetFeedsEveryKind) {
  // The fixture must exercise every figure: otherwise the tests below prove nothing.
  ASSERT_FALSE(report_->flow_curves.empty());
  ASSERT_EQ(report_->jammed.size(), 2u);
  ASSERT_FALSE(report_->solid.failure) << *report_->solid.failure;
  ASSERT_TRUE(report_->solid.zeta);
  ASSERT_FALSE(report_->liquid.failure) << *report_->liquid.failure;
  ASSERT_FALSE(report_->hysteresis.empty());
  ASSERT_FALSE(report_->low_shear.empty());
  ASSERT_FALSE(report_->friction.empty());
}

TEST_F(Figures, EachKindIsAPngOfTheRequestedSizeWithItsDataDrawn) {
  const std::string dir = analysis::synth::fresh_dir("figures_png");
  for (FigureKind k : all_figure_kinds()) {
    SCOPED_TRACE(cli_name(k));
    const std::string path = dir + "/" + file_stem(k) + ".png";
    write_figure(k, *report_, path, {640, 480});
    const test::Image img = test::read_png(path);
    EXPECT_EQ(img.width, 640);
    EXPECT_EQ(img.height, 480);
    const std::size_t pixels = std::size_t(img.width) * img.height;
    const std::size_t white = img.count(255, 255, 255, 8);
    EXPECT_GT(pixels - white, pixels / 50) << "almost blank";
    EXPECT_GT(white, pixels / 4) << "no white background";
    // The data are drawn in colour (Okabe-Ito or viridis): some pixels far from any grey.
    EXPECT_GT(img.count_coloured(60), 30u) << "no data series drawn in colour";
  }
  fs::remove_all(dir);
}

TEST_F(Figures, SizeAndFormatFollowTheRequest) {
  const std::string dir = analysis::synth::fresh_dir("figures_formats");
  write_figure(FigureKind::flow_curves, *report_, dir + "/small.png", {320, 200});
  const test::Image img = test::read_png(dir + "/small.png");
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);
  write_figure(FigureKind::phase_diagram, *report_, dir + "/p.pdf", {400, 300});
  EXPECT_EQ(slurp(dir + "/p.pdf").rfind("%PDF", 0), 0u);
  write_figure(FigureKind::jammed_fraction, *report_, dir + "/j.svg", {400, 300});
  const std::string svg = slurp(dir + "/j.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"400"), std::string::npos);
  EXPECT_THROW(write_figure(FigureKind::friction, *report_, dir + "/f.jpg", {400, 300}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir + "/f.jpg"));
  fs::remove_all(dir);
}

TEST_F(Figures, ReportEmbedsTheFiguresWrittenBesideIt) {
  const std::string dir = analysis::synth::fresh_dir("figures_report");
  const WrittenFigures w = write_all_figures(*report_, dir, {480, 360}, {"png"});
  EXPECT_EQ(w.files.size(), all_figure_kinds().size());
  EXPECT_TRUE(w.skipped.empty());
  analysis::AnalysisOptions o;
  o.fit.bootstrap = 0;
  analysis::run_fit({*runs_dir_}, dir, o);
  const std::string md = slurp(dir + "/report.md");
  for (FigureKind k : all_figure_kinds()) {
    const std::string f = file_stem(k) + ".png";
    EXPECT_NE(md.find("](" + f + ")"), std::string::npos) << f << " not embedded";
  }
  fs::remove_all(dir);
  // For looking at the figures (docs/FIGURES.md): GRANULAR_FIGURES_KEEP=DIR keeps a copy of each.
  if (const char* keep = std::getenv("GRANULAR_FIGURES_KEEP")) {
    write_all_figures(*report_, keep, {800, 600});
    write_figure(FigureKind::phase_diagram, *report_, std::string(keep) + "/phase_diagram.pdf", {560, 420});
    write_figure(FigureKind::flow_curves, *report_, std::string(keep) + "/flow_curves.svg", {560, 420});
  }
}

// What `granular fit` does: one read, every figure, then report.md embedding each of them,
// with the same numbers as the fit without figures.
TEST_F(Figures, FitWithFiguresDrawsAndEmbedsEveryKind) {
  const std::string dir = analysis::synth::fresh_dir("figures_fit");
  analysis::AnalysisOptions o;
  o.fit.bootstrap = 0;
  const FitWithFigures f = fit_with_figures({*runs_dir_}, dir, o, {400, 300});
  EXPECT_EQ(f.figures.files.size(), 2 * all_figure_kinds().size());  // PNG and PDF
  const std::string md = slurp(dir + "/report.md");
  for (FigureKind k : all_figure_kinds()) {
    const std::string png = file_stem(k) + ".png";
    EXPECT_EQ(test::read_png(dir + "/" + png).width, 400) << png;
    EXPECT_NE(md.find("](" + png + ")"), std::string::npos) << png << " not embedded";
  }
  ASSERT_EQ(f.report.per_mu.size(), report_->per_mu.size());
  for (std::size_t i = 0; i < f.report.per_mu.size(); ++i) {
    ASSERT_EQ(bool(f.report.per_mu[i].phi_S), bool(report_->per_mu[i].phi_S));
    // Two fits of one data set agree to round-off, not bit for bit: the fit's iterations
    // depend on heap addresses at the last bits (ASLR; identical under `setarch -R`).
    if (f.report.per_mu[i].phi_S) {
      EXPECT_NEAR(f.report.per_mu[i].phi_S->value, report_->per_mu[i].phi_S->value,
                  1e-9 * std::fabs(report_->per_mu[i].phi_S->value));
    }
  }
  fs::remove_all(dir);
}

// A figure left from an earlier fit whose data the new fit lacks is removed, not embedded.
TEST(FiguresWithoutData, StaleFigureOfAnEarlierFitIsRemoved) {
  const std::string dir = analysis::synth::fresh_dir("figures_stale");
  const std::string old = dir + "/" + file_stem(FigureKind::phase_diagram) + ".png";
  std::ofstream(old) << "an older figure";
  FitReport empty;
  empty.solid.failure = "no points";
  empty.liquid.failure = "no points";
  write_all_figures(empty, dir);
  EXPECT_FALSE(fs::exists(old));
  fs::remove_all(dir);
}

TEST(FiguresWithoutData, EveryKindRefusesAnEmptyReport) {
  const std::string dir = analysis::synth::fresh_dir("figures_empty");
  FitReport empty;
  empty.solid.failure = "no points";
  empty.liquid.failure = "no points";
  for (FigureKind k : all_figure_kinds()) {
    SCOPED_TRACE(cli_name(k));
    EXPECT_THROW(write_figure(k, empty, dir + "/x.png", {300, 200}), NoFigureData);
  }
  const WrittenFigures w = write_all_figures(empty, dir);
  EXPECT_TRUE(w.files.empty());
  EXPECT_EQ(w.skipped.size(), all_figure_kinds().size());
  fs::remove_all(dir);
}

}  // namespace
