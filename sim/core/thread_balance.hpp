// The split of a step's rows between the threads of a team, following the measured speed of
// each core (the two vCPUs of a shared host often run 30% apart, and an equal split then
// leaves the fast thread waiting at every barrier). No result depends on the split
// (row_blocks.hpp), so it may follow timings.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace granular {

// share[t] is thread t's fraction of the pairs in the last step and busy[t] the seconds it
// spent on them (not waiting). A thread's speed is share / busy; the next shares move a
// tenth of the way towards shares in proportion to the speeds, so one step's noise (a core
// taken by another process for a moment) does not swing the split, and a lasting difference
// is followed within about twenty steps. No share falls below 0.2 / threads. Returns false,
// leaving share as it is, when a time is missing (a thread with no rows).
inline bool rebalance_shares(std::vector<double>& share, const std::vector<double>& busy) {
  const std::size_t nt = share.size();
  if (busy.size() != nt || nt < 2) return false;
  double total_speed = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(busy[t] > 0.0) || !(share[t] > 0.0)) return false;
    total_speed += share[t] / busy[t];
  }
  constexpr double kSmoothing = 0.1;
  const double floor = 0.2 / static_cast<double>(nt);
  double sum = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const double target = share[t] / busy[t] / total_speed;
    share[t] = std::max(floor, share[t] + kSmoothing * (target - share[t]));
    sum += share[t];
  }
  for (double& s : share) s /= sum;
  return true;
}

}  // namespace granular
