// Observables of docs/MODEL.md section 5: contact stresses (paper Eqs. 1-2) against a brute-force
// pair sum, kinetic parts, coordination number and the recursive removal of rattlers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/observe/observables.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {
std::vector<int> rattler_ids(std::size_t n, const std::vector<std::int32_t>& pairs, int z_min) {
  const auto r = find_rattlers(n, pairs, z_min);
  std::vector<int> out;
  for (std::size_t i = 0; i < n; ++i)
    if (r[i]) out.push_back(static_cast<int>(i));
  return out;
}
}  // namespace

TEST(Rattlers, ChainIsRemovedFromItsEnds) {
  // 0-1-2-3: the ends have one contact; removing them leaves 1 and 2 with one each.
  const std::vector<std::int32_t> chain = {0, 1, 1, 2, 2, 3};
  EXPECT_EQ(rattler_ids(4, chain, 2), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(rattler_ids(4, chain, 3), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(rattler_ids(4, chain, 1), (std::vector<int>{}));
}

TEST(Rattlers, TriangleWithADanglingParticle) {
  // Triangle 0-1-2, particle 3 hanging from 0, particle 4 without contacts.
  const std::vector<std::int32_t> g = {0, 1, 1, 2, 2, 0, 0, 3};
  EXPECT_EQ(rattler_ids(5, g, 2), (std::vector<int>{3, 4}));           // the triangle is rigid for mu > 0
  EXPECT_EQ(rattler_ids(5, g, 3), (std::vector<int>{0, 1, 2, 3, 4}));  // but not for mu = 0
}

TEST(Rattlers, RemovalCascadesOnlyAsFarAsNeeded) {
  // K4 (every member has 3 contacts) with a tail 0-4-5: for z_min = 3 the tail goes, K4 stays;
  // particle 0 keeps 3 contacts after losing 4.
  const std::vector<std::int32_t> g = {0, 1, 0, 2, 0, 3, 1, 2, 1, 3, 2, 3, 0, 4, 4, 5};
  EXPECT_EQ(rattler_ids(6, g, 3), (std::vector<int>{4, 5}));
  EXPECT_EQ(rattler_ids(6, g, 2), (std::vector<int>{4, 5}));
  EXPECT_EQ(rattler_ids(6, g, 4), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Observables, CoordinationWithAndWithoutRattlers) {
  // Three mutually touching disks, one disk touching disk 0 only, one free disk.
  const double L = 20.0;
  const double s = 0.98;  // centre spacing: overlap 0.02
  std::vector<Disk> d = {{10.0, 10.0}, {10.0 + s, 10.0}, {10.0 + s / 2, 10.0 + s * 0.8660254037844386},
                         {10.0 - s, 10.0}, {15.0, 15.0}};
  for (double mu : {0.5, 0.0}) {
    SimulationParams sp;
    sp.contact.mu = mu;
    Simulation sim(make_disks(d), make_box(L), sp);
    sim.refresh_forces(0.0, true);
    const Observables o = measure(sim);
    EXPECT_EQ(o.contacts, 4);
    EXPECT_DOUBLE_EQ(o.coordination_number, 2.0 * 4 / 5);
    // mu > 0: z_min = 2 removes 3 and 4 -> 3 contacts among 3 particles; mu = 0: all removed.
    EXPECT_DOUBLE_EQ(o.coordination_number_nonrattler, mu > 0 ? 2.0 : 0.0) << "mu " << mu;
  }
}

TEST(Observables, StressesEqualTheBruteForcePairSum) {
  // A random dense state with shear, spins and planted histories: S = -sum r_x f_y / V and
  // P = sum r . f / (2V) over pairs (minimum image), plus the kinetic parts.
  LeesEdwardsBox box;
  Particles p = random_moving_state(300, 0.85, 5, 0.1, box);
  box.shear_by(0.71);
  SimulationParams sp;
  sp.contact.mu = 0.4;
  Simulation sim(p, box, sp);
  auto& list = sim.neighbors();
  Particles& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      list.tangential_displacement()[static_cast<std::size_t>(k)] =
          planted_ut(q.id[i], q.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]);
  const double rate = 0.02;
  sim.refresh_forces(rate, true);
  const Observables o = measure(sim);
  const ReferenceForces ref = reference_forces(q, sim.box().length, sim.box().offset, sp.contact, rate, 0.0, planted_ut);
  const double V = sim.box().length * sim.box().length;
  double sxy = 0, trace = 0;
  for (const auto& c : ref.pairs) {
    const double r = std::hypot(c.dx, c.dy), nx = c.dx / r, ny = c.dy / r;  // t = (-n_y, n_x)
    const double fx = c.fn * nx - c.ft * ny, fy = c.fn * ny + c.ft * nx;
    sxy += c.dx * fy;
    trace += c.dx * fx + c.dy * fy;
  }
  EXPECT_NEAR(o.shear_stress, -sxy / V, 1e-12);
  EXPECT_NEAR(o.pressure, trace / (2 * V), 1e-12);
  EXPECT_GT(std::abs(o.shear_stress), 1e-6);  // the planted histories make S non-zero
  EXPECT_EQ(o.contacts, static_cast<std::int64_t>(ref.pairs.size()));
  EXPECT_DOUBLE_EQ(o.coordination_number, 2.0 * double(ref.pairs.size()) / double(q.size()));
  double pxpy = 0, p2 = 0, rot = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    pxpy += q.ux[i] * q.uy[i];
    p2 += q.ux[i] * q.ux[i] + q.uy[i] * q.uy[i];
    rot += q.omega[i] * q.omega[i] / q.inv_inertia[i];
  }
  EXPECT_NEAR(o.kinetic_shear_stress, -pxpy / V, 1e-15);
  EXPECT_NEAR(o.kinetic_pressure, p2 / (2 * V), 1e-15);
  EXPECT_NEAR(o.temperature, p2 / (2 * double(q.size())), 1e-15);
  EXPECT_NEAR(o.rotational_energy, rot / 2, 1e-14);
  // Elastic energy: k_n delta^2 / 2 + k_t u_t^2 / 2 over contacts.
  double elastic = 0;
  for (const auto& c : ref.pairs)
    elastic += 0.5 * sp.contact.kn * c.delta * c.delta + 0.5 * sp.contact.kt * planted_ut(c.id_a, c.id_b) * planted_ut(c.id_a, c.id_b);
  EXPECT_NEAR(o.elastic_energy, elastic, 1e-12);
}
