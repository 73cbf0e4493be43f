// What a killed run may leave behind: exactly the uninterrupted run's file up to its last
// commit (docs/FORMAT.md: atomic commits). Every frame, series row and per-rate result up to
// the checkpoint step must be there, bit for bit, and nothing after it.
#pragma once
#include <cstdint>
#include <string>

namespace granular::reliability {

struct Committed {
  std::int64_t step = -1;  // checkpoint step (-1: no file)
  std::size_t frames = 0, rows = 0, rates = 0;
  bool completed = false;
};

// Opens `partial` with h5md::Reader, checks it against the finished `reference` of the same
// config (gtest failures name the object that differs) and returns what it holds.
Committed expect_committed_prefix(const std::string& partial, const std::string& reference);

}  // namespace granular::reliability
