// Two-disk head-on collision against the linear spring-dashpot (docs/MODEL.md section 2).
// Reduced mass m_eff = m/2, gamma = eta_n / (2 m_eff), omega = sqrt(k_n/m_eff - gamma^2).
//  unclipped: the overlap is a damped half-oscillation, e = exp(-gamma pi / omega), duration pi/omega.
//  clipped:   the force ends when k_n delta = eta_n v_n, before the overlap does; e from a
//             fine-step integration of the 1D ODE, and e_clipped > e_unclipped.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/config/config.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

struct Collision {
  double restitution = 0;
  double duration = 0;  // time with a geometric overlap
};

// Disks of diameter 1 approach along x at relative speed v0 and separate again.
Collision simulate_head_on(const ContactParams& law, double dt, double v0) {
  const double L = 20.0;
  Particles p = make_disks({{L / 2 - 0.52, L / 2, +v0 / 2, 0}, {L / 2 + 0.52, L / 2, -v0 / 2, 0}});
  SimulationParams sp;
  sp.contact = law;
  sp.dt = dt;
  Simulation sim(std::move(p), make_box(L), sp);
  Collision c;
  bool touched = false;
  std::int64_t steps_in_contact = 0;
  for (int s = 0; s < 2000000; ++s) {
    sim.sllod_step(0.0, true);
    const bool in_contact = sim.last_sums().contacts > 0;
    if (in_contact) {
      touched = true;
      ++steps_in_contact;
    }
    if (touched && !in_contact) break;
  }
  EXPECT_TRUE(touched);
  const Particles& q = sim.particles();
  const std::size_t a = row_of(q, 0), b = row_of(q, 1);
  c.restitution = -(q.ux[a] - q.ux[b]) / v0;
  EXPECT_NEAR(q.uy[a], 0.0, 1e-15);
  c.duration = double(steps_in_contact) * dt;
  return c;
}

// The 1D ODE of the overlap, delta'' = -f_n / m_eff with f_n = k_n delta + eta_n delta'
// (clipped at 0 or not), integrated by RK4 with a tiny step from delta = 0, delta' = v0.
Collision integrate_ode(const ContactParams& law, double v0) {
  const double m_eff = 0.5, h = 1e-5;
  auto accel = [&](double d, double dd) {
    double f = law.kn * d + law.eta_n * dd;
    if (law.normal_force == NormalForce::clipped && f < 0) f = 0;
    return -f / m_eff;
  };
  double d = 0, dd = v0, t = 0;
  do {
    const double k1x = dd, k1v = accel(d, dd);
    const double k2x = dd + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1x, dd + 0.5 * h * k1v);
    const double k3x = dd + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2x, dd + 0.5 * h * k2v);
    const double k4x = dd + h * k3v, k4v = accel(d + h * k3x, dd + h * k3v);
    d += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    dd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
  } while (d > 0);
  return {-dd / v0, t};
}

double analytic_unclipped_restitution(const ContactParams& law) {
  const double m_eff = 0.5, gamma = law.eta_n / (2 * m_eff);
  const double omega = std::sqrt(law.kn / m_eff - gamma * gamma);
  return std::exp(-gamma * std::numbers::pi / omega);
}

double analytic_duration(const ContactParams& law) {
  const double m_eff = 0.5, gamma = law.eta_n / (2 * m_eff);
  return std::numbers::pi / std::sqrt(law.kn / m_eff - gamma * gamma);
}

ContactParams law_with(double eta_n, NormalForce nf) {
  ContactParams c;
  c.eta_n = eta_n;
  c.mu = 0.0;
  c.normal_force = nf;
  return c;
}

}  // namespace

TEST(HeadOnCollision, UnclippedRestitutionIsTheDampedOscillatorValue) {
  for (double eta : {1.0, 0.2}) {
    const ContactParams law = law_with(eta, NormalForce::unclipped);
    const double e = analytic_unclipped_restitution(law);  // exp(-pi) = 0.0432 at eta = 1
    const Collision c = simulate_head_on(law, 1e-3, 0.1);
    EXPECT_NEAR(c.restitution, e, 2e-3 * e + 1e-4) << "eta_n = " << eta;
    EXPECT_NEAR(c.duration, analytic_duration(law), 2e-3) << "eta_n = " << eta;
  }
}

TEST(HeadOnCollision, RestitutionIsIndependentOfImpactSpeed) {
  // The linear law has no velocity scale: e at v0 = 0.01 and 0.3 agree.
  const ContactParams law = law_with(0.5, NormalForce::clipped);
  const double e1 = simulate_head_on(law, 1e-3, 0.01).restitution;
  const double e2 = simulate_head_on(law, 1e-3, 0.3).restitution;
  EXPECT_NEAR(e1, e2, 1e-3 * e1);
}

TEST(HeadOnCollision, ClippedRestitutionMatchesTheFineStepOde) {
  for (double eta : {1.0, 0.2}) {
    const ContactParams law = law_with(eta, NormalForce::clipped);
    const Collision ode = integrate_ode(law, 0.1);
    const Collision c = simulate_head_on(law, 1e-3, 0.1);
    EXPECT_NEAR(c.restitution, ode.restitution, 2e-3 * ode.restitution) << "eta_n = " << eta;
    RecordProperty("e_clipped_eta" + std::to_string(int(eta * 10)), std::to_string(c.restitution));
    EXPECT_NEAR(c.duration, ode.duration, 3e-3) << "eta_n = " << eta;
    // Clipping removes the attractive tail of the unclipped law, so less energy is lost.
    EXPECT_GT(c.restitution, analytic_unclipped_restitution(law) + 0.01) << "eta_n = " << eta;
  }
  // The ODE itself reproduces the unclipped closed form (checks the reference).
  const ContactParams unclipped = law_with(1.0, NormalForce::unclipped);
  EXPECT_NEAR(integrate_ode(unclipped, 0.1).restitution, analytic_unclipped_restitution(unclipped), 1e-6);
}

TEST(HeadOnCollision, DefaultCollisionLastsAboutPi) {
  // docs/MODEL.md section 2: with k_n = m = eta_n = 1 a head-on collision lasts about pi sqrt(m/k_n);
  // the unclipped overlap lasts exactly pi / omega = pi, the config's collision_time says so.
  const ContactParams law = law_with(1.0, NormalForce::unclipped);
  EXPECT_NEAR(analytic_duration(law), std::numbers::pi, 1e-12);
  EXPECT_NEAR(collision_time(law, 1.0), std::numbers::pi, 1e-12);
  const Collision c = simulate_head_on(law, 1e-3, 0.1);
  EXPECT_NEAR(c.duration, std::numbers::pi, 2e-3);
  // At the production step dt = 0.05 the restitution is still within a few per cent.
  const ContactParams clipped = law_with(1.0, NormalForce::clipped);
  const Collision coarse = simulate_head_on(clipped, 0.05, 0.1);
  const Collision fine = integrate_ode(clipped, 0.1);
  EXPECT_NEAR(coarse.restitution, fine.restitution, 0.05 * fine.restitution);
  EXPECT_GT(coarse.duration, 0.5 * std::numbers::pi);
  EXPECT_LT(coarse.duration, 1.5 * std::numbers::pi);
}
