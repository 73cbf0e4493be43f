// The threaded force loop and the threaded integrator passes against one thread.
// Threads own contiguous row ranges; reactions on partners beyond a range are added by the
// partner's owner after a barrier. Every thread count must give the forces of one thread up
// to the order of the sums (round-off), the same u_t update exactly, and the same bits on a
// second call with the same thread count. The fused first kick + drift + wrap of sllod.hpp
// is checked against the SLLOD update written out again (paper Eqs. 3-4, docs/MODEL.md section 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/integrate/sllod.hpp"
#include "same_state.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

struct Evaluation {
  std::vector<double> fx, fy, torque, ut;  // forces by row, u_t by slot
  ContactSums sums;
  std::size_t foreign = 0;
};

Evaluation evaluate(const Simulation& base, int threads) {
  Simulation sim = base;
  Particles& p = sim.particles();
  NeighborList& list = sim.neighbors();
  auto& ut = list.tangential_displacement();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      ut[static_cast<std::size_t>(k)] = planted_ut(p.id[i], p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]);
  ContactParams law;
  law.mu = 0.5;
  Evaluation e;
  e.sums = sim.pair_forces().compute(p, list, sim.box(), law, ForceRequest{0.05, 0.05, true, true, true}, threads);
  e.fx = p.fx;
  e.fy = p.fy;
  e.torque = p.torque;
  e.ut = ut;
  e.foreign = sim.pair_forces().foreign_reactions();
  return e;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

class ThreadedKernel : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(ThreadedKernel, EveryThreadCountGivesTheOneThreadForces) {
  const auto [n, strain] = GetParam();
  LeesEdwardsBox box;
  Particles p = random_moving_state(n, 0.85, 77 + n, 0.1, box);
  box.shear_by(strain);
  SimulationParams sp;
  const Simulation sim(p, box, sp);
  const Evaluation one = evaluate(sim, 1);
  ASSERT_GT(one.sums.contacts, n);  // dense
  EXPECT_EQ(one.foreign, 0u);
  const double scale = max_abs(one.fx);
  ASSERT_GT(scale, 0.0);
  for (int threads : {2, 3, 4, 7}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Evaluation t = evaluate(sim, threads);
    EXPECT_GT(t.foreign, 0u);  // reactions crossed between owner ranges: that path is exercised
    for (std::size_t i = 0; i < one.fx.size(); ++i) {
      EXPECT_NEAR(t.fx[i], one.fx[i], 1e-13 * scale) << "row " << i;
      EXPECT_NEAR(t.fy[i], one.fy[i], 1e-13 * scale) << "row " << i;
      EXPECT_NEAR(t.torque[i], one.torque[i], 1e-13 * scale) << "row " << i;
    }
    EXPECT_EQ(t.ut, one.ut);  // each slot's update does not depend on the split
    EXPECT_EQ(t.sums.contacts, one.sums.contacts);
    const double vscale = std::fabs(one.sums.virial_xx) + std::fabs(one.sums.virial_yy);
    EXPECT_NEAR(t.sums.virial_xy, one.sums.virial_xy, 1e-12 * vscale);
    EXPECT_NEAR(t.sums.virial_xx, one.sums.virial_xx, 1e-12 * vscale);
    EXPECT_NEAR(t.sums.elastic_energy, one.sums.elastic_energy, 1e-12 * std::fabs(one.sums.elastic_energy));
    EXPECT_NEAR(t.sums.dissipated, one.sums.dissipated, 1e-12 * std::fabs(one.sums.dissipated) + 1e-18);
    // Newton's third law holds for the split sums too.
    EXPECT_NEAR(std::accumulate(t.fx.begin(), t.fx.end(), 0.0), 0.0, 1e-12 * scale * n);
    EXPECT_NEAR(std::accumulate(t.fy.begin(), t.fy.end(), 0.0), 0.0, 1e-12 * scale * n);
    // Deterministic for a given thread count.
    const Evaluation again = evaluate(sim, threads);
    EXPECT_EQ(again.fx, t.fx);
    EXPECT_EQ(again.fy, t.fy);
    EXPECT_EQ(again.torque, t.torque);
  }
}

// N = 24: the brute-force list (every later row is a partner); N = 600 and 3000: cell lists
// whose rows wrap through the sheared boundary (strain 0.3 puts the offset at 0.3 L).
INSTANTIATE_TEST_SUITE_P(States, ThreadedKernel,
                         ::testing::Combine(::testing::Values(24, 600, 3000), ::testing::Values(0.0, 0.3)));

// The fused pass against the SLLOD update written out: u_x += dt/2 (F_x/m - rate u_y),
// u_y += dt/2 F_y/m, omega += dt/2 tau/I, then x += dt (u_x + rate (y + dt u_y / 2)),
// y += dt u_y, wrapped through the Lees-Edwards boundary.
TEST(FusedKickDrift, MatchesTheSllodUpdateForAnyThreadCount) {
  LeesEdwardsBox box0;
  Particles p0 = random_moving_state(3000, 0.8, 5, 0.3, box0);
  box0.shear_by(0.37);
  SplitMix64 rng{11};
  for (std::size_t i = 0; i < p0.size(); ++i) {
    p0.fx[i] = 2 * rng.uniform() - 1;
    p0.fy[i] = 2 * rng.uniform() - 1;
    p0.torque[i] = 2 * rng.uniform() - 1;
  }
  // Some grains right at the edges, so that the wrap through every side is exercised.
  p0.y[0] = box0.length - 1e-3, p0.uy[0] = 0.5;
  p0.y[1] = 1e-3, p0.uy[1] = -0.5;
  p0.x[2] = box0.length - 1e-3, p0.ux[2] = 0.5;
  p0.x[3] = 1e-3, p0.ux[3] = -0.5;
  const double dt = 0.05, rate = 0.02;
  LeesEdwardsBox expected_box = box0;
  expected_box.shear_by(rate * dt);
  Particles ref = p0;
  double sum_uxuy = 0, max2 = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double uy_old = ref.uy[i];
    ref.ux[i] += 0.5 * dt * (ref.fx[i] / ref.mass - rate * uy_old);
    ref.uy[i] += 0.5 * dt * ref.fy[i] / ref.mass;
    ref.omega[i] += 0.5 * dt * ref.torque[i] * ref.inv_inertia[i];
    sum_uxuy += ref.ux[i] * ref.uy[i];
    ref.x[i] += dt * (ref.ux[i] + rate * (ref.y[i] + 0.5 * dt * ref.uy[i]));
    ref.y[i] += dt * ref.uy[i];
    max2 = std::max(max2, ref.ux[i] * ref.ux[i] + ref.uy[i] * ref.uy[i]);
    expected_box.wrap(ref.x[i], ref.y[i]);
  }
  Particles one;
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Particles p = p0;
    LeesEdwardsBox box = box0;
    // The pass over each thread's rows, the partial sums added in thread order (as sllod_step).
    box.shear_by(rate * dt);
    DriftSums s;
    const std::size_t n = p.size();
    for (int t = 0; t < threads; ++t) {
      DriftSums q;
      sllod_kick_drift_rows(p, box, dt, rate, n * static_cast<std::size_t>(t) / threads,
                            n * static_cast<std::size_t>(t + 1) / threads, q);
      s.sum_uxuy += q.sum_uxuy;
      s.max_speed2 = std::max(s.max_speed2, q.max_speed2);
    }
    EXPECT_EQ(box.offset, expected_box.offset);
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(p.ux[i], ref.ux[i], 1e-15);
      EXPECT_NEAR(p.uy[i], ref.uy[i], 1e-15);
      EXPECT_NEAR(p.omega[i], ref.omega[i], 1e-15);
      EXPECT_NEAR(p.x[i], ref.x[i], 1e-12);
      EXPECT_NEAR(p.y[i], ref.y[i], 1e-12);
      EXPECT_TRUE(p.x[i] >= 0 && p.x[i] < box.length && p.y[i] >= 0 && p.y[i] < box.length) << i;
    }
    EXPECT_NEAR(s.sum_uxuy, sum_uxuy, 1e-12 * std::fabs(sum_uxuy) + 1e-15);
    EXPECT_NEAR(s.max_speed2, max2, 1e-15);
    if (threads == 1) {
      one = p;
    } else {  // per-grain updates: the split cannot change a bit
      EXPECT_EQ(p.x, one.x);
      EXPECT_EQ(p.ux, one.ux);
      EXPECT_EQ(p.y, one.y);
    }
  }
}

}  // namespace

// The threaded step (one parallel region per step, the owner rows of the force loop for every
// pass, list rebuilds inside the region) against the one-thread step over a run long enough
// to rebuild the list several times: the same trajectory up to round-off, the same energy
// bookkeeping, and the same bits when repeated with the same thread count.
TEST(ThreadedStep, FollowsTheOneThreadTrajectoryThroughListRebuilds) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(900, 0.7, 4242, 0.2, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  sp.skin = 0.05;  // rebuilds every few tens of steps at this speed
  const double rate = 1e-2;
  auto run = [&](int threads) {
    SimulationParams q = sp;
    q.threads = threads;
    Simulation sim(p0, box, q);
    const auto builds0 = sim.neighbors().builds();
    for (int s = 0; s < 200; ++s) sim.sllod_step(rate, s % 50 == 49);
    EXPECT_GE(sim.neighbors().builds() - builds0, 4) << "the run must cross list rebuilds";
    return sim;
  };
  const Simulation one = run(1);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Simulation many = run(threads);
    const Particles &a = one.particles(), &b = many.particles();
    ASSERT_EQ(a.size(), b.size());
    const std::vector<double> ax = by_id(a, a.x), bx = by_id(b, b.x), auy = by_id(a, a.uy), buy = by_id(b, b.uy);
    for (std::size_t k = 0; k < ax.size(); ++k) {
      ASSERT_NEAR(ax[k], bx[k], 1e-9) << "particle id " << k;
      ASSERT_NEAR(auy[k], buy[k], 1e-9) << "particle id " << k;
    }
    EXPECT_NEAR(one.shear_work, many.shear_work, 1e-9 * std::fabs(one.shear_work));
    EXPECT_NEAR(one.dissipated_energy, many.dissipated_energy, 1e-9 * std::fabs(one.dissipated_energy));
    EXPECT_EQ(one.last_sums().contacts, many.last_sums().contacts);
    const Simulation again = run(threads);
    EXPECT_EQ(by_id(again.particles(), again.particles().x), bx) << "same thread count, same bits";
    EXPECT_EQ(again.shear_work, many.shear_work);
  }
}

// A stretch of steps is one parallel region (sllod_steps): each thread carries its own box,
// strain and displacement bound, and each second kick moves into the next step's first pass.
// With list rebuilds inside the stretches it must give the bits of the same steps taken one
// by one with the same thread count (ThreadSanitizer runs this too, .ci/checks.sh).
TEST(ThreadedStretch, GivesTheBitsOfSingleStepsWithTheSameThreads) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(900, 0.7, 4243, 0.2, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  sp.skin = 0.05;
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    sp.threads = threads;
    Simulation single(p0, box, sp), stretched(p0, box, sp);
    const auto builds0 = single.neighbors().builds();
    for (int chunk : {1, 49, 50, 100}) {
      for (int k = 0; k < chunk; ++k) single.sllod_step(1e-2, k + 1 == chunk);
      stretched.sllod_steps(1e-2, chunk, true);
    }
    EXPECT_GE(single.neighbors().builds() - builds0, 4) << "the run must cross list rebuilds";
    expect_same_state(single, stretched);
  }
}

// The stress-control feedback inside a threaded stretch: every thread updates its rate from
// the same sums once every thread has published its loop's end (no serial part); the same bits as threaded
// single steps with the rate updated between them, at 2 and 3 threads (in the TSan set).
TEST(ThreadedStretch, StressFeedbackGivesTheBitsOfSingleStepsWithTheSameThreads) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(900, 0.7, 4244, 0.2, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  sp.skin = 0.05;
  Simulation::StressFeedback law;
  law.target_stress = 1e-3;
  law.Q = 0.5;
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    sp.threads = threads;
    Simulation single(p0, box, sp), stretched(p0, box, sp);
    double rate_single = 1e-2, rate_stretched = 1e-2;
    for (int chunk : {1, 49, 64}) {
      for (int k = 0; k < chunk; ++k) {
        rate_single = step_then_feedback(single, rate_single, law, k + 1 == chunk);
      }
      stretched.sllod_steps(rate_stretched, chunk, true, law);
      rate_stretched = stretched.next_shear_rate();
      EXPECT_EQ(rate_stretched, rate_single);
    }
    EXPECT_NE(rate_single, 1e-2);
    expect_same_state(single, stretched);
  }
}

// PairForces::shared_rows: every partner that a thread's loop reads beyond its own rows lies
// in a shared range of the thread that owns it (those rows move only after the earlier
// threads' loops; any other row may move as soon as its owner's loop is done). The ranges are
// sorted, disjoint, inside the owner's rows, and few (the cell rows at the range ends and,
// for the last thread, the top cell row across the periodic boundary).
TEST(ThreadedStretch, SharedRowsHoldEveryPartnerReadAcrossThreads) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(3000, 0.8, 4245, 0.2, box);
  SimulationParams sp;
  Simulation sim(p0, box, sp);
  const NeighborList& list = sim.neighbors();
  for (int threads : {2, 3, 5}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    PairForces forces;
    forces.plan(list, sim.particles().size(), threads);
    const auto& bounds = forces.owner_bounds();
    std::size_t crossing = 0, shared = 0;
    for (int t = 0; t < threads; ++t) {
      const auto& ranges = forces.shared_rows(t);
      if (t == 0) {
        EXPECT_TRUE(ranges.empty());
      }
      EXPECT_LE(ranges.size(), 3u);
      for (std::size_t r = 0; r < ranges.size(); ++r) {
        EXPECT_LT(ranges[r].first, ranges[r].second);
        EXPECT_GE(ranges[r].first, bounds[static_cast<std::size_t>(t)]);
        EXPECT_LE(ranges[r].second, bounds[static_cast<std::size_t>(t) + 1]);
        if (r > 0) {
          EXPECT_GT(ranges[r].first, ranges[r - 1].second);
        }
        shared += ranges[r].second - ranges[r].first;
      }
      for (std::size_t i = bounds[static_cast<std::size_t>(t)]; i < bounds[static_cast<std::size_t>(t) + 1]; ++i)
        for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k) {
          const auto j = static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)]);
          if (j < bounds[static_cast<std::size_t>(t) + 1]) continue;
          ++crossing;
          const int owner = static_cast<int>(std::upper_bound(bounds.begin(), bounds.end(), j) - bounds.begin()) - 1;
          const auto& r = forces.shared_rows(owner);
          const bool inside = std::any_of(r.begin(), r.end(), [j](const auto& x) { return j >= x.first && j < x.second; });
          EXPECT_TRUE(inside) << "partner " << j << " of row " << i << " (thread " << t << ", owner " << owner << ")";
        }
    }
    EXPECT_GT(crossing, 0u);
    EXPECT_LT(shared, sim.particles().size() / 2) << "shared rows must be the few at the range ends";
  }
}
