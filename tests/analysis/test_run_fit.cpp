// `granular fit` end to end through its library entry point: run files written with
// h5md::Writer from planted parameters, fitted, and fit.json / report.md checked.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "analysis/run_fit.hpp"
#include "fixtures.hpp"

using namespace granular;
using namespace granular::analysis;
using nlohmann::json;

namespace {

struct Truth {
  std::vector<double> mu = {0.0, 2.0};
  std::vector<double> phi_C = {0.843, 0.795}, width = {0.003, 0.003};
  // A in the paper's printed convention, S / A = Pi_S: friction raises S / P, so A(2) > 1 and
  // the caption's 0.3 is 1/A (docs/MODEL.md 6).
  std::vector<double> phi_S = {0.843, 0.780}, A = {1.0, 1.0 / 0.3}, Z_c = {4.0, 3.1};
  std::vector<double> phi_L = {0.848, 0.810}, B_S = {1.0, 4.0}, B_P = {1.0, 2.0};
  double c_S = 0.08, c_P = 0.35, d = 3.0, C_S = 2e-3, C_P = 6e-3;
  int qs_samples = 8;  // per area fraction
  std::vector<std::vector<double>> sweep_phi = {{0.820, 0.826, 0.832, 0.838, 0.842, 0.847, 0.85, 0.86, 0.87},
                                                {0.760, 0.770, 0.775, 0.785, 0.79, 0.80, 0.82, 0.84}};
};

// The sweep of one (mu, phi): decreasing process (solid branch) then increasing (liquid).
// phi_S(0) = phi_C(0) as in the paper. Solid branch: a yield stress S = A c_S x, P = c_P x, Z = Z_c + d x^(1/2) for x = phi - phi_S > 0;
// liquid branch: Bagnold flow for phi < phi_C; elsewhere both branches coincide.
std::vector<synth::SweepRow> sweep(const Truth& t, std::size_t m, double phi, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double rel = 0.01;
  std::vector<synth::SweepRow> rows;
  for (int branch : {0, 1}) {
    for (int k = 0; k <= 4; ++k) {
      const int kk = branch == 0 ? k : 4 - k;
      const double rate = 5e-4 * std::pow(10.0, -0.5 * kk);
      const bool jammed = branch == 0 ? phi > t.phi_S[m] : phi > t.phi_C[m];
      double S, P, Z;
      if (jammed) {
        const double x = phi - t.phi_S[m];
        S = t.A[m] * t.c_S * x, P = t.c_P * x, Z = t.Z_c[m] + t.d * std::sqrt(x);
      } else {
        const double scale = rate * rate * std::pow(t.phi_L[m] - phi, -4.0);
        S = t.B_S[m] * t.C_S * scale, P = t.B_P[m] * t.C_P * scale, Z = 2.5;
      }
      S *= std::exp(rel * g(rng)), P *= std::exp(rel * g(rng)), Z += 0.01 * g(rng);
      rows.push_back({branch, rate, S, rel * S, P, rel * P, Z, 0.01});
    }
  }
  return rows;
}

std::string fmt_name(const char* kind, double mu, double phi, int s) {
  std::ostringstream o;
  o << "/" << kind << "/mu" << mu << "_phi" << phi << "_s" << s << ".h5";
  return o.str();
}

// Where the planted runs go: files (as the simulator writes them) or straight into a RunSet.
struct Sink {
  std::function<void(const std::string&, const h5md::FileHeader&, const std::vector<synth::SweepRow>&)> sweep;
  std::function<void(const std::string&, const h5md::FileHeader&, const std::map<std::string, double>&)> summary;
};

void plant_run_set(const std::string& dir, const Truth& t, unsigned seed, const Sink& out) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t m = 0; m < t.mu.size(); ++m) {
    for (double phi : t.sweep_phi[m])
      out.sweep(dir + fmt_name("sweep", t.mu[m], phi, 0), synth::run_header(t.mu[m], phi, "sweep", 5e-4),
                               sweep(t, m, phi, rng));
    for (int k = 0; k < 7; ++k) {
      const double phi = t.phi_C[m] + 0.001 + 0.002 * (k - 3);
      const double F = 0.5 * (1 + std::erf((phi - t.phi_C[m]) / (t.width[m] * M_SQRT2)));
      for (int s = 0; s < t.qs_samples; ++s) {
        const double S = u(rng) < F ? 2e-5 : 3e-9;
        out.summary(dir + fmt_name("qs", t.mu[m], phi, s), synth::run_header(t.mu[m], phi, "quasistatic", 0, s),
                                   synth::summary(S, 0.01 * S, 1e-3, 1e-5));
      }
    }
  }
  out.summary(dir + "/sl_2.0_0.800.h5", synth::run_header(2.0, 0.80, "sllod", 5e-6),
                             synth::summary(6e-4, 6e-6, 7e-3, 7e-5));
  out.summary(dir + "/sc_2.0_0.800.h5", synth::run_header(2.0, 0.80, "stress", 0),
                             synth::summary(1e-7, 1e-9, 6.9e-3, 7e-5));
}

Sink file_sink() { return {synth::write_sweep_run, synth::write_summary_run}; }

// The same runs without files, for the tests of analyze() alone.
RunSet in_memory_run_set(const Truth& t, unsigned seed) {
  RunSet set;
  auto point = [](const h5md::FileHeader& h) {
    StatePoint p;
    p.mu = h.run_numbers.at("mu"), p.phi = h.run_numbers.at("phi"), p.N = h.run_numbers.at("N");
    p.rate = h.run_numbers.at("shear_rate");
    return p;
  };
  Sink memory{[&](const std::string& f, const h5md::FileHeader& h, const std::vector<synth::SweepRow>& rows) {
                for (const auto& r : rows) {
                  StatePoint p = point(h);
                  p.method = Method::sweep, p.branch = r.branch == 0 ? Branch::solid : Branch::liquid, p.rate = r.rate;
                  p.S = {r.S, r.S_err}, p.P = {r.P, r.P_err}, p.Z = {r.Z, r.Z_err}, p.file = f;
                  set.points.push_back(p);
                }
                set.files.push_back(f);
              },
              [&](const std::string& f, const h5md::FileHeader& h, const std::map<std::string, double>& m) {
                const std::string protocol = h.run_strings.at("protocol");
                if (protocol == "quasistatic") {
                  QsSample q;
                  q.mu = h.run_numbers.at("mu"), q.phi = h.run_numbers.at("phi"), q.S = {m.at("S_mean"), m.at("S_err")};
                  q.P = {m.at("P_mean"), m.at("P_err")}, q.file = f;
                  set.qs.push_back(q);
                } else {
                  StatePoint p = point(h);
                  p.method = protocol == "sllod" ? Method::sllod : Method::stress;
                  p.S = {m.at("S_mean"), m.at("S_err")}, p.P = {m.at("P_mean"), m.at("P_err")}, p.file = f;
                  set.points.push_back(p);
                }
                set.files.push_back(f);
              }};
  plant_run_set("", t, seed, memory);
  return set;
}

double pull(const json& e, double truth) { return std::abs(e["value"].get<double>() - truth) / e["stderr"].get<double>(); }

}  // namespace

class RunFit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_dir = synth::fresh_dir("fit_runs");
    std::filesystem::create_directories(runs_dir + "/sweep");
    std::filesystem::create_directories(runs_dir + "/qs");
    Truth t;
    t.qs_samples = 4;  // fewer files: each atomic commit costs an fsync
    plant_run_set(runs_dir, t, 61, file_sink());
  }
  static AnalysisOptions options() {
    AnalysisOptions o;
    o.fit.bootstrap = 30;
    return o;
  }
  static inline std::string runs_dir;
};

TEST_F(RunFit, WritesFitJsonWithThePlantedNumbersWithinThreeErrors) {
  const std::string out = synth::fresh_dir("fit_report");
  { std::ofstream(out + "/flow_curves.png") << "png"; }  // a figure from the plotting issue
  auto report = run_fit({runs_dir}, out, options());
  EXPECT_TRUE(report.skipped.empty());
  std::ifstream in(out + "/fit.json");
  ASSERT_TRUE(in);
  json j = json::parse(in);
  Truth t;
  ASSERT_EQ(j["per_mu"].size(), 2u);
  for (std::size_t m = 0; m < 2; ++m) {
    const json& e = j["per_mu"][m];
    EXPECT_EQ(e["mu"].get<double>(), t.mu[m]);
    for (const char* q : {"phi_C", "phi_S", "phi_L", "A", "B", "Z_c"}) ASSERT_TRUE(e.contains(q)) << q << " at mu " << t.mu[m];
    EXPECT_LT(pull(e["phi_C"], t.phi_C[m]), 3.0) << e["phi_C"];
    EXPECT_LT(pull(e["phi_S"], t.phi_S[m]), 3.0) << e["phi_S"];
    EXPECT_LT(pull(e["phi_L"], t.phi_L[m]), 3.0) << e["phi_L"];
    EXPECT_LT(pull(e["Z_c"], t.Z_c[m]), 3.0) << e["Z_c"];
    if (m == 1) {
      EXPECT_LT(pull(e["A"], t.A[1]), 3.0) << e["A"];
      EXPECT_LT(pull(e["B"], t.B_S[1]), 3.0) << e["B"];
      // The caption's convention and the consistency checks from the data (docs/MODEL.md 6).
      EXPECT_LT(pull(e["inverse_A"], 0.3), 3.0) << e["inverse_A"];
      EXPECT_LT(pull(e["A_from_S_over_P"], t.A[1]), 3.0) << e["A_from_S_over_P"];
      EXPECT_LT(pull(e["inverse_B"], 0.25), 3.0) << e["inverse_B"];
      EXPECT_LT(pull(e["B_over_B_P"], t.B_S[1] / t.B_P[1]), 3.0) << e["B_over_B_P"];
      EXPECT_LT(pull(e["B_over_B_P_from_S_over_P"], t.B_S[1] / t.B_P[1]), 3.0) << e["B_over_B_P_from_S_over_P"];
    } else {
      EXPECT_TRUE(e["A"]["fixed"].get<bool>());  // the normalisation A(0) = 1
    }
    EXPECT_GT(e["phi_C"]["stderr"].get<double>(), 0.0);
    EXPECT_TRUE(e["phi_C"].contains("bootstrap_stderr"));
  }
  EXPECT_LT(pull(j["beta"], 1.0), 3.0) << j["beta"];
  EXPECT_LT(pull(j["zeta"], 0.5), 3.0) << j["zeta"];
  EXPECT_LT(pull(j["lambda"], 4.0), 3.0) << j["lambda"];
  // Fixed-exponent fits beside the free ones, with chi2 and the collapse quality.
  EXPECT_TRUE(j["fits"]["solid_collapse_fixed_exponents"]["beta"]["fixed"].get<bool>());
  EXPECT_EQ(j["fits"]["liquid_collapse_fixed_exponent"]["lambda"]["value"].get<double>(), 4.0);
  EXPECT_LT(j["fits"]["solid_collapse"]["quality"]["reduced_chi2"].get<double>(), 2.0);
  EXPECT_EQ(j["fits"]["solid_collapse"]["collapse_quality"]["S"]["measure"], "Houdayer-Hartmann");
  EXPECT_EQ(j["fits"]["solid_collapse"]["points"].size(), 9u);  // jammed solid-branch phi: 4 at mu = 0, 5 at mu = 2
  // Hysteresis: a loop where the solid branch is jammed and the liquid one flows, none below phi_S.
  bool loop = false, none = false;
  for (const auto& h : j["hysteresis"]) {
    if (h["mu"] == 2.0 && h["phi"] == 0.785) loop = h["hysteretic"].get<bool>() && h["alpha"]["value"].get<double>() > 1.0;
    if (h["mu"] == 2.0 && h["phi"] == 0.76) none = std::abs(h["alpha"]["value"].get<double>()) < 3 * h["alpha"]["stderr"].get<double>();
  }
  EXPECT_TRUE(loop);
  EXPECT_TRUE(none);
  // Low-shear limits by SL, QS and SC at (mu, phi) = (2, 0.8), each with its planted value
  // (the QS samples' phi is computed, 0.795 + 0.005, and must still meet the others' 0.8).
  const json* l8 = nullptr;
  for (const auto& l : j["low_shear_limits"])
    if (l["mu"] == 2.0 && std::abs(l["phi"].get<double>() - 0.8) < 1e-9) l8 = &l;
  ASSERT_TRUE(l8);
  for (const char* m : {"SL", "QS", "SC"}) ASSERT_TRUE(l8->contains(m)) << m << " missing at (2, 0.8): " << *l8;
  EXPECT_DOUBLE_EQ((*l8)["SL"]["S"]["value"].get<double>(), 6e-4);
  EXPECT_DOUBLE_EQ((*l8)["SL"]["rate"].get<double>(), 5e-6);
  EXPECT_DOUBLE_EQ((*l8)["SC"]["S"]["value"].get<double>(), 1e-7);
  EXPECT_EQ((*l8)["QS"]["runs"].get<int>(), 4);  // t.qs_samples of this fixture
  const double qsS = (*l8)["QS"]["S"]["value"].get<double>();  // mean of samples at 2e-5 (jammed) or 3e-9
  EXPECT_TRUE(qsS >= 3e-9 - 1e-15 && qsS <= 2e-5 + 1e-12) << qsS;
  EXPECT_NEAR((*l8)["QS"]["P"]["value"].get<double>(), 1e-3, 1e-12);
  EXPECT_FALSE(j["macroscopic_friction"].empty());

  std::ifstream md(out + "/report.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| mu | phi_C | phi_S | phi_L | A | B (S) | B (P) | Z_c |"), std::string::npos);
  EXPECT_NE(text.str().find("![flow_curves.png](flow_curves.png)"), std::string::npos);
  EXPECT_EQ(text.str().find("jammed_fraction.png"), std::string::npos);  // absent figures are not linked
}

TEST(Analyze, TieHoldsPhiS0AtPhiC0) {
  AnalysisOptions o;
  o.fit.bootstrap = 0;
  o.tie_phi_S0 = true;
  auto r = analyze(in_memory_run_set(Truth{}, 61), o);
  ASSERT_TRUE(r.per_mu[0].phi_S && r.per_mu[0].phi_C);
  EXPECT_TRUE(r.per_mu[0].phi_S->fixed);
  EXPECT_EQ(r.per_mu[0].phi_S->value, r.per_mu[0].phi_C->value);
}

TEST(Analyze, AHigherThresholdMovesNothingWhenTheGapIsWide) {
  AnalysisOptions o;
  o.fit.bootstrap = 0;
  const RunSet runs = in_memory_run_set(Truth{}, 61);
  auto a = analyze(runs, o);
  o.s_threshold = 1e-6;  // jammed samples carry 2e-5, unjammed 3e-9: the same f either way
  auto b = analyze(runs, o);
  ASSERT_TRUE(a.per_mu[1].phi_C && b.per_mu[1].phi_C);
  EXPECT_EQ(a.per_mu[1].phi_C->value, b.per_mu[1].phi_C->value);
  o.s_threshold = 1e-4;  // above every sample: all below threshold
  auto c = analyze(runs, o);
  EXPECT_FALSE(c.per_mu[1].phi_C);
}

TEST(RunFitDegenerate, AllBelowThresholdAndOneMuGiveReasonsNotNumbers) {
  const std::string runs = synth::fresh_dir("fit_degenerate");
  for (int k = 0; k < 5; ++k)
    for (int s = 0; s < 3; ++s)
      synth::write_summary_run(runs + "/qs_" + std::to_string(k) + "_" + std::to_string(s) + ".h5",
                                 synth::run_header(0.4, 0.80 + 0.002 * k, "quasistatic", 0, s), synth::summary(1e-9, 1e-11, 1e-4, 1e-6));
  const std::string out = synth::fresh_dir("fit_degenerate_out");
  run_fit({runs}, out, AnalysisOptions{});
  std::ifstream in(out + "/fit.json");
  json j = json::parse(in);
  ASSERT_EQ(j["per_mu"].size(), 1u);
  EXPECT_FALSE(j["per_mu"][0].contains("phi_C"));
  EXPECT_FALSE(j.contains("beta"));
  EXPECT_FALSE(j.contains("lambda"));
  bool phi_C = false, beta = false, lambda = false;
  for (const auto& n : j["not_fitted"]) {
    phi_C |= n["quantity"] == "phi_C" && n["reason"].get<std::string>().find("below threshold") != std::string::npos;
    beta |= n["quantity"] == "beta";
    lambda |= n["quantity"] == "lambda";
  }
  EXPECT_TRUE(phi_C);
  EXPECT_TRUE(beta);
  EXPECT_TRUE(lambda);
  // Every "not fitted" says what data would make it fit (issue 23 item 5).
  for (const auto& n : j["not_fitted"])
    EXPECT_NE(n["reason"].get<std::string>().find("would fit with: "), std::string::npos) << n;
}

TEST(RunFitDegenerate, NoRunFilesIsAClearError) {
  const std::string runs = synth::fresh_dir("fit_empty");
  { std::ofstream(runs + "/not_a_run.h5") << "garbage"; }
  try {
    run_fit({runs}, synth::fresh_dir("fit_empty_out"), AnalysisOptions{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no readable run file"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not_a_run.h5"), std::string::npos);
  }
  EXPECT_THROW(run_fit({runs + "/missing"}, runs, AnalysisOptions{}), std::runtime_error);
}
