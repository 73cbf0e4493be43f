#include "sim/core/two_step_sweep.hpp"

#include <stdexcept>

namespace granular {

std::vector<SweepTask> two_step_schedule(std::size_t bands) {
  if (bands < 4) throw std::invalid_argument("two_step_schedule: fewer than 4 bands");
  const auto nb = static_cast<long>(bands), last = nb - 1;
  std::vector<std::uint8_t> done(4 * bands, 0);
  auto is = [&](int stage, long k) { return done[static_cast<std::size_t>(stage) * bands + static_cast<std::size_t>(k)] != 0; };
  // The pass of stage 1 or 3 comes before the loop of the next stage: loop(s) = stage 0 or 2.
  auto ready = [&](int stage, long k) {
    if (stage == 0) return k < 2 || is(0, k - 1);  // step a's positions are all final already
    if (stage == 2)
      return is(1, k) && (k == last || is(1, k + 1)) && (k != 0 || (is(1, 1) && is(1, last))) && (k < 2 || is(2, k - 1));
    const int loop = stage - 1;  // pass(s, k) after loop(s - 1, k - 1) and loop(s - 1, k)
    return is(loop, k) && (k == 0 || is(loop, k - 1)) && (k != last || is(loop, 0));
  };
  std::vector<SweepTask> order;
  order.reserve(4 * bands);
  auto attempt = [&](int stage, long k) {
    if (k < 0 || k >= nb || is(stage, k) || !ready(stage, k)) return false;
    done[static_cast<std::size_t>(stage) * bands + static_cast<std::size_t>(k)] = 1;
    order.push_back({static_cast<SweepStage>(stage), static_cast<std::uint32_t>(k)});
    return true;
  };
  // Each stage as soon as it may: a band's pass right after its loop, and step b's loop of
  // band i - 1 (which reads band i) and the pass after it once band i has moved.
  for (long i = 0; i < nb + 2; ++i) {
    attempt(0, i);
    attempt(1, i);
    attempt(2, i - 1);
    attempt(3, i - 1);
  }
  for (bool any = true; any;) {  // what waited for the last band's new positions
    any = false;
    for (int stage = 0; stage < 4; ++stage)
      for (long k = 0; k < nb; ++k) any |= attempt(stage, k);
  }
  if (order.size() != 4 * bands) throw std::logic_error("two_step_schedule: tasks left over");
  return order;
}

}  // namespace granular
