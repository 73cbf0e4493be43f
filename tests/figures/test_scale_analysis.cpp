// A scale's analysis.toml sets the analysis thresholds of `granular paper`; the command line
// wins; a bad file stops the pipeline before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "figures/paper.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {
fs::path scale_with(const std::string& name, const std::string& analysis_toml) {
  const fs::path root = fs::temp_directory_path() / ("granular_scale_" + name);
  fs::remove_all(root);
  fs::create_directories(root / "s");
  if (!analysis_toml.empty()) std::ofstream(root / "s" / "analysis.toml") << analysis_toml;
  return root;
}
}  // namespace

TEST(ScaleAnalysis, FileSetsThresholdsAndTheCommandLineWins) {
  const fs::path root = scale_with("set", "s_threshold = 3e-7\nalpha_threshold = 0.2\n");
  analysis::AnalysisOptions a;
  figures::apply_scale_analysis(root.string(), "s", a, false);
  EXPECT_EQ(a.s_threshold, 3e-7);
  EXPECT_EQ(a.alpha_threshold, 0.2);
  analysis::AnalysisOptions b;
  b.s_threshold = 5e-7;  // as --s-threshold 5e-7 would set it
  figures::apply_scale_analysis(root.string(), "s", b, true);
  EXPECT_EQ(b.s_threshold, 5e-7);
  EXPECT_EQ(b.alpha_threshold, 0.2);
  fs::remove_all(root);
}

TEST(ScaleAnalysis, NoFileKeepsThePapersThresholds) {
  const fs::path root = scale_with("none", "");
  analysis::AnalysisOptions a;
  figures::apply_scale_analysis(root.string(), "s", a, false);
  EXPECT_EQ(a.s_threshold, 1e-7);
  EXPECT_EQ(a.alpha_threshold, 0.1);
  fs::remove_all(root);
}

TEST(ScaleAnalysis, UnknownKeyOrBadValueIsRejectedNamingTheFile) {
  for (const std::string bad : {"s_treshold = 3e-7\n", "s_threshold = -1\n", "s_threshold = \"big\"\n", "s_threshold = \n"}) {
    const fs::path root = scale_with("bad", bad);
    analysis::AnalysisOptions a;
    try {
      figures::apply_scale_analysis(root.string(), "s", a, false);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("analysis.toml"), std::string::npos) << e.what();
    }
    EXPECT_EQ(a.s_threshold, 1e-7) << bad;
    fs::remove_all(root);
  }
}

// The mini scale ships an S_th above its measured unjammed floor (data/paper/mini/analysis.toml).
TEST(ScaleAnalysis, MiniScaleRaisesSThresholdAboveTheMeasuredFloor) {
  analysis::AnalysisOptions a;
  figures::apply_scale_analysis(figures::default_plans_root(), "mini", a, false);
  EXPECT_GT(a.s_threshold, 1.9e-7);
  EXPECT_LT(a.s_threshold, 1e-6);
}
