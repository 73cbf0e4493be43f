// The QS relaxation (relaxation.hpp): the paper's damped dynamics and FIRE must reach the
// same relaxed state after a small affine step of a jammed packing (a stable packing has one
// nearby energy minimum), each ending below E_th with the forces balanced.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/observe/observables.hpp"
#include "sim/output/state_io.hpp"
#include "sim/protocol/relaxation.hpp"

namespace granular {
namespace {

struct Relaxed {
  double S = 0, P = 0, max_force = 0;
  std::int64_t steps = 0;
  bool converged = false;
};

Relaxed strain_and_relax(RelaxMethod method, double threshold) {
  const RunConfig c = parse_config("[system]\nN = 256\nphi = 0.87\nseed = 4\n[contact]\nmu = 0.0\n", "relax test");
  Simulation sim = simulation_from_seed(c);
  sim.affine_strain(1e-4);
  sim.refresh_forces(0.0, false);
  RelaxState rs;
  rs.start(sim.params().dt);
  Relaxed out;
  ContactSums sums;
  while (rs.steps < 200000) {
    sums = relax_step(sim, method, rs);
    if (relaxed(sim.particles(), method, rs, threshold)) {
      out.converged = true;
      break;
    }
  }
  out.steps = rs.steps;
  const double V = sim.box().area();
  out.S = -sums.virial_xy / V;
  out.P = (sums.virial_xx + sums.virial_yy) / (2 * V);
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) out.max_force = std::max(out.max_force, std::hypot(p.fx[i], p.fy[i]));
  return out;
}

TEST(Relaxation, DampedAndFireReachTheSameState) {
  const double threshold = 1e-14;
  const Relaxed d = strain_and_relax(RelaxMethod::damped, threshold);
  const Relaxed f = strain_and_relax(RelaxMethod::fire, threshold);
  ASSERT_TRUE(d.converged);
  ASSERT_TRUE(f.converged);
  // Force balance: |F| well below the typical contact force (~P sigma ~ 1e-2).
  EXPECT_LT(d.max_force, 1e-5);
  EXPECT_LT(f.max_force, 1e-5);
  EXPECT_NEAR(d.S, f.S, 1e-3 * std::fabs(d.P));
  EXPECT_NEAR(d.P, f.P, 1e-3 * std::fabs(d.P));
  // The strained packing carries a shear stress (it is jammed).
  EXPECT_GT(std::fabs(d.S), 1e-6);
  RecordProperty("damped_steps", std::to_string(d.steps));
  RecordProperty("fire_steps", std::to_string(f.steps));
  std::printf("relaxation to KE/N < %g: damped %lld steps, FIRE %lld steps; S = %.8g / %.8g\n", threshold,
              static_cast<long long>(d.steps), static_cast<long long>(f.steps), d.S, f.S);
}

TEST(Relaxation, KineticEnergyCountsRotations) {
  Particles p;
  p.resize(2);
  p.ux = {1.0, 0.0};
  p.uy = {0.0, 2.0};
  p.omega = {0.0, 3.0};
  p.inv_inertia = {8.0, 0.5};  // I = 1/8 and 2
  // (1/2 + 2 + 0.5 * 2 * 9) / 2
  EXPECT_DOUBLE_EQ(kinetic_energy_per_particle(p), (0.5 + 2.0 + 9.0) / 2.0);
}

}  // namespace
}  // namespace granular
