// Two-step sweeps (Simulation::sllod_steps at one thread; sim/core/two_step_sweep.hpp): the
// task order meets its rules, the speed bound that allows a sweep holds step by step in a
// violent run, a run with sweeps gives the bits of the same run without them (through list
// rebuilds, changes of rate and observed steps), and a restored list has the bands of its build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "same_state.hpp"
#include "sim/observe/observables.hpp"
#include "sim/integrate/speed_bound.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

// The rules of two_step_sweep.hpp, checked on the order the schedule gives.
void expect_valid_schedule(std::size_t nb) {
  const std::vector<SweepTask> order = two_step_schedule(nb);
  ASSERT_EQ(order.size(), 4 * nb);
  std::vector<long> when(4 * nb, -1);
  for (std::size_t t = 0; t < order.size(); ++t) {
    const std::size_t slot = static_cast<std::size_t>(order[t].stage) * nb + order[t].band;
    ASSERT_LT(order[t].band, nb);
    EXPECT_EQ(when[slot], -1) << "task twice";
    when[slot] = static_cast<long>(t);
  }
  auto at = [&](int stage, std::size_t k) { return when[static_cast<std::size_t>(stage) * nb + k]; };
  const std::size_t last = nb - 1;
  for (std::size_t k = 0; k < nb; ++k) {
    for (int loop : {0, 2}) {
      if (k >= 2) {
        EXPECT_GT(at(loop, k), at(loop, k - 1)) << "band " << k << ": reactions of the band below first";
      }
      if (loop == 2) {  // reads the new positions of its band and the next (band 0: and the last)
        EXPECT_GT(at(2, k), at(1, k));
        if (k < last) {
          EXPECT_GT(at(2, k), at(1, k + 1));
        }
        if (k == 0) {
          EXPECT_GT(at(2, 0), at(1, last));
        }
      }
    }
    for (int pass : {1, 3}) {  // after every loop of the step before that adds to or reads band k
      EXPECT_GT(at(pass, k), at(pass - 1, k));
      if (k > 0) {
        EXPECT_GT(at(pass, k), at(pass - 1, k - 1));
      }
      if (k == last) {
        EXPECT_GT(at(pass, k), at(pass - 1, 0));
      }
    }
  }
  // The stages trail each other: a middle band's four tasks lie within a few bands' tasks.
  const std::size_t mid = nb / 2;
  if (nb >= 12) {
    EXPECT_LT(at(3, mid) - at(0, mid), 24);
  }
}

}  // namespace

TEST(TwoStepSweep, ScheduleHasEveryTaskOnceInItsOrder) {
  for (std::size_t nb = 4; nb <= 40; ++nb) {
    SCOPED_TRACE(std::to_string(nb) + " bands");
    expect_valid_schedule(nb);
  }
  EXPECT_THROW(two_step_schedule(3), std::invalid_argument);
}

// next_speed_bound at every step of a fast, dense run, against the largest speed of the next
// drift, u + dt F/m with the SLLOD term (computed here from the state after each step).
TEST(TwoStepSweep, SpeedBoundHoldsStepByStep) {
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
  double tightest = 0;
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
    speed_before = speed_now;
  }
  std::printf("largest speed / bound: %.3f\n", tightest);
  EXPECT_GT(tightest, 0.1);  // a bound, not a wall: sweeps stay possible
}

// The same stretches with and without sweeps, and as single steps: the same bits.
TEST(TwoStepSweep, GivesTheBitsOfOneStepPerSweep) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(3000, 0.82, 31, 0.02, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  SimulationParams no_sweeps = sp;
  no_sweeps.two_step_sweeps = false;
  Simulation swept(p0, box, sp), plain(p0, box, no_sweeps), single(p0, box, no_sweeps);
  const std::vector<std::pair<double, int>> stretches = {{1e-3, 1}, {1e-3, 150}, {2e-3, 77}, {-1e-3, 2}, {-1e-3, 96}};
  for (const auto& [rate, count] : stretches) {
    swept.sllod_steps(rate, count, true);
    plain.sllod_steps(rate, count, true);
    for (int k = 0; k < count; ++k) single.sllod_step(rate, k + 1 == count);
    EXPECT_EQ(measure(swept).shear_stress, measure(plain).shear_stress);
  }
  EXPECT_TRUE(swept.pair_forces().banded());
  EXPECT_GT(swept.two_step_sweeps(), 40);
  EXPECT_EQ(plain.two_step_sweeps(), 0);
  EXPECT_GE(swept.neighbors().builds(), 3) << "the run must cross list rebuilds";
  expect_same_state(plain, swept);
  expect_same_state(single, swept);
}

TEST(TwoStepSweep, RestoredListHasTheBandsOfItsBuild) {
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
