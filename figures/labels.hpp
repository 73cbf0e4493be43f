// The paper's symbols as PLplot text (UTF-8, drawn by the cairo devices) and number labels.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

namespace granular::figures::labels {

inline const std::string rate = "γ̇";        // shear rate, paper's dot gamma
inline const std::string phi = "φ";
inline const std::string mu = "μ";
inline const std::string alpha = "α";
inline std::string mu_is(double m) { return fmt::format("μ = {:g}", m); }
inline std::string phi_is(double p) { return fmt::format("φ = {:.4g}", p); }

// The distinct values, sorted.
inline std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
inline std::size_t index_of(const std::vector<double>& sorted, double x) {
  return std::size_t(std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin());
}

}  // namespace granular::figures::labels
