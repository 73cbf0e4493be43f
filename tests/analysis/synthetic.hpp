// Synthetic measurements from planted parameters, for the fit tests. Noise is Gaussian in
// ln S, ln P (relative errors) and in Z, with the stated standard errors attached.
#pragma once
#include <cmath>
#include <random>
#include <vector>

#include "analysis/liquid_collapse.hpp"
#include "analysis/solid_collapse.hpp"

namespace granular::analysis::synth {

// The solid branch near the paper's values (docs/MODEL.md 7): A = 1, 0.4, 0.3, 0.3.
struct SolidTruth {
  std::vector<double> mu = {0.0, 0.2, 0.8, 2.0};
  std::vector<double> phi_S = {0.843, 0.823, 0.805, 0.79};
  std::vector<double> A = {1.0, 0.4, 0.3, 0.3};
  std::vector<double> Z_c = {4.0, 3.6, 3.25, 3.1};
  double c_S = 0.08, c_P = 0.35, beta = 1.0, d = 3.0, zeta = 0.5;
  std::vector<double> x = {0.002, 0.004, 0.008, 0.015, 0.025, 0.04};  // phi - phi_S sampled
  double rel_noise = 0.02, z_noise = 0.02;
};

inline std::vector<SolidPoint> solid_data(const SolidTruth& t, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<SolidPoint> out;
  for (std::size_t m = 0; m < t.mu.size(); ++m)
    for (double x : t.x) {
      SolidPoint p;
      p.mu = t.mu[m];
      p.phi = t.phi_S[m] + x;
      const double S = t.A[m] * t.c_S * std::pow(x, t.beta), P = t.c_P * std::pow(x, t.beta);
      const double Z = t.Z_c[m] + t.d * std::pow(x, t.zeta);
      const double s = S * std::exp(t.rel_noise * g(rng)), pr = P * std::exp(t.rel_noise * g(rng));
      p.S = {s, t.rel_noise * s};
      p.P = {pr, t.rel_noise * pr};
      p.Z = {Z + t.z_noise * g(rng), t.z_noise};
      out.push_back(p);
    }
  return out;
}

// The liquid branch: B_S = 1, 0.5, 0.25, 0.25 and B_P = 1, 0.9, 0.25, 0.25 (docs/MODEL.md 7).
struct LiquidTruth {
  std::vector<double> mu = {0.0, 0.4, 1.2, 2.0};
  std::vector<double> phi_L = {0.845, 0.83, 0.815, 0.81};
  std::vector<double> B_S = {1.0, 0.5, 0.25, 0.25};
  std::vector<double> B_P = {1.0, 0.9, 0.25, 0.25};
  double C_S = 2e-3, C_P = 6e-3, lambda = 4.0;
  std::vector<double> y = {0.008, 0.015, 0.03, 0.05, 0.08};  // phi_L - phi sampled
  std::vector<double> rates = {1e-5, 1e-4};
  double rel_noise = 0.03;
};

inline std::vector<LiquidPoint> liquid_data(const LiquidTruth& t, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<LiquidPoint> out;
  for (std::size_t m = 0; m < t.mu.size(); ++m)
    for (double y : t.y)
      for (double rate : t.rates) {
        LiquidPoint p;
        p.mu = t.mu[m];
        p.phi = t.phi_L[m] - y;
        p.rate = rate;
        const double scale = rate * rate * std::pow(y, -t.lambda);
        const double S = t.B_S[m] * t.C_S * scale * std::exp(t.rel_noise * g(rng));
        const double P = t.B_P[m] * t.C_P * scale * std::exp(t.rel_noise * g(rng));
        p.S = {S, t.rel_noise * S};
        p.P = {P, t.rel_noise * P};
        out.push_back(p);
      }
  return out;
}

// |estimate - truth| in standard errors.
inline double pull(const Estimate& e, double truth) { return std::abs(e.value - truth) / e.error; }

}  // namespace granular::analysis::synth
