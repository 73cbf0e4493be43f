// The order of the band tasks of a sweep (Simulation::sllod_steps, one thread): the force
// loops of `steps` consecutive SLLOD steps 0 .. steps - 1 and the first passes (kicks and
// drift) of steps 1 .. steps, each band by band (PairForces bands), in one pass over the
// bands, so that each band's state is used for every step while it is in cache.
//
// Stage 2s is the loop of step s, stage 2s + 1 the pass of step s + 1. A task may run once what
// it reads is final and nobody still needs what it overwrites (P(k) are the bands that hold
// band k's list partners: k and k + 1, for band 0 also the last, for the last band itself):
//   loop(s, k):  pass(s, m) done for every m in P(k) (it reads their positions; they cleared
//                the forces it adds to), for s >= 1; loop(s, k - 1) done for every band k
//                above the halo bands (band k's forces add the reactions of band k - 1 first,
//                PairForces), and for step 0 for every k >= 1 (its forces are cleared band
//                by band in that order);
//   pass(s, k):  loop(s - 1, j) done for every j with k in P(j): j = k - 1, k and, for the last
//                band, 0 (band k's forces complete, nobody reads its old positions).
// Step 0's loop runs after a whole pass (before the sweep), so it goes up from band 0; that of
// step s needs the positions of step s from the last band for band 0 and so on: its bands 0 ..
// s - 1 come at the end, which the halos of bands 1 .. s make possible (steps <= halo_bands + 1).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granular {

struct SweepTask {
  std::uint8_t stage;  // 2s: loop of step s; 2s + 1: pass of step s + 1
  std::uint32_t band;
};

// Every task of the 2 steps stages over `bands` bands once, in an order that meets the rules
// above, each stage trailing the one before by a band or two. Needs 2 <= steps <=
// halo_bands + 1 and bands >= steps + 3 (std::invalid_argument otherwise).
std::vector<SweepTask> sweep_schedule(std::size_t bands, std::size_t steps, std::size_t halo_bands);

}  // namespace granular
