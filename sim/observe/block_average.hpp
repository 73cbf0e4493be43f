// The run summary's block average: the project's one rule (stats/block_average.hpp), with
// the summary's conventions: an empty series gives zeros, one value gives that value and 0.
#pragma once
#include <cstddef>
#include <vector>

#include "stats/block_average.hpp"

namespace granular {

struct BlockAverage {
  double mean = 0, stderr_ = 0;
  std::size_t block_size = 1, blocks = 0;
  bool converged = false;
};

inline BlockAverage block_average(const std::vector<double>& v) {
  if (v.empty()) return {};
  if (v.size() < 2) return {v[0], 0.0, 1, 1, false};
  const stats::BlockAverage b = stats::block_average(v);
  return {b.mean, b.error, b.block_size, b.blocks, b.converged};
}

}  // namespace granular
