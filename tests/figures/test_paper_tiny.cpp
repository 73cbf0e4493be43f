// `granular paper --scale tiny` end to end (label pipeline, runs in CI): the tiny plans
// (data/paper/tiny) run through the farm with the real `granular` binary, then the fit and
// the figures. Checks the report's structure, that each figure written is a PNG of the
// requested size, that kinds not written say why, and that a second run resumes (nothing left).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "figures/figure_kind.hpp"
#include "figures/paper.hpp"
#include "fixtures.hpp"
#include "png_image.hpp"

using namespace granular;
using namespace granular::figures;
namespace fs = std::filesystem;

TEST(PaperTiny, PlansRunsFitsAndDrawsThenResumes) {
  const std::string dir = analysis::synth::fresh_dir("paper_tiny");
  PaperOptions o;
  o.scale = "tiny";
  o.dir = dir;
  o.jobs = 2;
  o.executable = GRANULAR_BINARY;
  o.size = {400, 300};
  o.analysis.fit.bootstrap = 0;
  const PaperResult r = run_paper(o);
  ASSERT_EQ(r.farm_status, 0);
  ASSERT_TRUE(r.fitted);
  ASSERT_EQ(r.plans.size(), 2u);  // quasistatic, sweep
  std::size_t runs = 0;
  for (const auto& p : r.plans) runs += p.runs;
  EXPECT_EQ(runs, 2u * 3 * 2 + 2u * 3);

  std::ifstream jf(dir + "/fit.json");
  const auto j = nlohmann::json::parse(jf);
  for (const char* key : {"inputs", "options", "fits", "per_mu", "not_fitted"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["inputs"]["files"].size(), runs);
  std::ifstream mf(dir + "/report.md");
  std::stringstream md;
  md << mf.rdbuf();
  EXPECT_EQ(md.str().rfind("# Fit report", 0), 0u);

  // Every kind is either drawn (a PNG of the requested size, embedded in the report, and a
  // PDF and a CSV beside it) or skipped with a reason.
  EXPECT_EQ(r.figures.size(), 2 * (all_figure_kinds().size() - r.skipped.size()));  // PNG + PDF
  for (const auto& [kind, why] : r.skipped) EXPECT_FALSE(why.empty()) << kind;
  for (const auto& f : r.figures) {
    SCOPED_TRACE(f);
    if (fs::path(f).extension() != ".png") continue;
    const test::Image img = test::read_png(f);
    EXPECT_EQ(img.width, 400);
    EXPECT_EQ(img.height, 300);
    EXPECT_NE(md.str().find("](" + fs::path(f).filename().string() + ")"), std::string::npos);
    EXPECT_TRUE(fs::exists(fs::path(f).replace_extension(".pdf")));
    EXPECT_TRUE(fs::exists(fs::path(f).replace_extension(".csv")));
  }
  // The fitted critical fractions reach the figure: each phi_C / phi_S / phi_L of fit.json
  // is a point of the phase diagram's table with its error, at its mu.
  std::ifstream pf(dir + "/phase_diagram.csv");
  std::vector<std::string> phase;
  for (std::string line; std::getline(pf, line);) phase.push_back(line);
  std::size_t fitted = 0;
  for (const auto& row : j["per_mu"])
    for (const char* name : {"phi_C", "phi_S", "phi_L"})
      if (row.contains(name)) {
        ++fitted;
        const std::string tail = fmt::format(",{:.17g},\"area fraction phi\",1,{:.17g},{:.17g},", double(row["mu"]),
                                             double(row[name]["value"]), double(row[name]["stderr"]));
        bool found = false;
        for (const auto& l : phase) found |= l.find(std::string(",") + name + ",point,") != std::string::npos && l.find(tail) != std::string::npos;
        EXPECT_TRUE(found) << name << " at mu " << row["mu"] << " not drawn";
      }
  EXPECT_GE(fitted, 1u) << "the tiny scale fits no critical fraction";
  // Sweeps and QS runs exist, so these kinds must be there whatever the fits did.
  for (const char* stem : {"flow_curves", "jammed_fraction", "macroscopic_friction"})
    EXPECT_TRUE(fs::exists(dir + "/" + stem + ".png")) << stem;

  PaperOptions again = o;
  again.dry_run = true;
  const PaperResult resumed = run_paper(again);
  for (const auto& p : resumed.plans) EXPECT_EQ(p.done, p.runs) << p.plan;
  fs::remove_all(dir);
}

// The shipped mini and full plans (data/paper) parse and plan what the README and
// docs/VALIDATION.md say: mini 131 runs (100 QS, 27 sweeps, 4 hysteresis sweeps at mu = 2),
// its cost estimate within the 30 minutes on 2 cores; full 1365 runs at N = 4000.
TEST(PaperPlans, ShippedMiniAndFullPlanWhatTheDocsSay) {
  auto plan = [](const std::string& scale) {
    PaperOptions o;
    o.scale = scale;
    o.dir = analysis::synth::fresh_dir("paper_plans_" + scale);
    o.dry_run = true;
    const PaperResult r = run_paper(o);
    fs::remove_all(o.dir);
    return r;
  };
  const PaperResult mini = plan("mini");
  std::size_t runs = 0, hysteresis = 0;
  double core_hours = 0;
  for (const auto& p : mini.plans) {
    runs += p.runs;
    core_hours += p.core_hours;
    if (p.plan == "sweep-hysteresis") hysteresis = p.runs;
  }
  EXPECT_EQ(runs, 131u);
  EXPECT_EQ(hysteresis, 4u);
  EXPECT_LT(core_hours / 2, 0.5) << "mini must plan under 30 min on 2 cores";
  const PaperResult full = plan("full");
  runs = 0;
  for (const auto& p : full.plans) runs += p.runs;
  EXPECT_EQ(runs, 1365u);
}
