// The one block-average rule of the project (docs/ANALYSIS.md "Block averages"): the run
// summary (sim/observe/block_average.hpp) and `granular fit` (analysis/block_average.hpp) both
// call this, so `granular run` and `granular fit` report the same error for the same series.
// Steady-state mean of a correlated series with its standard error by blocking (Flyvbjerg &
// Petersen, J. Chem. Phys. 91, 461 (1989)): neighbouring rows are averaged pairwise, level by
// level; the naive standard error of the block means grows until the blocks are longer than
// the correlation time, where it levels off.
#pragma once
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace granular::stats {

struct BlockAverage {
  double mean = 0;
  double error = 0;            // standard error of the mean at the chosen block size
  std::size_t block_size = 1;  // rows per block at the chosen level
  std::size_t blocks = 0;      // number of blocks at that level
  bool converged = false;      // a plateau was found before running out of blocks
};

namespace detail {
struct BlockLevel {
  std::size_t block_size, blocks;
  double error;        // sqrt(var / (n - 1)) of the block means
  double error_error;  // its own standard error, error / sqrt(2 (n - 1))
};
inline BlockLevel block_level(const std::vector<double>& blocks, std::size_t block_size) {
  const double n = double(blocks.size());
  const double mean = std::accumulate(blocks.begin(), blocks.end(), 0.0) / n;
  double ss = 0;
  for (double b : blocks) ss += (b - mean) * (b - mean);
  const double err = std::sqrt(ss / (n * (n - 1)));
  return {block_size, blocks.size(), err, err / std::sqrt(2 * (n - 1))};
}
}  // namespace detail

// Rule: find the first level k whose successor's error exceeds it by no more than the
// successor's own uncertainty sigma / sqrt(2 (n - 1)) (the rise has stopped) and use level
// k + 1, the first level on the plateau; never fewer than `min_blocks` blocks. Without a
// plateau the last level with at least `min_blocks` blocks is used and `converged` is false.
// Throws std::invalid_argument for fewer than 2 values.
inline BlockAverage block_average(const std::vector<double>& values, std::size_t min_blocks = 8) {
  if (values.size() < 2) throw std::invalid_argument("block average needs at least 2 values");
  if (min_blocks < 2) min_blocks = 2;
  BlockAverage out;
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  std::vector<detail::BlockLevel> levels;
  std::vector<double> blocks = values;
  std::size_t size = 1;
  while (blocks.size() >= min_blocks) {
    levels.push_back(detail::block_level(blocks, size));
    std::vector<double> next(blocks.size() / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (blocks[2 * i] + blocks[2 * i + 1]);
    blocks = std::move(next);
    size *= 2;
  }
  if (levels.empty()) {  // too short for min_blocks: every row is its own block
    const auto l = detail::block_level(values, 1);
    out.error = l.error, out.block_size = 1, out.blocks = values.size();
    return out;
  }
  std::size_t chosen = levels.size() - 1;
  for (std::size_t k = 0; k + 1 < levels.size(); ++k) {
    if (levels[k + 1].error - levels[k].error <= levels[k + 1].error_error) {
      chosen = k + 1;  // the first level on the plateau, not the last one still rising
      out.converged = true;
      break;
    }
  }
  out.error = levels[chosen].error;
  out.block_size = levels[chosen].block_size;
  out.blocks = levels[chosen].blocks;
  return out;
}

}  // namespace granular::stats
