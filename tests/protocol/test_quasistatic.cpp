// QS (docs/MODEL.md section 4.2): a jammed frictionless packing has a finite yield stress that
// does not depend on the strain step; below jamming the relaxed stress stays under S_th.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <cstdio>

#include "protocol_test_util.hpp"
#include "sim/observe/block_average.hpp"
#include "sim/protocol/relaxation.hpp"

namespace granular {
namespace {

// The tests of the frictionless packing below run the paper's literal QS (qs_variant "paper",
// damped unless they say otherwise): their claims hold for it, and they stay quick.
RunConfig qs_config(double phi, double strain_step, double strain, double warmup, const std::string& relax = "damped",
                    const std::string& variant = "paper") {
  return parse_config(R"(
[system]
N = 256
seed = 3
[contact]
mu = 0.0
[protocol]
kind = "quasistatic"
[output]
series_interval = 10
)",
                      "qs test",
                      {"system.phi=" + std::to_string(phi), "protocol.strain_step=" + std::to_string(strain_step),
                       "protocol.strain=" + std::to_string(strain), "protocol.warmup_strain=" + std::to_string(warmup),
                       "protocol.relax=" + relax, "protocol.qs_variant=" + variant});
}

// phi = 0.87 is well above frictionless jamming (phi_J ~ 0.84 for this mixture): the
// packing yields at a finite S. Halving the strain step must give the same S within the
// combined block-averaging error (3 sigma) and 30 %: the stress is a property of the packing,
// not of the step. Measured here: S = 1.01e-3 +- 1.4e-4 (2e-4) and 0.99e-3 +- 1.5e-4 (1e-4).
TEST(Quasistatic, JammedYieldStressIndependentOfStrainStep) {
  const std::string a = test::temp_path("qs_jammed_2e-4.h5"), b = test::temp_path("qs_jammed_1e-4.h5");
  ASSERT_EQ(test::run_config(qs_config(0.87, 2e-4, 0.4, 0.1), a), 0);
  ASSERT_EQ(test::run_config(qs_config(0.87, 1e-4, 0.4, 0.1), b), 0);
  const double sa = test::summary(a, "S_mean"), ea = test::summary(a, "S_err");
  const double sb = test::summary(b, "S_mean"), eb = test::summary(b, "S_err");
  // Finite: far above the jamming threshold S_th = 1e-7 and resolved from zero.
  EXPECT_GT(sa, 1e3 * 1e-7);
  EXPECT_GT(sa, 4 * ea);
  EXPECT_GT(sb, 4 * eb);
  EXPECT_LT(std::fabs(sa - sb), 3 * std::hypot(ea, eb));
  EXPECT_LT(std::fabs(sa - sb), 0.3 * 0.5 * (sa + sb));
  // Every strain step was relaxed below E_th, and the strain is the sum of the steps.
  EXPECT_EQ(test::summary(a, "relax_unconverged"), 0.0);
  EXPECT_EQ(test::summary(a, "strain_steps"), 2000.0);
  h5md::Reader r(a);
  EXPECT_NEAR(r.frame(-1).strain, 0.4, 1e-9);
  // The Lees-Edwards offset moved with the strain: offset = strain L mod L.
  const double L = r.box_length();
  EXPECT_NEAR(r.frame(-1).lees_edwards_offset, std::fmod(0.4 * L, L), 1e-9);
}

// phi = 0.70 is far below jamming: after each relaxed step of the paper's size (1e-6) the
// grains carry no stress: S < S_th = 1e-7 at every recorded step after the warmup.
TEST(Quasistatic, BelowJammingStressUnderThreshold) {
  const std::string path = test::temp_path("qs_dilute.h5");
  ASSERT_EQ(test::run_config(qs_config(0.70, 1e-6, 0.01, 0.002), path), 0);
  EXPECT_LT(std::fabs(test::summary(path, "S_mean")), 1e-7);
  h5md::Reader r(path);
  const auto S = r.series("shear_stress").value;
  const auto g = r.series("strain").value;
  ASSERT_GT(S.size(), 500u);
  for (std::size_t k = 0; k < S.size(); ++k)
    if (g[k] >= 0.002) {
      EXPECT_LT(std::fabs(S[k]), 1e-7) << "at strain " << g[k];
    }
  // The QS series is recorded at zero shear rate.
  for (double rate : r.series("shear_rate").value) EXPECT_EQ(rate, 0.0);
}

// Only the relaxations of recorded strain steps gather the observables: every recorded row,
// the last strain step's included, must carry those of its relaxed state (a row left
// unobserved would read P = 0 and Z = 0), and the rows fall where series_interval puts them.
TEST(Quasistatic, EveryRecordedRowHoldsTheObservables) {
  for (const std::string relax : {"damped", "fire"}) {
    SCOPED_TRACE(relax);
    RunConfig c = qs_config(0.87, 2e-4, 0.01, 0.0, relax);
    c.output.series_interval = 7;
    const std::string path = test::temp_path("qs_rows_" + relax + ".h5");
    ASSERT_EQ(test::run_config(c, path), 0);
    h5md::Reader r(path);
    const auto P = r.series("pressure").value;
    const auto Z = r.series("coordination_number").value;
    const auto g = r.series("strain").value;
    ASSERT_EQ(g.size(), 9u);  // the start, strain steps 7, 14, ..., 49 and the last, 50
    for (std::size_t k = 0; k < g.size(); ++k) {
      EXPECT_NEAR(g[k], 2e-4 * double(k + 1 < g.size() ? 7 * k : 50), 1e-12) << "row " << k;
      EXPECT_GT(P[k], 1e-4) << "row " << k;  // jammed: far above the S_th scale
      EXPECT_GT(Z[k], 3.0) << "row " << k;   // frictionless jammed packings have Z near 4
    }
  }
}

// Two overlapping disks whose line of centres is at 60 degrees to x: an affine step moves the
// contact point of the upper one by d_gamma dy e_x relative to the lower one, whose tangential
// part d_gamma dy (e_x . t) = -d_gamma dy n_y is what a sticking spring takes (docs/MODEL.md
// section 4.2); a sliding contact keeps its u_t, an unloading one takes the motion.
struct TwoDisks {
  Simulation sim;
  double dy, r;
};
TwoDisks two_disks(double mu) {
  const double r = 0.99, c = std::cos(M_PI / 3), sn = std::sin(M_PI / 3);
  Particles p;
  p.resize(2);
  p.x = {5.0, 5.0 + r * c};
  p.y = {5.0, 5.0 + r * sn};
  p.radius = {0.5, 0.5};
  p.inv_inertia = {8.0, 8.0};
  p.id = {0, 1};
  p.species = {3, 3};
  LeesEdwardsBox box;
  box.length = 10.0;
  SimulationParams sp;
  sp.contact.mu = mu;
  return {Simulation(p, box, sp), r * sn, r};
}

double stored_ut(const Simulation& sim) {
  const auto& ut = sim.neighbors().tangential_displacement();
  EXPECT_EQ(ut.size(), 1u);
  return ut.empty() ? 0.0 : ut[0];
}

TEST(Quasistatic, AffineStepLoadsStickingSprings) {
  const double d_gamma = 1e-4;
  TwoDisks t = two_disks(1.0);  // k_t |u| ~ 1.5e-5 < mu k_n delta = 0.01: sticks
  t.sim.affine_strain(d_gamma);
  EXPECT_EQ(t.sim.load_affine_springs(d_gamma), 0u);
  // The owner of the slot may be either disk: dy n_y = dy^2 / r is the same both ways.
  const double expected = -d_gamma * t.dy * t.dy / t.r;
  EXPECT_NEAR(stored_ut(t.sim), expected, 1e-3 * std::fabs(expected));
  // The spring force then resists the drive: f_t = -k_t u_t on the refreshed contact.
  t.sim.refresh_forces(0.0, true);
  EXPECT_GT(t.sim.last_sums().tangential_energy, 0.0);
}

TEST(Quasistatic, AffineStepLeavesSlidingSpringsUnlessTheyUnload) {
  const double d_gamma = 1e-4;
  TwoDisks t = two_disks(1e-4);  // mu k_n delta = 1e-6 < k_t |du| = 1.5e-5: slides
  t.sim.affine_strain(d_gamma);
  EXPECT_EQ(t.sim.load_affine_springs(d_gamma), 1u);
  EXPECT_EQ(stored_ut(t.sim), 0.0);
  // A loaded spring that the step unloads takes the motion even while it slides.
  const double du = -d_gamma * t.dy * t.dy / t.r;
  t.sim.neighbors().tangential_displacement()[0] = -5.0 * du;
  t.sim.affine_strain(d_gamma);
  EXPECT_EQ(t.sim.load_affine_springs(d_gamma), 0u);
  EXPECT_NEAR(stored_ut(t.sim), -4.0 * du, 1e-2 * std::fabs(du));
}

// A jammed frictional packing (N = 128, phi = 0.86, mu = 1) sheared to strain 0.1, averaged
// from 0.03: QS (default "equilibrium" variant) or SL at the rate `rate`.
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

RunConfig frictional_config(const std::string& kind, double strain_step, double force_tolerance, double rate = 0) {
  return parse_config(R"(
[system]
N = 128
phi = 0.86
seed = 1
[contact]
mu = 1.0
[protocol]
strain = 0.1
warmup_strain = 0.03
)",
                      "qs frictional test",
                      {"protocol.kind=\"" + kind + "\"", "protocol.strain_step=" + num(strain_step),
                       "protocol.force_tolerance=" + num(force_tolerance), "protocol.shear_rate=" + num(rate),
                       "output.series_interval=" + std::string(kind == "sllod" ? "2000" : "10")});
}

struct Steady {
  BlockAverage S, P, Z, ratio;       // S/P row by row (its error is smaller than that of S and P)
  std::map<std::int64_t, double> by_strain;  // S/P at strain k 1e-3 (rows that both runs have)
};
Steady steady(const std::string& path) {
  h5md::Reader r(path);
  const auto S = r.series("shear_stress").value, P = r.series("pressure").value;
  const auto Z = r.series("coordination_number").value, g = r.series("strain").value;
  std::vector<double> s, p, z, q;
  Steady out;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (g[k] >= 0.03 - 1e-12) {
      s.push_back(S[k]);
      p.push_back(P[k]);
      z.push_back(Z[k]);
      q.push_back(S[k] / P[k]);
      const double m = g[k] / 1e-3;
      if (std::fabs(m - std::round(m)) < 1e-6) out.by_strain[std::llround(m)] = S[k] / P[k];
    }
  EXPECT_GE(q.size(), 50u);
  out.S = block_average(s);
  out.P = block_average(p);
  out.Z = block_average(z);
  out.ratio = block_average(q);
  return out;
}

// Two runs from the same packing follow each other for a while: the difference of S/P at the
// same strains has a far smaller error than either mean. It must be below 3 of its errors plus
// 1 % of S/P (a resolved but negligible shift is allowed).
void expect_same_paired(const Steady& a, const Steady& b) {
  std::vector<double> d;
  for (const auto& [k, q] : a.by_strain)
    if (b.by_strain.count(k)) d.push_back(q - b.by_strain.at(k));
  ASSERT_GE(d.size(), 50u);
  const BlockAverage m = block_average(d);
  EXPECT_LT(std::fabs(m.mean), 3.0 * m.stderr_ + 0.01 * std::fabs(a.ratio.mean))
      << "S/P differs by " << m.mean << " +- " << m.stderr_ << " at the same strains";
}

void expect_same(const BlockAverage& a, const BlockAverage& b, const char* what) {
  EXPECT_LT(std::fabs(a.mean - b.mean), 3.0 * std::hypot(a.stderr_, b.stderr_))
      << what << ": " << a.mean << " +- " << a.stderr_ << " against " << b.mean << " +- " << b.stderr_;
}

// QS is the low-shear limit of SL (docs/MODEL.md section 4.2): S, P, Z and S/P agree within
// errors with SL at rate 1e-5. Measured: S/P = 0.5146 +- 0.0053 (QS) and 0.5123 +- 0.0056
// (SL), paired difference 0.0014 +- 0.0023; a QS whose affine step does not load the springs
// gives 0.438 +- 0.010 (paired -0.075 +- 0.008), one relaxed only to the paper's KE test
// (E_th = 1e-7, FIRE) 0.538 +- 0.007.
TEST(QuasistaticSlow, FrictionalQuasistaticAgreesWithSlowShear) {
  const std::string qs = test::temp_path("qs_frictional.h5"), sl = test::temp_path("sl_frictional.h5");
  ASSERT_EQ(test::run_config(frictional_config("quasistatic", 1e-4, 1e-8), qs), 0);
  ASSERT_EQ(test::run_config(frictional_config("sllod", 1e-4, 1e-8, 1e-5), sl), 0);
  EXPECT_EQ(test::summary(qs, "relax_unconverged"), 0.0);
  const Steady a = steady(qs), b = steady(sl);
  expect_same(a.S, b.S, "S");
  expect_same(a.P, b.P, "P");
  expect_same(a.Z, b.Z, "Z");
  expect_same(a.ratio, b.ratio, "S/P");
  expect_same_paired(a, b);
}

// Quasi-static in fact: S, P and S/P of the jammed packing do not move when the strain step
// and the force tolerance both shrink tenfold. Measured (strain 0.1, from 0.03): S/P =
// 0.5146 +- 0.0053 at (1e-4, 1e-8) and 0.5145 +- 0.0052 at (1e-5, 1e-9), paired difference
// -0.00019 +- 0.00004. The paper's KE test (E_th 1e-7 -> 1e-8) moves it by 0.020 +- 0.004.
TEST(QuasistaticSlow, FrictionalResultsStayWhenStepAndToleranceShrinkTenfold) {
  const std::string a_path = test::temp_path("qs_frictional_a.h5"), b_path = test::temp_path("qs_frictional_b.h5");
  ASSERT_EQ(test::run_config(frictional_config("quasistatic", 1e-4, 1e-8), a_path), 0);
  ASSERT_EQ(test::run_config(frictional_config("quasistatic", 1e-5, 1e-9), b_path), 0);
  const Steady a = steady(a_path), b = steady(b_path);
  expect_same(a.S, b.S, "S");
  expect_same(a.P, b.P, "P");
  expect_same(a.ratio, b.ratio, "S/P");
  expect_same_paired(a, b);
}

}  // namespace
}  // namespace granular
