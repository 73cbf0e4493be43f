#include "analysis/block_average.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace granular::analysis {
namespace {

struct Level {
  std::size_t block_size;
  std::size_t blocks;
  double error;        // sqrt(var / (n - 1)) of the block means
  double error_error;  // its own standard error, error / sqrt(2 (n - 1))
};

Level level_of(const std::vector<double>& blocks, std::size_t block_size) {
  const double n = double(blocks.size());
  const double mean = std::accumulate(blocks.begin(), blocks.end(), 0.0) / n;
  double ss = 0;
  for (double b : blocks) ss += (b - mean) * (b - mean);
  const double err = std::sqrt(ss / (n * (n - 1)));
  return {block_size, blocks.size(), err, err / std::sqrt(2 * (n - 1))};
}

}  // namespace

BlockAverage block_average(const std::vector<double>& values, std::size_t min_blocks) {
  if (values.size() < 2) throw std::invalid_argument("block average needs at least 2 values");
  if (min_blocks < 2) min_blocks = 2;
  BlockAverage out;
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());

  std::vector<Level> levels;
  std::vector<double> blocks = values;
  std::size_t size = 1;
  while (blocks.size() >= min_blocks) {
    levels.push_back(level_of(blocks, size));
    std::vector<double> next(blocks.size() / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (blocks[2 * i] + blocks[2 * i + 1]);
    blocks = std::move(next);
    size *= 2;
  }
  if (levels.empty()) {  // too short for min_blocks: use every row as its own block
    Level l = level_of(values, 1);
    out.error = l.error;
    out.block_size = 1;
    out.blocks = values.size();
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

}  // namespace granular::analysis
