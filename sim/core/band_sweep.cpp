#include "sim/core/band_sweep.hpp"

#include <stdexcept>

namespace granular {

std::vector<SweepTask> sweep_schedule(std::size_t bands, std::size_t steps, std::size_t halo_bands) {
  if (steps < 2 || steps > halo_bands + 1 || bands < steps + 3)
    throw std::invalid_argument("sweep_schedule: needs 2 <= steps <= halo bands + 1 and bands >= steps + 3");
  const std::size_t last = bands - 1, stages = 2 * steps;
  std::vector<std::uint8_t> done(stages * bands, 0);
  auto is = [&](std::size_t stage, std::size_t k) { return done[stage * bands + k] != 0; };
  auto ready = [&](std::size_t stage, std::size_t k) {
    if (stage % 2 == 0) {  // loop of step s = stage / 2
      if (stage > 0) {
        const std::size_t pass = stage - 1;
        if (!is(pass, k) || (k < last && !is(pass, k + 1)) || (k == 0 && !is(pass, last))) return false;
      }
      const bool ordered = stage == 0 ? k >= 1 : k > halo_bands;
      return !ordered || is(stage, k - 1);
    }
    const std::size_t loop = stage - 1;  // pass of step s + 1 after the loops of step s
    return is(loop, k) && (k == 0 || is(loop, k - 1)) && (k != last || is(loop, 0));
  };
  std::vector<SweepTask> order;
  order.reserve(stages * bands);
  auto issue = [&](std::size_t stage, std::size_t k) {
    done[stage * bands + k] = 1;
    order.push_back({static_cast<std::uint8_t>(stage), static_cast<std::uint32_t>(k)});
  };
  // Each round offers every stage its next band in band order (or keeps it waiting), then
  // retries what waits: each stage trails the one before by about a band, and the bands that
  // wait for the end of the stage before (0 .. s - 1 of step s) come once they can.
  std::vector<std::size_t> next(stages, 0);
  std::vector<std::vector<std::size_t>> waiting(stages);
  while (order.size() < stages * bands) {
    bool moved = false;
    for (std::size_t st = 0; st < stages; ++st) {
      std::vector<std::size_t>& w = waiting[st];
      for (std::size_t q = 0; q < w.size();) {
        if (ready(st, w[q])) {
          issue(st, w[q]);
          w.erase(w.begin() + static_cast<std::ptrdiff_t>(q));
          moved = true;
        } else {
          ++q;
        }
      }
      if (next[st] < bands) {
        const std::size_t k = next[st]++;
        moved = true;
        if (ready(st, k))
          issue(st, k);
        else
          w.push_back(k);
      }
    }
    if (!moved) throw std::logic_error("sweep_schedule: tasks left over");
  }
  return order;
}

}  // namespace granular
