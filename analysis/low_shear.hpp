// Low-shear limits of S and P by the paper's three methods, per (mu, phi): SL at its
// smallest rate, QS (mean over samples), SC (stress control at small S_0); and the
// macroscopic friction coefficient S / P per branch against phi and mu.
#pragma once
#include <optional>
#include <vector>

#include "analysis/data_points.hpp"
#include "analysis/flow_curves.hpp"

namespace granular::analysis {

struct MethodLimit {
  Estimate S, P;
  double rate = 0;  // SL: the smallest rate used; SC: the mean rate it settled at; QS: 0
  int runs = 0;     // files (QS: samples) behind the value
};

struct LowShearLimit {
  double mu = 0, phi = 0;
  std::optional<MethodLimit> SL, QS, SC;
};

// QS errors: the standard error over samples (sample spread / sqrt(n)) for n >= 2, else the
// single sample's own block-averaging error.
std::vector<LowShearLimit> low_shear_limits(const std::vector<StatePoint>& points, const std::vector<QsSample>& qs);

struct MacroscopicFriction {
  double mu = 0, phi = 0, rate = 0;
  Branch branch = Branch::steady;
  Estimate ratio;  // S / P, error propagated assuming independent S and P errors
};

// S / P at the smallest rate of every flow curve.
std::vector<MacroscopicFriction> macroscopic_friction(const std::vector<FlowCurve>& curves);

// The level of S / P per (mu, branch): the weighted mean over phi, and the chi^2 of the
// hypothesis that S / P does not depend on phi (the paper finds it flat on the solid branch).
struct FrictionLevel {
  double mu = 0;
  Branch branch = Branch::steady;
  Estimate mean;
  FitQuality constancy;
  int points = 0;
};
std::vector<FrictionLevel> friction_levels(const std::vector<MacroscopicFriction>& values);

}  // namespace granular::analysis
