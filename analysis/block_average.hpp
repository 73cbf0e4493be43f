// Steady-state mean of a correlated time series with its standard error, by blocking: the
// project's one rule, stats/block_average.hpp (also behind the run summary).
#pragma once
#include "stats/block_average.hpp"

namespace granular::analysis {
using stats::BlockAverage;
using stats::block_average;
}  // namespace granular::analysis
