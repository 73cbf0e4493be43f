// Energy balance of sheared runs: shear work = dissipation + change of stored energy
// (kinetic + rotational + elastic), docs/MODEL.md sections 2-3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/config/config.hpp"
#include "sim/observe/observables.hpp"
#include "sim/output/state_io.hpp"

using namespace granular;

namespace {
// Runs `steps` SLLOD steps and returns (W - D - dH) / W.
double residual(double dt, double mu, std::int64_t steps) {
  RunConfig c = parse_config("[system]\nN = 400\nphi = 0.83\nseed = 5\n", "test");
  c.contact.mu = mu;
  Simulation sim = simulation_from_seed(c);
  sim.params().dt = dt;
  auto stored = [&] {
    sim.refresh_forces(sim.shear_rate, true);
    Observables o = measure(sim);
    return o.kinetic_energy + o.rotational_energy + o.elastic_energy;
  };
  const double rate = 2e-3;
  // Warm up so that contacts slide and the dashpots work, then measure.
  for (std::int64_t s = 0; s < steps / 2; ++s) sim.sllod_step(rate, false);
  const double w0 = sim.shear_work, d0 = sim.dissipated_energy, h0 = stored();
  for (std::int64_t s = 0; s < steps; ++s) sim.sllod_step(rate, false);
  const double h1 = stored();
  const double w = sim.shear_work - w0, d = sim.dissipated_energy - d0;
  EXPECT_GT(w, 0.0) << "positive shear must do positive work";
  EXPECT_GT(d, 0.0) << "contacts must dissipate";
  return (w - d - (h1 - h0)) / w;
}
}  // namespace

// The dashpots see half-step velocities, so the balance closes to first order in dt:
// measured residuals are about 2.5% (mu = 0) and 0.5% (mu = 1) at dt = 0.05, below the 5%
// at which a run warns.
TEST(EnergyBalance, ClosesAtTheDefaultTimeStep) {
  EXPECT_LT(std::fabs(residual(0.05, 0.0, 8000)), 0.04);
  EXPECT_LT(std::fabs(residual(0.05, 1.0, 8000)), 0.02);
}

TEST(EnergyBalance, ResidualIsFirstOrderInDt) {
  const double r1 = residual(0.05, 0.0, 6000);
  const double r2 = residual(0.025, 0.0, 12000);
  const double r3 = residual(0.0125, 0.0, 24000);
  EXPECT_NEAR(r2 / r1, 0.5, 0.15);
  EXPECT_NEAR(r3 / r2, 0.5, 0.15);
}

TEST(EnergyBalance, ClosesExactlyWithoutDashpots) {
  // Frictionless and undamped: no dissipation at all, only the O(dt^2) Verlet error remains.
  RunConfig c = parse_config("[system]\nN = 400\nphi = 0.83\nseed = 5\n[contact]\nmu = 0\neta_n = 0\neta_t = 0\n", "test");
  Simulation sim = simulation_from_seed(c);
  sim.refresh_forces(0, true);
  Observables o0 = measure(sim);
  for (int s = 0; s < 8000; ++s) sim.sllod_step(2e-3, false);
  sim.refresh_forces(2e-3, true);
  Observables o1 = measure(sim);
  const double dh = (o1.kinetic_energy + o1.rotational_energy + o1.elastic_energy) -
                    (o0.kinetic_energy + o0.rotational_energy + o0.elastic_energy);
  EXPECT_NEAR(sim.dissipated_energy, 0.0, 1e-12);
  EXPECT_NEAR((sim.shear_work - dh) / sim.shear_work, 0.0, 1e-3);
}

// The shear work of SLLOD is -rate V P_yx: sum r_y F_x, not the sum r_x F_y of paper Eq. (1)
// (they differ by sum r f_t, the tangential forces, at O(delta/sigma)). At mu = 1 and a small
// dt the balance closes with the first to O(dt) (docs/MODEL.md section 3) and not with the
// second; the simulator's books must be the first. Each step is observed so that both sums
// are at hand.
struct Books {
  double residual = 0, residual_xy = 0;  // (W - D - dH) / W with sum r_y F_x, and with sum r_x F_y
};
Books frictional_books(double phi, double dt, std::int64_t steps) {
  RunConfig c = parse_config("[system]\nN = 400\nseed = 5\n[contact]\nmu = 1\n", "test");
  c.system.phi = phi;
  Simulation sim = simulation_from_seed(c);
  sim.params().dt = dt;
  const double rate = 2e-3;
  auto stored = [&] {
    const Observables o = measure(sim);
    return o.kinetic_energy + o.rotational_energy + o.elastic_energy;
  };
  for (std::int64_t s = 0; s < steps / 2; ++s) sim.sllod_step(rate, false);
  sim.sllod_step(rate, true);
  const double w0 = sim.shear_work, d0 = sim.dissipated_energy, h0 = stored();
  double xy_minus_yx = 0;  // dt rate sum over steps of (sum r_y F_x - sum r_x F_y)
  for (std::int64_t s = 0; s < steps; ++s) {
    sim.sllod_step(rate, true);
    xy_minus_yx += dt * rate * (sim.last_sums().virial_yx - sim.last_sums().virial_xy);
  }
  const double w = sim.shear_work - w0, d = sim.dissipated_energy - d0, dh = stored() - h0;
  Books b;
  b.residual = (w - d - dh) / w;
  b.residual_xy = (w + xy_minus_yx - d - dh) / w;
  std::printf("mu = 1, phi = %g, dt = %g: residual %.3g with sum r_y F_x, %.3g with sum r_x F_y\n", phi, dt, b.residual, b.residual_xy);
  return b;
}

TEST(EnergyBalance, FrictionalWorkIsTheYxVirial) {
  // Measured at phi = 0.92 (delta/sigma large enough to show the difference), strain 0.6:
  // -1.1e-4 with sum r_y F_x, -1.1e-3 with sum r_x F_y; at dt = 0.025 -3.5e-4 and -5.5e-4.
  const Books b = frictional_books(0.92, 0.0125, 24000);
  EXPECT_LT(std::fabs(b.residual), 3e-4);
  EXPECT_GT(std::fabs(b.residual_xy), 3.0 * std::fabs(b.residual));
}

TEST(EnergyBalance, BreaksWhenTheTimeStepIsTooLarge) {
  // dt = 0.2 is beyond the explicit tangential-dashpot limit that the config enforces
  // (0.0667 with the defaults): the balance must show it.
  EXPECT_GT(std::fabs(residual(0.2, 1.0, 2000)), 0.10);
  EXPECT_THROW(parse_config("[integrator]\ndt = 0.2\n", "test"), ConfigError);
}

// The kinetic part of the shear work, -rate m sum u_x u_y (docs/MODEL.md sections 3 and 5):
// in a dilute gas heated by shear it carries most of the work, so a balance without it
// cannot close. Frictionless and undamped, so nothing is dissipated and W = dH to Verlet
// accuracy; the residual of the books without the kinetic part is measured beside it.
TEST(EnergyBalance, DiluteGasWorkHasItsKineticPart) {
  RunConfig c = parse_config("[system]\nN = 400\nphi = 0.30\nseed = 5\n[contact]\nmu = 0\neta_n = 0\neta_t = 0\n", "test");
  Simulation sim = simulation_from_seed(c);
  const double rate = 0.05;
  auto stored = [&] {
    sim.refresh_forces(rate, true);
    const Observables o = measure(sim);
    return o.kinetic_energy + o.rotational_energy + o.elastic_energy;
  };
  for (int s = 0; s < 4000; ++s) sim.sllod_step(rate, false);  // strain 10: the gas heats
  const double w0 = sim.shear_work, h0 = stored();
  double kinetic = 0;  // dt rate m sum u_x u_y, step by step from the state
  for (int s = 0; s < 4000; ++s) {
    double sum_uxuy = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) sum_uxuy += sim.particles().ux[i] * sim.particles().uy[i];
    sim.sllod_step(rate, false);
    double after = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) after += sim.particles().ux[i] * sim.particles().uy[i];
    kinetic += sim.params().dt * rate * 0.5 * (sum_uxuy + after);
  }
  const double w = sim.shear_work - w0, dh = stored() - h0;
  ASSERT_GT(w, 0.0);
  std::printf("dilute gas: W = %.4g, dH = %.4g, kinetic part %.4g\n", w, dh, -kinetic);
  EXPECT_NEAR(sim.dissipated_energy, 0.0, 1e-12);
  EXPECT_LT(std::fabs((w - dh) / w), 0.02);
  EXPECT_GT(std::fabs(-kinetic / w), 0.2) << "the test must be in the regime where the kinetic part matters";
}
