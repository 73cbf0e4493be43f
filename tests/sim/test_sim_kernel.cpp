// The fast kernel (PairForces over the NeighborList) against the O(N^2) reference of
// reference_forces.hpp on random dense states with Lees-Edwards offsets, shear, random spins
// and planted contact histories: forces, torques, virial sums, updated u_t, with one and two
// threads and after permuting the particles. Also Newton's third law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

struct KernelResult {
  std::vector<double> fx, fy, torque;  // by id
  ContactSums sums;
  std::map<IdPair, double> ut_next;    // live contacts only
};

// Plants u_t = planted_ut(ids) in every slot, evaluates the kernel once.
KernelResult run_kernel(Simulation& sim, const ContactParams& law, double rate, int threads) {
  Particles& p = sim.particles();
  NeighborList& list = sim.neighbors();
  auto& ut = list.tangential_displacement();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      ut[static_cast<std::size_t>(k)] = planted_ut(p.id[i], p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]);
  KernelResult r;
  r.sums = sim.pair_forces().compute(p, list, sim.box(), law, ForceRequest{rate, 0.05, true, true}, threads);
  r.fx = by_id(p, p.fx);
  r.fy = by_id(p, p.fy);
  r.torque = by_id(p, p.torque);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)]);
      if (ut[static_cast<std::size_t>(k)] != 0.0) r.ut_next[ordered(p.id[i], p.id[j])] = ut[static_cast<std::size_t>(k)];
    }
  return r;
}

void expect_matches_reference(const KernelResult& k, const ReferenceForces& ref, double tol) {
  const std::size_t n = ref.fx.size();
  for (std::size_t a = 0; a < n; ++a) {
    EXPECT_NEAR(k.fx[a], ref.fx[a], tol) << "id " << a;
    EXPECT_NEAR(k.fy[a], ref.fy[a], tol) << "id " << a;
    EXPECT_NEAR(k.torque[a], ref.torque[a], tol) << "id " << a;
  }
  EXPECT_EQ(k.sums.contacts, static_cast<std::int64_t>(ref.pairs.size()));
  const double vtol = tol * double(n);
  EXPECT_NEAR(k.sums.virial_xx, ref.virial_xx, vtol);
  EXPECT_NEAR(k.sums.virial_xy, ref.virial_xy, vtol);
  EXPECT_NEAR(k.sums.virial_yx, ref.virial_yx, vtol);
  EXPECT_NEAR(k.sums.virial_yy, ref.virial_yy, vtol);
  std::size_t live = 0;
  for (const auto& c : ref.pairs) {
    if (c.ut_next == 0.0) continue;
    ++live;
    const auto it = k.ut_next.find({c.id_a, c.id_b});
    ASSERT_NE(it, k.ut_next.end()) << "contact " << c.id_a << "-" << c.id_b << " lost its history";
    EXPECT_NEAR(it->second, c.ut_next, 1e-15) << "contact " << c.id_a << "-" << c.id_b;
  }
  EXPECT_EQ(k.ut_next.size(), live);  // and histories of non-contacts were discarded
}

ContactParams frictional_law() {
  ContactParams law;
  law.mu = 0.5;  // with planted |u_t| <= 0.02 both sticking and sliding contacts occur
  return law;
}

ReferenceForces reference_for(const Simulation& sim, const ContactParams& law, double rate) {
  return reference_forces(sim.particles(), sim.box().length, sim.box().offset, law, rate, 0.05, planted_ut);
}

}  // namespace

class KernelVersusReference : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(KernelVersusReference, ForcesTorquesVirialAndHistoryAgree) {
  const auto [n, strain] = GetParam();
  LeesEdwardsBox box;
  Particles p = random_moving_state(n, 0.85, 1234 + n, 0.1, box);
  box.offset = 0;
  box.shear_by(strain);
  SimulationParams sp;
  sp.contact = frictional_law();
  Simulation sim(p, box, sp);
  const double rate = 0.05;
  const ReferenceForces ref = reference_for(sim, sp.contact, rate);
  ASSERT_GT(ref.pairs.size(), static_cast<std::size_t>(n));  // dense: many contacts
  std::size_t sliding = 0, cross = 0;
  for (const auto& c : ref.pairs) {
    sliding += c.sliding;
    cross += std::abs(c.dy) < std::abs(sim.particles().y[row_of(sim.particles(), c.id_a)] -
                                       sim.particles().y[row_of(sim.particles(), c.id_b)]) - 1e-12;
  }
  EXPECT_GT(sliding, 0u);
  EXPECT_LT(sliding, ref.pairs.size());
  EXPECT_GT(cross, 0u);  // contacts across the sheared boundary are exercised

  const KernelResult one = run_kernel(sim, sp.contact, rate, 1);
  // From 4 bands of rows on, one thread runs the loop band by band with halos (PairForces).
  EXPECT_EQ(sim.pair_forces().banded(), n >= 2000);
  expect_matches_reference(one, ref, 1e-12);
  // Newton's third law: the forces sum to zero.
  EXPECT_NEAR(std::accumulate(one.fx.begin(), one.fx.end(), 0.0), 0.0, 1e-12);
  EXPECT_NEAR(std::accumulate(one.fy.begin(), one.fy.end(), 0.0), 0.0, 1e-12);

  const KernelResult two = run_kernel(sim, sp.contact, rate, 2);
  expect_matches_reference(two, ref, 1e-12);

  // A permuted copy of the same state: the build sorts by cell and id, so the result is the
  // same bit for bit, whatever the input order.
  std::vector<std::int32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  SplitMix64 rng{99};
  for (std::size_t k = order.size() - 1; k > 0; --k) std::swap(order[k], order[rng.next() % (k + 1)]);
  Particles shuffled = sim.particles();
  shuffled.permute(order);
  Simulation sim2(shuffled, sim.box(), sp);
  const KernelResult perm = run_kernel(sim2, sp.contact, rate, 1);
  EXPECT_EQ(perm.fx, one.fx);
  EXPECT_EQ(perm.fy, one.fy);
  EXPECT_EQ(perm.torque, one.torque);
  EXPECT_EQ(perm.ut_next, one.ut_next);
  const KernelResult perm2 = run_kernel(sim2, sp.contact, rate, 2);
  EXPECT_EQ(perm2.fx, two.fx);
  EXPECT_EQ(perm2.torque, two.torque);
}

// N = 24 uses the brute-force path of the list builder (fewer than 4 cells a side), N = 600
// the cell list, N = 2000 also the one-thread loop by bands (7 bands, halos for bands 1-3 and
// the last band); strains give offsets 0, 0.3 L, 0.5 L and 0.25 L.
INSTANTIATE_TEST_SUITE_P(RandomDense, KernelVersusReference,
                         ::testing::Combine(::testing::Values(24, 600, 2000), ::testing::Values(0.0, 0.3, 0.5, 17.25)));

TEST(KernelVersusReference, UnclippedFrictionlessAndUndampedLaws) {
  LeesEdwardsBox box;
  Particles p = random_moving_state(200, 0.85, 77, 0.2, box);
  box.shear_by(0.37);
  for (int variant = 0; variant < 3; ++variant) {
    ContactParams law = frictional_law();
    if (variant == 0) law.normal_force = NormalForce::unclipped;
    if (variant == 1) law.mu = 0.0;
    if (variant == 2) law.eta_n = law.eta_t = 0.0, law.mu = 2.0, law.kt = 0.5;
    SimulationParams sp;
    sp.contact = law;
    Simulation sim(p, box, sp);
    const KernelResult k = run_kernel(sim, law, -0.02, 2);
    expect_matches_reference(k, reference_for(sim, law, -0.02), 1e-12);
  }
}
