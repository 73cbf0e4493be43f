// The files beside each figure and the phase diagram's contour (issue 26):
// - every kind written as PNG, PDF and SVG is a valid file of the requested size;
// - the CSV beside it holds the numbers fit.json holds (read back from fit.json, not from
//   the FitReport the figure was drawn from);
// - the alpha = alpha_th contour of a planted hysteresis grid, whose mu columns measured
//   different phi, follows the planted boundary and ends on the grid's edge or closes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "figures/figures.hpp"
#include "planted_runs.hpp"
#include "png_image.hpp"

using namespace granular;
using namespace granular::figures;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The CSV's data rows as fields (quoted fields hold no commas but may hold spaces).
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      EXPECT_EQ(line, "panel,series,kind,line,x_quantity,x_unit,x,y_quantity,y_unit,y,y_error,z_quantity,z,z_error");
      continue;
    }
    std::vector<std::string> f;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.push_back(cell), cell.clear();
      else cell += c;
    }
    f.push_back(cell);
    EXPECT_EQ(f.size(), 14u) << line;
    rows.push_back(f);
  }
  return rows;
}
enum Col { kPanel, kSeries, kKind, kLine, kXq, kXu, kX, kYq, kYu, kY, kYerr, kZq, kZ, kZerr };

class FigureFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_dir_ = new std::string(analysis::synth::fresh_dir("figure_files_runs"));
    test::plant_runs(*runs_dir_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*runs_dir_);
    delete runs_dir_;
  }
  static std::string* runs_dir_;
};
std::string* FigureFiles::runs_dir_ = nullptr;

TEST_F(FigureFiles, EachKindIsAValidPngPdfAndSvgOfTheRequestedSize) {
  const std::string dir = analysis::synth::fresh_dir("figure_files_formats");
  analysis::AnalysisOptions o;
  o.fit.bootstrap = 0;
  const auto f = fit_with_figures({*runs_dir_}, dir, o, {500, 350}, {"png", "pdf", "svg"});
  EXPECT_EQ(f.figures.files.size(), 3 * all_figure_kinds().size());
  const std::regex media(R"(/MediaBox \[\s*0 0 (\d+(\.\d+)?) (\d+(\.\d+)?)\s*\])");
  const std::regex svg_size(R"(<svg[^>]*width="(\d+)(pt)?"[^>]*height="(\d+)(pt)?")");
  for (FigureKind k : all_figure_kinds()) {
    SCOPED_TRACE(cli_name(k));
    const std::string stem = dir + "/" + file_stem(k);
    const test::Image img = test::read_png(stem + ".png");
    EXPECT_EQ(img.width, 500);
    EXPECT_EQ(img.height, 350);
    const std::string pdf = slurp(stem + ".pdf");
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
    EXPECT_NE(pdf.find("%%EOF"), std::string::npos) << "truncated PDF";
    std::smatch m;
    ASSERT_TRUE(std::regex_search(pdf, m, media)) << "no page size in the PDF";
    EXPECT_NEAR(std::stod(m[1]), 500, 1);
    EXPECT_NEAR(std::stod(m[3]), 350, 1);
    const std::string svg = slurp(stem + ".svg");
    ASSERT_TRUE(std::regex_search(svg, m, svg_size)) << "no <svg width height>";
    EXPECT_EQ(std::stoi(m[1]), 500);
    EXPECT_EQ(std::stoi(m[3]), 350);
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << "truncated SVG";
    EXPECT_FALSE(read_csv(stem + ".csv").empty()) << "no table beside the figure";
  }
  // report.md gives every figure its caption, naming the paper's figure, and links its files.
  const std::string md = slurp(dir + "/report.md");
  for (FigureKind k : all_figure_kinds()) {
    EXPECT_NE(md.find(caption(k)), std::string::npos) << cli_name(k);
    EXPECT_NE(md.find("(" + file_stem(k) + ".pdf)"), std::string::npos) << cli_name(k);
    EXPECT_NE(md.find("(" + file_stem(k) + ".csv)"), std::string::npos) << cli_name(k);
    EXPECT_NE(caption(k).find("paper Fig"), std::string::npos) << cli_name(k);
  }
  fs::remove_all(dir);
}

TEST_F(FigureFiles, TablesHoldTheNumbersOfFitJson) {
  const std::string dir = analysis::synth::fresh_dir("figure_files_tables");
  analysis::AnalysisOptions o;
  o.fit.bootstrap = 0;
  fit_with_figures({*runs_dir_}, dir, o, {400, 300}, {"png"});
  std::ifstream jf(dir + "/fit.json");
  const auto j = nlohmann::json::parse(jf);

  // Phase diagram: phi_C, phi_S, phi_L at each mu with their errors, and every alpha cell.
  const auto phase = read_csv(dir + "/phase_diagram.csv");
  std::size_t matched = 0;
  for (const auto& row : j["per_mu"])
    for (const char* name : {"phi_C", "phi_S", "phi_L"}) {
      if (!row.contains(name)) continue;
      const double mu = row["mu"], value = row[name]["value"], err = row[name]["stderr"];
      int found = 0;
      for (const auto& r : phase)
        if (r[kSeries] == name && r[kKind] == "point" && std::stod(r[kX]) == mu) {
          ++found;
          EXPECT_DOUBLE_EQ(std::stod(r[kY]), value) << name << " mu " << mu;
          EXPECT_DOUBLE_EQ(std::stod(r[kYerr]), err) << name << " mu " << mu;
          EXPECT_EQ(r[kYq], "area fraction phi");
        }
      EXPECT_EQ(found, 1) << name << " at mu " << mu;
      matched += found;
    }
  EXPECT_GE(matched, 4u);
  std::size_t cells = 0;
  for (const auto& h : j["hysteresis"]) {
    int found = 0;
    for (const auto& r : phase)
      if (r[kKind] == "cell" && std::stod(r[kX]) == double(h["mu"]) && std::stod(r[kY]) == double(h["phi"])) {
        ++found;
        EXPECT_EQ(r[kZq], "alpha");
        EXPECT_DOUBLE_EQ(std::stod(r[kZ]), double(h["alpha"]["value"]));
        EXPECT_DOUBLE_EQ(std::stod(r[kZerr]), double(h["alpha"]["stderr"]));
      }
    EXPECT_EQ(found, 1);
    cells += found;
  }
  EXPECT_EQ(cells, j["hysteresis"].size());
  EXPECT_GT(cells, 0u);

  // Flow curves: every point of fit.json's flow curves, S with its error, at its rate, once,
  // with the units of docs/MODEL.md section 1.
  const auto flow = read_csv(dir + "/flow_curves.csv");
  std::size_t points = 0, drawn = 0;
  for (const auto& r : flow) drawn += r[kKind] == "point";
  for (const auto& c : j["flow_curves"])
    for (const auto& p : c["points"]) {
      ++points;
      int found = 0;
      for (const auto& r : flow)
        if (r[kKind] == "point" && r[kPanel] == "mu = " + fmt::format("{:g}", double(c["mu"])) &&
            std::stod(r[kX]) == double(p["rate"]) && std::stod(r[kY]) == double(p["S"]["value"]) &&
            r[kSeries].find(fmt::format("phi={:g} ", double(c["phi"]))) == 0) {
          ++found;
          EXPECT_DOUBLE_EQ(std::stod(r[kYerr]), double(p["S"]["stderr"]));
          EXPECT_EQ(r[kXu], "sqrt(k_n/m)");
          EXPECT_EQ(r[kYu], "k_n/sigma_0");
        }
      EXPECT_EQ(found, 1) << "mu " << c["mu"] << " phi " << c["phi"] << " rate " << p["rate"];
    }
  EXPECT_EQ(drawn, points);
  EXPECT_GT(points, 50u);

  // Jammed fraction: f at every phi of every mu.
  const auto jam = read_csv(dir + "/jammed_fraction.csv");
  for (const auto& fit : j["fits"]["jammed_fraction"])
    for (const auto& p : fit["points"]) {
      int found = 0;
      for (const auto& r : jam)
        if (r[kKind] == "point" && r[kSeries] == fmt::format("mu={:g} f", double(fit["mu"])) &&
            std::stod(r[kX]) == double(p["phi"])) {
          ++found;
          EXPECT_DOUBLE_EQ(std::stod(r[kY]), double(p["f"]));
        }
      EXPECT_EQ(found, 1);
    }

  // Solid collapse: x = phi - phi_S(mu), y = S / A(mu) (left panel) and P (right), computed
  // here from fit.json's points and per-mu parameters, so swapped axes or a wrong scaling fail.
  const auto solid = read_csv(dir + "/solid_collapse.csv");
  const auto& sc = j["fits"]["solid_collapse"];
  ASSERT_TRUE(sc.contains("points"));
  std::size_t solid_points = 0;
  for (const auto& p : sc["points"]) {
    const nlohmann::json* m = nullptr;
    for (const auto& e : sc["per_mu"])
      if (e["mu"] == p["mu"]) m = &e;
    ASSERT_NE(m, nullptr);
    const double A = m->contains("A") ? double((*m)["A"]["value"]) : 1.0;
    const double x = double(p["phi"]) - double((*m)["phi_S"]["value"]);
    for (bool S : {true, false}) {
      const double y = S ? double(p["S"]["value"]) / A : double(p["P"]["value"]);
      const double e = S ? double(p["S"]["stderr"]) / A : double(p["P"]["stderr"]);
      int found = 0;
      for (const auto& r : solid)
        if (r[kKind] == "point" && r[kPanel] == (S ? "solid branch: S / A" : "solid branch: P") &&
            std::abs(std::stod(r[kX]) - x) < 1e-12 && std::abs(std::stod(r[kY]) / y - 1) < 1e-12) {
          ++found;
          EXPECT_NEAR(std::stod(r[kYerr]), e, 1e-12 * y);
          EXPECT_EQ(r[kXq], "phi - phi_S(mu)");
        }
      EXPECT_EQ(found, 1) << "solid point mu " << p["mu"] << " phi " << p["phi"] << (S ? " S/A" : " P");
      ++solid_points;
    }
  }
  EXPECT_GT(solid_points, 8u);

  // Low-shear limits: S of each method at each (mu, phi); macroscopic friction: S / P.
  const auto low = read_csv(dir + "/low_shear_limits.csv");
  for (const auto& l : j["low_shear_limits"])
    for (const char* method : {"SL", "QS", "SC"}) {
      if (!l.contains(method)) continue;
      int found = 0;
      for (const auto& r : low)
        if (r[kSeries] == method && std::stod(r[kX]) == double(l["phi"]) &&
            r[kPanel] == fmt::format("mu = {:g}", double(l["mu"])) && std::stod(r[kY]) == double(l[method]["S"]["value"]))
          ++found;
      EXPECT_EQ(found, 1) << method << " at mu " << l["mu"] << " phi " << l["phi"];
    }
  const auto friction = read_csv(dir + "/macroscopic_friction.csv");
  for (const auto& f : j["macroscopic_friction"]) {
    int found = 0;
    const std::string series = fmt::format("mu={:g} {}", double(f["mu"]), std::string(f["branch"]) == "liquid" ? "liquid" : "solid");
    for (const auto& r : friction)
      if (r[kKind] == "point" && r[kSeries] == series && std::stod(r[kX]) == double(f["phi"]) &&
          std::stod(r[kY]) == double(f["S_over_P"]["value"]))
        ++found;
    EXPECT_EQ(found, 1) << series << " phi " << f["phi"];
  }
  fs::remove_all(dir);
}

// A planted alpha(mu, phi) = 0.3 - 15 |phi - c(mu)|, c = 0.80 + 0.01 mu: the region alpha > 0.1
// is the band |phi - c(mu)| < 0.2 / 15 between two straight lines. Each mu column measured its
// own phi (staggered), as the sweeps of a run set do.
std::vector<analysis::HysteresisArea> planted_band() {
  std::vector<analysis::HysteresisArea> areas;
  for (int i = 0; i <= 4; ++i) {
    const double mu = 0.5 * i;
    for (int k = 0; k <= 8; ++k) {
      analysis::HysteresisArea h;
      h.mu = mu;
      h.phi = 0.77 + 0.0021 * i + 0.01 * k;
      h.alpha = {0.3 - 15 * std::abs(h.phi - 0.80 - 0.01 * mu), 0.01};
      h.hysteretic = h.alpha.value > 0.1;
      areas.push_back(h);
    }
  }
  return areas;
}

TEST(PhaseDiagramContour, FollowsThePlantedBoundaryAndEndsOnTheGridEdge) {
  const std::string dir = analysis::synth::fresh_dir("phase_contour");
  FitReport r;
  r.options.alpha_threshold = 0.1;
  r.hysteresis = planted_band();
  write_figure(FigureKind::phase_diagram, r, dir + "/phase.png", {600, 450});
  std::map<int, std::vector<std::pair<double, double>>> lines;
  for (const auto& row : read_csv(dir + "/phase.csv"))
    if (row[kKind] == "contour") lines[std::stoi(row[kLine])].push_back({std::stod(row[kX]), std::stod(row[kY])});
  ASSERT_FALSE(lines.empty()) << "no contour drawn";
  const double half_width = 0.2 / 15;
  double mu_lo = 1e9, mu_hi = -1e9, phi_lo = 1e9, phi_hi = -1e9;
  for (const auto& h : r.hysteresis)
    mu_lo = std::min(mu_lo, h.mu), mu_hi = std::max(mu_hi, h.mu), phi_lo = std::min(phi_lo, h.phi),
    phi_hi = std::max(phi_hi, h.phi);
  double covered_lo = 0, covered_hi = 0;  // the mu span the lower and upper boundaries cover
  for (const auto& [id, pts] : lines) {
    SCOPED_TRACE("contour line " + std::to_string(id));
    ASSERT_GE(pts.size(), 2u);
    double lo = 1e9, hi = -1e9;
    for (const auto& [mu, phi] : pts) {
      // Every vertex drawn lies on one of the two planted boundaries.
      const double off = std::abs(std::abs(phi - 0.80 - 0.01 * mu) - half_width);
      EXPECT_LT(off, 1.5e-3) << "vertex (" << mu << ", " << phi << ") off the boundary";
      lo = std::min(lo, mu), hi = std::max(hi, mu);
    }
    const bool upper = pts.front().second > 0.80 + 0.01 * pts.front().first;
    (upper ? covered_hi : covered_lo) += hi - lo;
    // Closed, or both ends on the edge of the grid.
    auto on_edge = [&](const std::pair<double, double>& p) {
      return std::abs(p.first - mu_lo) < 1e-9 || std::abs(p.first - mu_hi) < 1e-9 || p.second <= phi_lo + 0.011 ||
             p.second >= phi_hi - 0.011;
    };
    const bool closed = std::hypot(pts.front().first - pts.back().first, pts.front().second - pts.back().second) < 1e-9;
    EXPECT_TRUE(closed || (on_edge(pts.front()) && on_edge(pts.back())))
        << "line ends inside the grid at (" << pts.front().first << ", " << pts.front().second << ") / ("
        << pts.back().first << ", " << pts.back().second << ")";
  }
  // Both boundaries run across the whole mu range measured.
  EXPECT_NEAR(covered_lo, mu_hi - mu_lo, 1e-6);
  EXPECT_NEAR(covered_hi, mu_hi - mu_lo, 1e-6);
  fs::remove_all(dir);
}

TEST(PhaseDiagramContour, GridInterpolatesEachColumnBetweenItsOwnPhi) {
  // Independent of PLplot: the grid value at a phi one column did not measure is the planted
  // value there (the band is linear between measured phi), never 0.
  const auto areas = planted_band();
  const PhaseGrid g = phase_grid(areas);
  ASSERT_EQ(g.mu.size(), 5u);
  ASSERT_EQ(g.phi.size(), 45u);
  for (std::size_t i = 0; i < g.mu.size(); ++i)
    for (std::size_t j = 0; j < g.phi.size(); ++j) {
      const double lo = 0.77 + 0.0021 * i, hi = lo + 0.08, phi = std::clamp(g.phi[j], lo, hi);
      const double c = 0.80 + 0.01 * g.mu[i];
      // Exact unless the nearest measured phi straddle the tent's peak.
      if (std::abs(phi - c) < 0.011) continue;
      EXPECT_NEAR(g.alpha[i][j], 0.3 - 15 * std::abs(phi - c), 1e-9) << "mu " << g.mu[i] << " phi " << g.phi[j];
    }
}

}  // namespace
