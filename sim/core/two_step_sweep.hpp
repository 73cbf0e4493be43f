// The order of the band tasks of a two-step sweep (Simulation::sllod_steps, one thread): the
// force loop of step a, the first pass (kicks and drift) of step b = a + 1, the force loop of
// step b and the first pass of step c = b + 1, each band by band (PairForces bands), in one
// pass over the bands, so that each band's state is used for both steps while it is in cache.
//
// A task may run once what it reads is final and nobody still needs what it overwrites:
//   loop(s, k):  pass(s, k) and pass(s, k + 1) done (it reads their positions; they cleared
//                the forces it adds to); band 0 also needs pass(s, last) (partners across
//                the boundary) and pass(s, 1); loop(s, k - 1) done for k >= 2 (band k's forces
//                add the reactions of band k - 1 first, PairForces);
//   pass(s, k):  loop(s - 1, k - 1), loop(s - 1, k) done (band k's forces complete, nobody reads
//                its old positions), and for the last band loop(s - 1, 0) (its halo).
// The force loop of step a runs after a whole pass (before the sweep), so its band 0 comes
// first; that of step b needs the last band's new positions, so its band 0 comes near the end.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granular {

enum class SweepStage : std::uint8_t { loop_a, pass_b, loop_b, pass_c };

struct SweepTask {
  SweepStage stage;
  std::uint32_t band;
};

// Every task of the 4 stages over `bands` bands (at least 4) once, in an order that meets the
// rules above, with each stage trailing the one before by at most a band.
std::vector<SweepTask> two_step_schedule(std::size_t bands);

}  // namespace granular
