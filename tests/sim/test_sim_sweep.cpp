// Sweeps of several steps over the bands (Simulation::sllod_steps at one thread;
// sim/core/band_sweep.hpp): the task order meets its rules, the speed bounds that allow a
// sweep hold step by step in a violent run, a run with sweeps gives the bits of the same run
// without them (through list rebuilds, changes of rate and observed steps), and a restored
// list has the bands of its build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "same_state.hpp"
#include "sim/observe/observables.hpp"
#include "sim/integrate/fire.hpp"
#include "sim/integrate/speed_bound.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

// The rules of band_sweep.hpp, checked on the order the schedule gives.
void expect_valid_schedule(std::size_t nb, std::size_t steps, std::size_t halo_bands) {
  const std::vector<SweepTask> order = sweep_schedule(nb, steps, halo_bands);
  const std::size_t stages = 2 * steps;
  ASSERT_EQ(order.size(), stages * nb);
  std::vector<long> when(stages * nb, -1);
  for (std::size_t t = 0; t < order.size(); ++t) {
    ASSERT_LT(order[t].band, nb);
    ASSERT_LT(order[t].stage, stages);
    const std::size_t slot = order[t].stage * nb + order[t].band;
    EXPECT_EQ(when[slot], -1) << "task twice";
    when[slot] = static_cast<long>(t);
  }
  auto at = [&](std::size_t stage, std::size_t k) { return when[stage * nb + k]; };
  const std::size_t last = nb - 1;
  for (std::size_t k = 0; k < nb; ++k) {
    for (std::size_t loop = 0; loop < stages; loop += 2) {
      if ((loop == 0 && k >= 1) || k > halo_bands) {
        EXPECT_GT(at(loop, k), at(loop, k - 1)) << "band " << k << ": reactions of the band below first";
      }
      if (loop > 0) {  // reads the new positions of its band and the next (band 0: and the last)
        EXPECT_GT(at(loop, k), at(loop - 1, k));
        if (k < last) {
          EXPECT_GT(at(loop, k), at(loop - 1, k + 1));
        }
        if (k == 0) {
          EXPECT_GT(at(loop, 0), at(loop - 1, last));
        }
      }
    }
    for (std::size_t pass = 1; pass < stages; pass += 2) {  // after every loop before it that adds to or reads band k
      EXPECT_GT(at(pass, k), at(pass - 1, k));
      if (k > 0) {
        EXPECT_GT(at(pass, k), at(pass - 1, k - 1));
      }
      if (k == last) {
        EXPECT_GT(at(pass, k), at(pass - 1, 0));
      }
    }
  }
  // The stages trail each other: a middle band's tasks lie within a few bands' tasks.
  const std::size_t mid = nb / 2;
  if (nb >= 16) {
    EXPECT_LT(at(stages - 1, mid) - at(0, mid), static_cast<long>(6 * stages * steps));
  }
}

}  // namespace

TEST(BandSweep, ScheduleHasEveryTaskOnceInItsOrder) {
  for (std::size_t steps = 2; steps <= PairForces::kMaxSweepSteps; ++steps)
    for (std::size_t nb = steps + 3; nb <= 40; ++nb) {
      SCOPED_TRACE(std::to_string(nb) + " bands, " + std::to_string(steps) + " steps");
      expect_valid_schedule(nb, steps, PairForces::kHaloBands);
    }
  EXPECT_THROW(sweep_schedule(4, 2, 3), std::invalid_argument);
  EXPECT_THROW(sweep_schedule(20, 3, 1), std::invalid_argument);
}

// next_speed_bound at every step of a fast, dense run, against the largest speed of the next
// drift, u + dt F/m with the SLLOD term (computed here from the state after each step), and
// chained as a sweep of several steps chains it (contact_force_bound against the largest
// contact force of the next loop, the bound two steps ahead against that speed).
TEST(BandSweep, SpeedBoundHoldsStepByStep) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(1200, 0.86, 5, 0.3, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  Simulation sim(p0, box, sp);
  const double rate = 0.05, dt = sp.dt, h = 0.5 * dt;
  // The peculiar velocities of the next drift: the first half kick with the forces of the step.
  auto drift_speed2 = [&](const Simulation& s) {
    const Particles& p = s.particles();
    double m2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double ux = p.ux[i] + h * (p.fx[i] / p.mass - rate * p.uy[i]);
      const double uy = p.uy[i] + h * p.fy[i] / p.mass;
      m2 = std::max(m2, ux * ux + uy * uy);
    }
    return m2;
  };
  // V_k: the largest speed of step k's drift, from the state after step k - 1; f_k: the
  // largest contact force of step k's loop. The bound from (V_k, f_k, V_{k+1}) is for V_{k+2}.
  sim.sllod_step(rate, false);
  double speed_before = std::sqrt(drift_speed2(sim));  // V_2
  sim.sllod_step(rate, false);
  double tightest = 0, tightest_force = 0, tightest_chained = 0;
  double chained = -1;  // the chained bound on this iteration's V_{k+2}, from the one before
  for (int k = 2; k < 200; ++k) {
    const double speed_now = std::sqrt(drift_speed2(sim));  // V_{k+1}
    const double force_before = std::sqrt(sim.pair_forces().total().max_force2);  // f_k
    sim.sllod_step(rate, false);
    const double speed_next = std::sqrt(drift_speed2(sim));  // V_{k+2}
    SpeedBoundInputs in;
    in.speed_before = speed_before;
    in.force_before = force_before;
    in.speed_now = speed_now;
    in.neighbours = sim.pair_forces().max_neighbours();
    in.mass = p0.mass;
    in.shear_rate = rate;
    in.dt = dt;
    in.max_diameter = 1.0;
    in.skin = sp.skin;
    const double bound = next_speed_bound(in, sp.contact);
    ASSERT_LE(speed_next, bound) << "step " << k;
    tightest = std::max(tightest, speed_next / bound);
    const double force_bound = contact_force_bound(in, sp.contact);  // on f_{k+1}
    const double force_next = std::sqrt(sim.pair_forces().total().max_force2);
    ASSERT_LE(force_next, force_bound) << "step " << k;
    tightest_force = std::max(tightest_force, force_next / force_bound);
    if (chained >= 0) {
      ASSERT_LE(speed_next, chained) << "step " << k;
      tightest_chained = std::max(tightest_chained, speed_next / chained);
    }
    SpeedBoundInputs ahead = in;  // V_{k+3} from V_{k+1}, the bound on f_{k+1}, the bound on V_{k+2}
    ahead.speed_before = speed_now;
    ahead.force_before = force_bound;
    ahead.speed_now = bound;
    chained = next_speed_bound(ahead, sp.contact);
    speed_before = speed_now;
  }
  std::printf("largest speed / bound: %.3f, force / bound %.3f, speed / chained bound %.3f\n", tightest,
              tightest_force, tightest_chained);
  EXPECT_GT(tightest, 0.1);  // a bound, not a wall: sweeps stay possible
  EXPECT_GT(tightest_chained, 0.01);
}

// The same stretches with sweeps of up to 2, 3 and 4 steps, without sweeps, and as single
// steps: the same bits.
TEST(BandSweep, GivesTheBitsOfOneStepPerSweep) {
  LeesEdwardsBox box0;
  SimulationParams sp;
  sp.contact.mu = 0.5;
  // A random state with its overlaps relaxed by FIRE (those of a random state make speeds of
  // order 1 and lists that last a few steps: sweeps of two steps at most), sheared fast
  // enough that the affine part of the skin criterion rebuilds the list every hundred steps.
  Simulation relaxed(random_moving_state(3000, 0.82, 31, 0.0, box0), box0, sp);
  FireOptions fire;
  fire.force_tolerance = 1e-4;
  fire.max_iterations = 1000;  // far from converged, but calm enough
  fire_minimize(relaxed, fire);
  const Particles p0 = relaxed.particles();
  const LeesEdwardsBox box = relaxed.box();
  SimulationParams no_sweeps = sp;
  no_sweeps.band_sweeps = false;
  Simulation plain(p0, box, no_sweeps), single(p0, box, no_sweeps);
  std::vector<Simulation> swept;
  for (int steps = 2; steps <= static_cast<int>(PairForces::kMaxSweepSteps); ++steps) {
    sp.sweep_steps = steps;
    swept.emplace_back(p0, box, sp);
  }
  const std::vector<std::pair<double, int>> stretches = {{1e-2, 1}, {1e-2, 150}, {2e-2, 77}, {-1e-2, 2}, {-1e-2, 96}};
  for (const auto& [rate, count] : stretches) {
    for (Simulation& s : swept) s.sllod_steps(rate, count, true);
    plain.sllod_steps(rate, count, true);
    for (int k = 0; k < count; ++k) single.sllod_step(rate, k + 1 == count);
    for (Simulation& s : swept) EXPECT_EQ(measure(s).shear_stress, measure(plain).shear_stress);
  }
  EXPECT_EQ(plain.sweeps(), 0);
  expect_same_state(single, plain);
  for (const Simulation& s : swept) {
    SCOPED_TRACE("sweeps of up to " + std::to_string(s.params().sweep_steps) + " steps");
    EXPECT_TRUE(s.pair_forces().banded());
    EXPECT_GT(s.sweeps(), 20);
    EXPECT_GT(s.swept_steps(), 200) << "of 326 steps";
    if (s.params().sweep_steps > 2) {
      EXPECT_GT(s.swept_steps(), 2 * s.sweeps() + 10) << "sweeps of more than two steps";
    }
    EXPECT_GE(s.neighbors().builds(), 4) << "the run must cross list rebuilds";
    std::printf("up to %d steps per sweep: %lld sweeps, %lld steps of 326 in them, %lld list builds\n",
                s.params().sweep_steps, static_cast<long long>(s.sweeps()), static_cast<long long>(s.swept_steps()),
                static_cast<long long>(s.neighbors().builds() - 1));
    expect_same_state(plain, s);
    EXPECT_EQ(s.shear_work, plain.shear_work);
    EXPECT_EQ(s.dissipated_energy, plain.dissipated_energy);
  }
}

TEST(BandSweep, RestoredListHasTheBandsOfItsBuild) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(3000, 0.82, 8, 0.05, box);
  SimulationParams sp;
  Simulation sim(p0, box, sp);
  sim.sllod_steps(1e-3, 40, false);
  const NeighborList& list = sim.neighbors();
  ASSERT_GE(list.bands().size(), 7u);
  NeighborList copy(sp.skin, 1.0);
  copy.restore(list.save(), sim.particles(), sim.box());
  EXPECT_EQ(copy.bands(), list.bands());
  EXPECT_EQ(copy.start(), list.start());
}
