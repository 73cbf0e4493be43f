// The tangential law of docs/MODEL.md section 2: Cundall-Strack spring-dashpot, Coulomb cap, the
// stick rule (u_t integrated while sticking or unloading, frozen while sliding and loading),
// torques with the radius as lever arm.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

// Normal and tangential components of the force on particle `a` from its single partner `b`.
struct ContactView {
  double nx, ny, tx, ty, fn, ft;
};
ContactView view(const Particles& p, const LeesEdwardsBox& box, std::size_t a, std::size_t b) {
  double dx = p.x[a] - p.x[b], dy = p.y[a] - p.y[b];
  box.minimum_image(dx, dy);
  const double r = std::hypot(dx, dy);
  ContactView c{dx / r, dy / r, -dy / r, dx / r, 0, 0};
  c.fn = p.fx[a] * c.nx + p.fy[a] * c.ny;
  c.ft = p.fx[a] * c.tx + p.fy[a] * c.ty;
  return c;
}

// Kinematic relative tangential velocity of the contact points, radius as lever arm.
double contact_point_vt(const Particles& p, const ContactView& c, std::size_t a, std::size_t b) {
  return (p.ux[a] - p.ux[b]) * c.tx + (p.uy[a] - p.uy[b]) * c.ty - (p.radius[a] * p.omega[a] + p.radius[b] * p.omega[b]);
}

struct ObliqueRun {
  double vt_first = 0, vt_last = 0;       // contact-point tangential velocity at first/last contact step
  double max_ut_mismatch = 0;             // |u_t(list) - integral of v_t dt over sticking steps|
  double max_cap_ratio = 0;               // max |f_t| / (mu |f_n|)
  int contact_steps = 0, sliding_steps = 0, sticking_steps_at_load = 0, loaded_steps = 0;
  double omega_a = 0, omega_b = 0, tangential_centre_velocity = 0;
};

// Disks of diameter 1 approach along x at relative speed v0 with impact parameter b.
ObliqueRun oblique_collision(const ContactParams& law, double b, double dt) {
  const double L = 20.0, v0 = 0.1;
  const double gap_x = std::sqrt(1.04 * 1.04 - b * b);  // centres 1.04 apart: inside the skin
  Particles p0 = make_disks({{L / 2 - gap_x / 2, L / 2 - b / 2, v0 / 2, 0}, {L / 2 + gap_x / 2, L / 2 + b / 2, -v0 / 2, 0}});
  SimulationParams sp;
  sp.contact = law;
  sp.dt = dt;
  Simulation sim(std::move(p0), make_box(L), sp);
  ObliqueRun out;
  double ut_expected = 0, fn_max = 0;
  bool touched = false;
  std::vector<ContactView> views;
  for (int s = 0; s < 200000; ++s) {
    const double ut_before = sim.neighbors().pair_count() == 1 ? sim.neighbors().tangential_displacement()[0] : 0;
    sim.sllod_step(0.0, true);
    const Particles& p = sim.particles();
    if (sim.neighbors().pair_count() != 1u) {
      ADD_FAILURE() << "the pair left the neighbour list";
      break;
    }
    const std::size_t a = 0, bb = 1;
    if (sim.last_sums().contacts == 0) {
      if (touched) break;
      continue;
    }
    touched = true;
    ++out.contact_steps;
    const ContactView c = view(p, sim.box(), a, bb);
    fn_max = std::max(fn_max, std::abs(c.fn));
    // The force saw the half-step velocities: undo the second half kick (shear rate 0).
    Particles h = p;
    for (std::size_t k = 0; k < 2; ++k) {
      h.ux[k] -= 0.5 * dt * p.fx[k];
      h.uy[k] -= 0.5 * dt * p.fy[k];
      h.omega[k] -= 0.5 * dt * p.torque[k] * p.inv_inertia[k];
    }
    const double vt_half = contact_point_vt(h, c, a, bb);
    const double cap = law.mu * std::abs(c.fn);
    const bool sliding = std::abs(c.ft) >= cap * (1 - 1e-12);
    out.max_cap_ratio = std::max(out.max_cap_ratio, cap > 0 ? std::abs(c.ft) / cap : (c.ft == 0 ? 0 : INFINITY));
    if (sliding) ++out.sliding_steps;
    // Stick rule: integrate while sticking or unloading, freeze otherwise.
    if (!sliding || ut_before * vt_half < 0) ut_expected = ut_before + vt_half * dt;
    else ut_expected = ut_before;
    out.max_ut_mismatch = std::max(out.max_ut_mismatch, std::abs(sim.neighbors().tangential_displacement()[0] - ut_expected));
    // The spring opposes the displacement and the dashpot the motion: f_t = -k_t u_t - eta_t v_t,
    // with the u_t that includes this step's motion (passive order, docs/MODEL.md section 2).
    if (!sliding) {
      EXPECT_NEAR(c.ft, -law.kt * (ut_before + vt_half * dt) - law.eta_t * vt_half, 1e-12);
    }
    views.push_back(c);
    const double vt_now = contact_point_vt(p, c, a, bb);
    if (out.contact_steps == 1) out.vt_first = vt_now;
    out.vt_last = vt_now;
    out.omega_a = p.omega[a];
    out.omega_b = p.omega[bb];
    out.tangential_centre_velocity = (p.ux[a] - p.ux[bb]) * c.tx + (p.uy[a] - p.uy[bb]) * c.ty;
  }
  for (const auto& c : views)
    if (c.fn > 0.2 * fn_max) {
      ++out.loaded_steps;
      if (std::abs(c.ft) < law.mu * c.fn) ++out.sticking_steps_at_load;
    }
  EXPECT_TRUE(touched);
  return out;
}

}  // namespace

TEST(ObliqueCollision, LargeFrictionSticksAndRolls) {
  // Weak normal damping for a long contact, stiff tangential spring: the sticking mode
  // (effective mass m/6, so 6 k_t and 6 eta_t per unit mass) decays like exp(-3 t).
  ContactParams law;
  law.mu = 10.0;
  law.eta_n = 0.2;
  law.kt = 2.0;
  law.eta_t = 1.0;
  const ObliqueRun r = oblique_collision(law, 0.5, 1e-3);
  ASSERT_GT(r.contact_steps, 2000);
  // Every loaded step sticks, u_t is the time integral of v_t.
  EXPECT_EQ(r.sticking_steps_at_load, r.loaded_steps);
  EXPECT_GT(r.loaded_steps, r.contact_steps / 2);
  EXPECT_LT(r.max_ut_mismatch, 1e-14);
  // Rolling: the contact points come to a relative rest while the centres still move
  // tangentially, i.e. (v_a - v_b).t = R_a omega_a + R_b omega_b with both sides non-zero.
  EXPECT_GT(std::abs(r.vt_first), 0.04);
  EXPECT_LT(std::abs(r.vt_last), 0.03 * std::abs(r.vt_first));
  EXPECT_GT(std::abs(r.tangential_centre_velocity), 0.01);
  EXPECT_GT(std::abs(r.omega_a), 0.005);
  // Both disks are spun the same way (equal torques -R f_t on both).
  EXPECT_NEAR(r.omega_a, r.omega_b, 1e-12);
}

TEST(ObliqueCollision, SmallFrictionSlidesAtTheCoulombCap) {
  for (NormalForce nf : {NormalForce::clipped, NormalForce::unclipped}) {
    ContactParams law;
    law.mu = 0.05;
    law.normal_force = nf;
    const ObliqueRun r = oblique_collision(law, 0.6, 1e-3);
    ASSERT_GT(r.contact_steps, 1000);
    EXPECT_LE(r.max_cap_ratio, 1.0 + 1e-12);  // |f_t| <= mu |f_n| at every step
    EXPECT_GT(r.sliding_steps, r.contact_steps / 2);  // and the cap is reached
    EXPECT_LT(r.max_ut_mismatch, 1e-14);             // frozen while sliding and loading
  }
}

namespace {

// A contact driven along a prescribed closed path: normal overlap delta(t) and tangential
// displacement s(t) (through spinning the disks, so n stays e_x). Returns the work of the
// tangential force on the motion, W = sum f_t v_t dt, and checks passivity at every step:
// W(t) + k_t u_t(t)^2 / 2 <= 0 (no more energy taken out than is stored in the spring).
struct LoopResult {
  double work = 0, stored = 0, max_excess = -INFINITY, max_cap_ratio = 0;
  // The passive update (u_t += v_t dt, then the force from it) loses k_t v_t^2 dt^2 / 2 per
  // sticking step: k_t dt/2 * int v_t^2 dt in all (the lagged order gained as much).
  double discretisation = 0;
  int sliding_steps = 0;
};

LoopResult drive_loop(const ContactParams& law, double amplitude, double phase, int cycles, double dt = 0.01) {
  const double L = 20.0, period = 50.0, d0 = 0.02, d1 = 0.01;
  const double w = 2 * std::numbers::pi / period;
  Particles p = make_disks({{L / 2 + 0.5, L / 2}, {L / 2 - 0.5, L / 2}});
  LeesEdwardsBox box = make_box(L);
  NeighborList list(0.2, 1.0);
  list.build(p, box, 0.0);
  const std::size_t a = row_of(p, 0), b = row_of(p, 1);
  PairForces forces;
  LoopResult out;
  const int steps = static_cast<int>(std::lround(cycles * period / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 0.5) * dt;
    const double delta = d0 + d1 * std::sin(w * t + phase), ddelta = d1 * w * std::cos(w * t + phase);
    const double vt = amplitude * w * std::cos(w * t);  // s(t) = A sin(w t), closed after each period
    const double r = 1.0 - delta;
    p.x[a] = L / 2 + r / 2;
    p.x[b] = L / 2 - r / 2;
    p.ux[a] = -ddelta / 2;  // v_n = dr/dt = -d delta/dt
    p.ux[b] = +ddelta / 2;
    p.omega[a] = p.omega[b] = -vt;  // v_t = -(R_a omega_a + R_b omega_b) with R = 1/2
    forces.compute(p, list, box, law, ForceRequest{0.0, dt, true, true}, 1);
    const double fn = p.fx[a], ft = p.fy[a];  // n = e_x, t = e_y
    out.work += ft * vt * dt;
    out.discretisation += 0.5 * law.kt * vt * vt * dt * dt;
    const double ut = list.tangential_displacement()[0];
    out.stored = 0.5 * law.kt * ut * ut;
    out.max_excess = std::max(out.max_excess, out.work + out.stored);
    out.max_cap_ratio = std::max(out.max_cap_ratio, std::abs(ft) / (law.mu * std::abs(fn)));
    if (std::abs(ft) >= law.mu * std::abs(fn) * (1 - 1e-12)) ++out.sliding_steps;
    // Torques: -(sigma/2) f_t on both disks.
    EXPECT_DOUBLE_EQ(p.torque[a], -0.5 * ft);
    EXPECT_DOUBLE_EQ(p.torque[b], -0.5 * ft);
  }
  return out;
}

}  // namespace

TEST(TangentialPassivity, StickingSpringReturnsItsEnergy) {
  ContactParams law;
  law.mu = 100.0;
  law.eta_t = 0.0;
  const double A = 0.01;
  const LoopResult r = drive_loop(law, A, 0.0, 2);
  EXPECT_EQ(r.sliding_steps, 0);
  // A closed sticking loop of an elastic spring does no net work in continuous time; the
  // passive update takes exactly k_t dt/2 * sum v_t^2 dt out of it, which halves with dt, and
  // never gives out more than the spring stores.
  EXPECT_NEAR(r.work, -r.discretisation, 1e-6 * r.discretisation);
  EXPECT_LT(std::abs(r.work), 1e-2 * law.kt * A * A);
  const LoopResult half = drive_loop(law, A, 0.0, 2, 0.005);
  EXPECT_NEAR(half.work, 0.5 * r.work, 1e-3 * std::abs(r.work));
  EXPECT_LE(r.max_excess, 1e-15);
}

TEST(TangentialPassivity, DashpotDissipatesEtaTimesMeanSquareVelocity) {
  ContactParams law;
  law.mu = 100.0;
  law.eta_t = 1.0;
  const double A = 0.01, w = 2 * std::numbers::pi / 50.0;
  const LoopResult r = drive_loop(law, A, 0.0, 2);
  // W = -eta_t * integral v_t^2 dt = -eta_t (A w)^2 T / 2 per cycle, less the O(dt) loss of
  // the spring's update.
  const double expected = -law.eta_t * A * A * w * w * 50.0;
  EXPECT_NEAR(r.work, expected - r.discretisation, 1e-4 * std::abs(expected));
}

TEST(TangentialPassivity, SlidingLoopsWithNormalLoadingAreDissipative) {
  // Large tangential loops that slide, with the normal load cycling in four phases relative
  // to the tangential motion (loading while sliding, unloading while sticking, ...).
  for (double eta_t : {0.0, 1.0})
    for (double phase : {0.0, 0.5 * std::numbers::pi, std::numbers::pi, 1.5 * std::numbers::pi}) {
      ContactParams law;
      law.mu = 0.3;
      law.eta_t = eta_t;
      const double A = 0.05;
      const LoopResult r = drive_loop(law, A, phase, 3);
      EXPECT_GT(r.sliding_steps, 1000) << "phase " << phase;
      EXPECT_LE(r.max_cap_ratio, 1.0 + 1e-12);
      // Passivity: energy taken out never exceeds the energy stored in the spring.
      EXPECT_LE(r.max_excess, 1e-15) << "eta_t " << eta_t << " phase " << phase;
      // And the loop dissipates an amount of the order mu f_n A per cycle.
      EXPECT_LT(r.work, -0.1 * law.mu * 0.01 * A) << "eta_t " << eta_t << " phase " << phase;
    }
}
