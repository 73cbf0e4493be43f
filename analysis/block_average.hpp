// Steady-state mean of a correlated time series with its standard error, by blocking
// (Flyvbjerg & Petersen 1989): neighbouring rows are averaged pairwise, level by level, and the
// naive standard error of the block means grows until the blocks are longer than the
// correlation time, where it levels off.
#pragma once
#include <cstddef>
#include <vector>

namespace granular::analysis {

struct BlockAverage {
  double mean = 0;
  double error = 0;            // standard error of the mean at the chosen block size
  std::size_t block_size = 1;  // rows per block at the chosen level
  std::size_t blocks = 0;      // number of blocks at that level
  bool converged = false;      // a plateau was found before running out of blocks
};

// Block-size rule: find the first level k whose successor's error estimate exceeds it by no
// more than the successor's own uncertainty sigma / sqrt(2 (n - 1)) (the rise has stopped) and
// use level k + 1, the first level on the plateau; never use fewer than `min_blocks` blocks. If no plateau is reached the
// last level with at least `min_blocks` blocks is used and `converged` is false.
// Throws std::invalid_argument for fewer than 2 values.
BlockAverage block_average(const std::vector<double>& values, std::size_t min_blocks = 8);

}  // namespace granular::analysis
