// The random initial state (docs/MODEL.md section 1): N/4 disks of each diameter 0.7, 0.8, 0.9,
// 1.0, the box side from phi, reproducible from the seed, and its overlaps relaxed by FIRE.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

TEST(InitialState, QuarterOfEachDiameterAndBoxFromPhi) {
  for (std::int64_t n : {4, 400, 1000}) {
    LeesEdwardsBox box;
    const Particles p = random_particles(n, 0.82, 9, 0.125, box);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
    std::map<double, int> count;
    double area = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double d = 2 * p.radius[i];
      ++count[std::round(d * 10) / 10];
      area += std::numbers::pi * d * d / 4;
      EXPECT_NEAR(p.inv_inertia[i], 8.0 / (d * d), 1e-12);  // I = m sigma^2 / 8
      EXPECT_GE(p.x[i], 0.0);
      EXPECT_LT(p.x[i], box.length);
      EXPECT_GE(p.y[i], 0.0);
      EXPECT_LT(p.y[i], box.length);
      EXPECT_EQ(p.ux[i], 0.0);
      EXPECT_EQ(p.omega[i], 0.0);
    }
    EXPECT_EQ(count, (std::map<double, int>{{0.7, int(n / 4)}, {0.8, int(n / 4)}, {0.9, int(n / 4)}, {1.0, int(n / 4)}}));
    EXPECT_NEAR(area / box.area(), 0.82, 1e-13);
    // docs/MODEL.md: mean sigma^2 = 0.735, L = sqrt(N pi 0.735 / (4 phi)).
    EXPECT_NEAR(box.length, std::sqrt(double(n) * std::numbers::pi * 0.735 / (4 * 0.82)), 1e-12);
    EXPECT_EQ(box.offset, 0.0);
  }
  LeesEdwardsBox box;
  EXPECT_THROW(random_particles(10, 0.8, 1, 0.125, box), std::invalid_argument);
  EXPECT_THROW(random_particles(-4, 0.8, 1, 0.125, box), std::invalid_argument);
}

TEST(InitialState, SameSeedSameStateBitForBit) {
  LeesEdwardsBox b1, b2, b3;
  const Particles p1 = random_particles(400, 0.7, 123, 0.125, b1);
  const Particles p2 = random_particles(400, 0.7, 123, 0.125, b2);
  const Particles p3 = random_particles(400, 0.7, 124, 0.125, b3);
  EXPECT_EQ(p1.x, p2.x);
  EXPECT_EQ(p1.y, p2.y);
  EXPECT_EQ(p1.radius, p2.radius);
  EXPECT_NE(p1.x, p3.x);
  // And the relaxed states agree bit for bit too.
  SimulationParams sp;
  Simulation s1(p1, b1, sp), s2(p2, b2, sp);
  relax_overlaps(s1, 1e-6, 20000);
  relax_overlaps(s2, 1e-6, 20000);
  EXPECT_EQ(by_id(s1.particles(), s1.particles().x), by_id(s2.particles(), s2.particles().x));
  EXPECT_EQ(by_id(s1.particles(), s1.particles().y), by_id(s2.particles(), s2.particles().y));
}

TEST(InitialState, RelaxationRemovesOverlapsBelowJamming) {
  LeesEdwardsBox box;
  Particles p = random_particles(400, 0.7, 5, 0.125, box);
  SimulationParams sp;
  Simulation sim(p, box, sp);
  auto max_overlap = [&] {
    const auto ref = reference_forces(sim.particles(), sim.box().length, sim.box().offset, sp.contact, 0, 0,
                                      [](std::int32_t, std::int32_t) { return 0.0; });
    double m = 0;
    for (const auto& c : ref.pairs) m = std::max(m, c.delta / (sim.particles().radius[row_of(sim.particles(), c.id_a)] +
                                                               sim.particles().radius[row_of(sim.particles(), c.id_b)]));
    return m;
  };
  EXPECT_GT(max_overlap(), 0.3);  // uniform random positions overlap badly
  relax_overlaps(sim, 1e-6, 20000);
  EXPECT_LT(max_overlap(), 1e-3);
  // Velocities and contact history are cleared, the contact law restored.
  const Particles& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_EQ(q.ux[i], 0.0);
    EXPECT_EQ(q.omega[i], 0.0);
  }
  for (double u : sim.neighbors().tangential_displacement()) EXPECT_EQ(u, 0.0);
  EXPECT_EQ(sim.params().contact.mu, sp.contact.mu);
  EXPECT_EQ(sim.params().contact.eta_n, sp.contact.eta_n);
}
