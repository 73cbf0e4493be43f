// A small run set planted from known parameters and written as the simulator writes it
// (h5md::Writer through tests/analysis/fixtures.hpp), with every kind of data a figure needs:
// sweeps (both branches; solid-branch yield stress above phi_S, Bagnold flow below phi_L,
// hence a hysteresis loop for phi_S < phi < phi_L), quasi-static samples around phi_C, and
// SL and SC runs for the low-shear limits.
#pragma once
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fixtures.hpp"

namespace granular::figures::test {

struct Planted {
  std::vector<double> mu = {0.0, 2.0};
  std::vector<double> phi_C = {0.843, 0.795}, width = {0.003, 0.003};
  std::vector<double> phi_S = {0.843, 0.780}, A = {1.0, 0.3}, Z_c = {4.0, 3.1};
  std::vector<double> phi_L = {0.848, 0.810}, B = {1.0, 0.25};
  double c_S = 0.08, c_P = 0.35, d = 3.0, C_S = 2e-3, C_P = 6e-3;
  std::vector<std::vector<double>> sweep_phi = {{0.820, 0.830, 0.838, 0.846, 0.85, 0.86, 0.87},
                                                {0.760, 0.770, 0.785, 0.79, 0.80, 0.82, 0.84}};
  int qs_samples = 6;
};

inline std::vector<analysis::synth::SweepRow> planted_sweep(const Planted& t, std::size_t m, double phi,
                                                            std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double rel = 0.01;
  std::vector<analysis::synth::SweepRow> rows;
  for (int branch : {0, 1})
    for (int k = 0; k <= 4; ++k) {
      const double rate = 5e-4 * std::pow(10.0, -0.5 * (branch == 0 ? k : 4 - k));
      const bool jammed = branch == 0 ? phi > t.phi_S[m] : phi > t.phi_C[m];
      double S, P, Z;
      if (jammed) {
        const double x = phi - t.phi_S[m];
        S = t.A[m] * t.c_S * x, P = t.c_P * x, Z = t.Z_c[m] + t.d * std::sqrt(x);
      } else {
        const double scale = rate * rate * std::pow(t.phi_L[m] - phi, -4.0);
        S = t.B[m] * t.C_S * scale, P = t.B[m] * t.C_P * scale, Z = 2.5;
      }
      S *= std::exp(rel * g(rng)), P *= std::exp(rel * g(rng)), Z += 0.01 * g(rng);
      rows.push_back({branch, rate, S, rel * S, P, rel * P, Z, 0.01});
    }
  return rows;
}

// Writes the run set under `dir` (which must exist).
inline void plant_runs(const std::string& dir, const Planted& t = {}, unsigned seed = 7) {
  namespace synth = analysis::synth;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto name = [&](const char* kind, double mu, double phi, int s) {
    std::ostringstream o;
    o << dir << "/" << kind << "_mu" << mu << "_phi" << phi << "_s" << s << ".h5";
    return o.str();
  };
  for (std::size_t m = 0; m < t.mu.size(); ++m) {
    for (double phi : t.sweep_phi[m])
      synth::write_sweep_run(name("sweep", t.mu[m], phi, 0), synth::run_header(t.mu[m], phi, "sweep", 5e-4),
                             planted_sweep(t, m, phi, rng));
    for (int k = 0; k < 7; ++k) {
      const double phi = t.phi_C[m] + 0.001 + 0.002 * (k - 3);
      const double F = 0.5 * (1 + std::erf((phi - t.phi_C[m]) / (t.width[m] * M_SQRT2)));
      for (int s = 0; s < t.qs_samples; ++s) {
        const double S = u(rng) < F ? 2e-5 : 3e-9;
        synth::write_summary_run(name("qs", t.mu[m], phi, s), synth::run_header(t.mu[m], phi, "quasistatic", 0, s),
                                 synth::summary(S, 0.01 * S, 1e-3, 1e-5));
      }
    }
    // The other two low-shear methods at two area fractions above phi_S.
    for (double phi : {t.phi_S[m] + 0.01, t.phi_S[m] + 0.02}) {
      const double x = phi - t.phi_S[m], S = t.A[m] * t.c_S * x, P = t.c_P * x;
      synth::write_summary_run(name("sl", t.mu[m], phi, 0), synth::run_header(t.mu[m], phi, "sllod", 5e-6),
                               synth::summary(1.02 * S, 0.01 * S, P, 0.01 * P));
      synth::write_summary_run(name("sc", t.mu[m], phi, 0), synth::run_header(t.mu[m], phi, "stress", 0),
                               synth::summary(0.98 * S, 0.01 * S, P, 0.01 * P));
    }
  }
}

}  // namespace granular::figures::test
