// The threaded force loop and the threaded integrator passes against one thread.
// Threads own contiguous ranges of whole row blocks; forces on rows that earlier threads also
// reach are held back and added after a barrier in the serial order, and the sums are taken by
// row block. Every thread count and every split of the rows must therefore give the bits of
// one thread: forces, u_t, the contact sums, and whole trajectories through list rebuilds.
// The fused first kick + drift + wrap of sllod.hpp is checked against the SLLOD update
// written out again (paper Eqs. 3-4, MODEL.md section 3), and the balance of the split
// against cores of known speed.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sim/core/thread_balance.hpp"
#include "sim/integrate/sllod.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

struct Evaluation {
  std::vector<double> fx, fy, torque, ut;  // forces by row, u_t by slot
  ContactSums sums;
  std::vector<std::int32_t> contact_pairs;
  std::size_t held = 0;
};

// The state with planted springs, so that the tangential forces and torques are not zero.
Simulation with_planted_springs(const Simulation& base) {
  Simulation sim = base;
  const Particles& p = sim.particles();
  NeighborList& list = sim.neighbors();
  auto& ut = list.tangential_displacement();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      ut[static_cast<std::size_t>(k)] = planted_ut(p.id[i], p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]);
  return sim;
}

const ForceRequest kObserved{0.05, 0.05, true, true, true};

ContactParams friction_law() {
  ContactParams law;
  law.mu = 0.5;
  return law;
}

Evaluation collect(Simulation& sim, const ContactSums& sums) {
  Evaluation e;
  e.sums = sums;
  e.fx = sim.particles().fx;
  e.fy = sim.particles().fy;
  e.torque = sim.particles().torque;
  e.ut = sim.neighbors().tangential_displacement();
  e.contact_pairs = sim.pair_forces().contact_pairs();
  e.held = sim.pair_forces().held_forces();
  return e;
}

// A real team of OpenMP threads with the equal split.
Evaluation evaluate(const Simulation& base, int threads) {
  Simulation sim = with_planted_springs(base);
  const ContactSums sums =
      sim.pair_forces().compute(sim.particles(), sim.neighbors(), sim.box(), friction_law(), kObserved, threads);
  return collect(sim, sums);
}

// The protocol of a team run one part after the other, with a given split: every thread's
// rows first, then every thread's merge (what the barrier between them guarantees).
Evaluation evaluate_split(const Simulation& base, const std::vector<double>& shares) {
  Simulation sim = with_planted_springs(base);
  PairForces& f = sim.pair_forces();
  const int threads = static_cast<int>(shares.size());
  f.plan(sim.neighbors(), sim.particles().size(), threads, &shares);
  for (int t = 0; t < threads; ++t) f.compute_rows(t, sim.particles(), sim.neighbors(), sim.box(), friction_law(), kObserved);
  for (int t = 0; t < threads; ++t) f.merge_rows(t, sim.particles());
  return collect(sim, f.finish(kObserved, sim.particles().size()));
}

void expect_same_bits(const Evaluation& t, const Evaluation& one) {
  EXPECT_EQ(t.fx, one.fx);
  EXPECT_EQ(t.fy, one.fy);
  EXPECT_EQ(t.torque, one.torque);
  EXPECT_EQ(t.ut, one.ut);
  EXPECT_EQ(t.contact_pairs, one.contact_pairs);
  EXPECT_EQ(t.sums.contacts, one.sums.contacts);
  EXPECT_EQ(t.sums.virial_xy, one.sums.virial_xy);
  EXPECT_EQ(t.sums.virial_yx, one.sums.virial_yx);
  EXPECT_EQ(t.sums.virial_xx, one.sums.virial_xx);
  EXPECT_EQ(t.sums.virial_yy, one.sums.virial_yy);
  EXPECT_EQ(t.sums.elastic_energy, one.sums.elastic_energy);
  EXPECT_EQ(t.sums.dissipated, one.sums.dissipated);
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

class ThreadedKernel : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(ThreadedKernel, EveryThreadCountAndSplitGivesTheOneThreadBits) {
  const auto [n, strain] = GetParam();
  LeesEdwardsBox box;
  Particles p = random_moving_state(n, 0.85, 77 + n, 0.1, box);
  box.shear_by(strain);
  SimulationParams sp;
  const Simulation sim(p, box, sp);
  const Evaluation one = evaluate(sim, 1);
  ASSERT_GT(one.sums.contacts, n);  // dense
  EXPECT_EQ(one.held, 0u);
  const double scale = max_abs(one.fx);
  ASSERT_GT(scale, 0.0);
  // Newton's third law: the forces of each contact cancel.
  EXPECT_NEAR(std::accumulate(one.fx.begin(), one.fx.end(), 0.0), 0.0, 1e-12 * scale * n);
  EXPECT_NEAR(std::accumulate(one.fy.begin(), one.fy.end(), 0.0), 0.0, 1e-12 * scale * n);
  for (int threads : {2, 3, 4, 7}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Evaluation t = evaluate(sim, threads);
    // N = 24 is one row block: one thread takes it all. Otherwise forces were held back
    // across the ranges: that path is exercised.
    if (n > static_cast<int>(kRowBlock)) {
      EXPECT_GT(t.held, 0u);
    }
    expect_same_bits(t, one);
  }
  // Uneven splits, an empty range at either end, and a split inside the first block row.
  const std::vector<std::vector<double>> splits = {
      {0.1, 0.9}, {0.77, 0.23}, {0.0, 1.0}, {1.0, 0.0}, {0.3, 0.1, 0.6}, {0.01, 0.01, 0.98}};
  for (const auto& shares : splits) {
    SCOPED_TRACE(::testing::PrintToString(shares));
    expect_same_bits(evaluate_split(sim, shares), one);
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
  double one_sum = 0;
  for (int threads : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Particles p = p0;
    LeesEdwardsBox box = box0;
    // The pass over each thread's rows, the partial sums added in thread order (as sllod_step).
    box.shear_by(rate * dt);
    // Ranges of whole row blocks, as PairForces::plan gives them.
    DriftSums s;
    const std::size_t n = p.size();
    std::vector<double> blocks(row_blocks(n), std::nan(""));
    for (int t = 0; t < threads; ++t) {
      auto bound = [&](int k) { return std::min(n, row_blocks(n * static_cast<std::size_t>(k) / threads) * kRowBlock); };
      const DriftSums q = sllod_kick_drift_rows(p, box, dt, rate, bound(t), bound(t + 1), blocks.data());
      s.max_speed2 = std::max(s.max_speed2, q.max_speed2);
    }
    for (double b : blocks) s.sum_uxuy += b;  // every block written, in block order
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
      one_sum = s.sum_uxuy;
    } else {  // per-grain updates and sums by block: the split cannot change a bit
      EXPECT_EQ(p.x, one.x);
      EXPECT_EQ(p.ux, one.ux);
      EXPECT_EQ(p.y, one.y);
      EXPECT_EQ(s.sum_uxuy, one_sum);
    }
  }
}

}  // namespace

// The threaded step (one parallel region per step, the owner rows of the force loop for every
// pass, list rebuilds inside the region, the split following the threads' timings) against the
// one-thread step over a run long enough to rebuild the list several times: the same bits.
// A trajectory of dense frictional grains is chaotic, so a difference of one ulp anywhere in
// 200 steps would show in the positions.
TEST(ThreadedStep, FollowsTheOneThreadTrajectoryBitForBitThroughListRebuilds) {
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
    EXPECT_EQ(a.id, b.id);  // the same memory order
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.ux, b.ux);
    EXPECT_EQ(a.uy, b.uy);
    EXPECT_EQ(a.omega, b.omega);
    EXPECT_EQ(one.neighbors().tangential_displacement(), many.neighbors().tangential_displacement());
    EXPECT_EQ(one.shear_work, many.shear_work);
    EXPECT_EQ(one.dissipated_energy, many.dissipated_energy);
    EXPECT_EQ(one.last_sums().virial_xy, many.last_sums().virial_xy);
    EXPECT_EQ(one.last_sums().contacts, many.last_sums().contacts);
    ASSERT_EQ(many.pair_share().size(), static_cast<std::size_t>(threads));
    double total = 0;
    for (double share : many.pair_share()) total += share;
    EXPECT_NEAR(total, 1.0, 1e-12);
  }
  // The comparison can fail: a step at another rate is another trajectory.
  SimulationParams q = sp;
  Simulation other(p0, box, q);
  for (int s = 0; s < 200; ++s) other.sllod_step(rate * (1 + 1e-12), false);
  EXPECT_NE(by_id(other.particles(), other.particles().x), by_id(one.particles(), one.particles().x));
}

// The split follows the speeds: with cores whose times are share / speed, the shares go to
// the speeds' proportions, and a single slow step moves them by at most a tenth of the way.
TEST(ThreadBalance, SharesFollowTheMeasuredSpeeds) {
  std::vector<double> share = {0.5, 0.5};
  const std::vector<double> speed = {1.0, 0.6};
  for (int step = 0; step < 200; ++step) {
    const std::vector<double> busy = {share[0] / speed[0], share[1] / speed[1]};
    ASSERT_TRUE(rebalance_shares(share, busy));
  }
  EXPECT_NEAR(share[0], 0.625, 1e-6);
  EXPECT_NEAR(share[1], 0.375, 1e-6);
  // One step on which thread 0 was interrupted for ten times its work.
  const std::vector<double> spike = {10 * share[0] / speed[0], share[1] / speed[1]};
  const double before = share[0];
  ASSERT_TRUE(rebalance_shares(share, spike));
  EXPECT_LT(before - share[0], 0.1 * before);
  EXPECT_GT(share[0], 0.5 * before);
  // Three threads, one starved by another process: its share stops at the floor.
  std::vector<double> three = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (int step = 0; step < 500; ++step) {
    const std::vector<double> busy = {three[0], three[1], three[2] / 1e-3};
    ASSERT_TRUE(rebalance_shares(three, busy));
  }
  EXPECT_GE(three[2], 0.2 / 3 * 0.99);
  EXPECT_NEAR(three[0], three[1], 1e-9);
  EXPECT_NEAR(three[0] + three[1] + three[2], 1.0, 1e-12);
  // A thread without a time (no rows) leaves the split as it is.
  std::vector<double> kept = {0.4, 0.6};
  EXPECT_FALSE(rebalance_shares(kept, {0.0, 1.0}));
  EXPECT_EQ(kept, (std::vector<double>{0.4, 0.6}));
}
