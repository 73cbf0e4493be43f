// Mean and standard error of a correlated time series by block averaging (Flyvbjerg &
// Petersen, J. Chem. Phys. 91, 461 (1989)): the series is cut into equal blocks; the error is
// the spread of block means over sqrt(blocks). The block size is the smallest power of two
// at which the error estimate stops growing (within its own uncertainty), capped so that at
// least 8 blocks remain.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace granular {

struct BlockAverage {
  double mean = 0, stderr_ = 0;
  std::size_t block_size = 1, blocks = 0;
};

inline BlockAverage block_average(const std::vector<double>& v) {
  BlockAverage out;
  const std::size_t n = v.size();
  if (n == 0) return out;
  double sum = 0;
  for (double x : v) sum += x;
  out.mean = sum / double(n);
  auto error_for = [&](std::size_t b, std::size_t& nb) {
    nb = n / b;
    if (nb < 2) return 0.0;
    double s = 0, s2 = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      double m = 0;
      for (std::size_t i = k * b; i < (k + 1) * b; ++i) m += v[i];
      m /= double(b);
      s += m;
      s2 += m * m;
    }
    const double mean = s / double(nb);
    const double var = std::max(0.0, s2 / double(nb) - mean * mean) * double(nb) / double(nb - 1);
    return std::sqrt(var / double(nb));
  };
  std::size_t nb = 0;
  double best = error_for(1, nb);
  out.block_size = 1;
  out.blocks = nb;
  for (std::size_t b = 2; n / b >= 8; b *= 2) {
    std::size_t nbb = 0;
    const double e = error_for(b, nbb);
    // Keep growing the block while the estimate rises beyond its own relative uncertainty.
    const double rel = 1.0 / std::sqrt(2.0 * double(nbb - 1));
    if (e > best * (1.0 + rel)) {
      best = e;
      out.block_size = b;
      out.blocks = nbb;
    } else if (e > best) {
      best = e;
      out.block_size = b;
      out.blocks = nbb;
      break;
    } else {
      break;
    }
  }
  out.stderr_ = best;
  return out;
}

}  // namespace granular
