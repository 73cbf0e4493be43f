// Conservation laws of an isolated frictional cluster without shear (docs/MODEL.md section 2):
// Newton's third law makes the total linear momentum exact; the radius lever arm makes the
// total angular momentum sum(r x p) + sum(I omega) change at the rate sum_contacts(-delta f_t)
// (the contact point sits at sigma_i/2 from i and sigma_j/2 from j, r = sigma_ij - delta apart).
#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

namespace {

struct Totals {
  double px = 0, py = 0, orbital = 0, spin = 0;
  double angular() const { return orbital + spin; }
};

Totals totals(const Particles& p) {
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    t.px += p.mass * p.ux[i];
    t.py += p.mass * p.uy[i];
    t.orbital += p.mass * (p.x[i] * p.uy[i] - p.y[i] * p.ux[i]);
    t.spin += p.omega[i] / p.inv_inertia[i];
  }
  return t;
}

// Total torque about the origin of all contact forces: sum_i (r_i x F_i + tau_i).
double total_torque(const Particles& p) {
  double g = 0;
  for (std::size_t i = 0; i < p.size(); ++i) g += p.x[i] * p.fy[i] - p.y[i] * p.fx[i] + p.torque[i];
  return g;
}

// A compressed patch of 37 polydisperse disks (hexagonal, `spacing` apart, mean diameter 0.85) in the middle of a
// large box, with random velocities and spins: it expands through many frictional contacts.
Simulation make_cluster(double mu, std::uint64_t seed, double spacing) {
  const double L = 60.0;
  SplitMix64 rng{seed};
  std::vector<Disk> disks;
  for (int row = -3; row <= 3; ++row)
    for (int col = -3; col <= 3; ++col) {
      if (std::abs(row) + std::abs(col) + std::abs(row + col) > 6) continue;  // hexagon of radius 3
      const double diameter = 0.7 + 0.1 * static_cast<double>(disks.size() % 4);
      disks.push_back({L / 2 + spacing * (col + 0.5 * row), L / 2 + spacing * 0.8660254037844386 * row,
                       0.05 * (2 * rng.uniform() - 1), 0.05 * (2 * rng.uniform() - 1), 0.1 * (2 * rng.uniform() - 1),
                       diameter});
    }
  SimulationParams sp;
  sp.contact.mu = mu;
  sp.dt = 0.02;
  return Simulation(make_disks(disks), make_box(L), sp);
}

struct MomentumRun {
  double max_dp = 0;          // max |P(t) - P(0)|
  double max_dl = 0;          // max |L(t) - L(0)|
  double max_dl_unexplained = 0;  // max |L(t) - L(0) - trapezoid of the total torque|
  double lever_arm_bound = 0;  // integral of sum_contacts delta |f_t| dt
  double scale = 0;            // max of sum_i |I omega_i| + |(r_i - r_cm) x p_i|: the size of L
  double max_overlap = 0;      // max delta / sigma_ij seen
  std::int64_t contact_steps = 0;
};

MomentumRun run_cluster(double mu, int steps, double spacing = 0.85) {
  Simulation sim = make_cluster(mu, 7, spacing);
  sim.refresh_forces(0.0, false);
  const Totals t0 = totals(sim.particles());
  double g_prev = total_torque(sim.particles()), predicted = 0;
  MomentumRun out;
  for (int s = 0; s < steps; ++s) {
    sim.sllod_step(0.0, true);
    const Particles& p = sim.particles();
    // Velocity Verlet changes L by dt/2 (G_n + G_{n+1}) exactly, G the total contact torque.
    const double g = total_torque(p);
    predicted += 0.5 * sim.params().dt * (g_prev + g);
    g_prev = g;
    const Totals t = totals(p);
    out.max_dp = std::max(out.max_dp, std::hypot(t.px - t0.px, t.py - t0.py));
    out.max_dl = std::max(out.max_dl, std::abs(t.angular() - t0.angular()));
    out.max_dl_unexplained = std::max(out.max_dl_unexplained, std::abs(t.angular() - t0.angular() - predicted));
    double cx = 0, cy = 0, size = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      cx += p.x[i] / double(p.size());
      cy += p.y[i] / double(p.size());
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      size += std::abs(p.omega[i] / p.inv_inertia[i]) + p.mass * std::abs((p.x[i] - cx) * p.uy[i] - (p.y[i] - cy) * p.ux[i]);
    out.scale = std::max(out.scale, size);
    // The lever-arm torque is -delta f_t per contact (reference pairs give delta and f_t).
    const auto ref = reference_forces(p, sim.box().length, sim.box().offset, sim.params().contact, 0.0, 0.0,
                                      [&](std::int32_t, std::int32_t) { return 0.0; });
    double bound = 0;
    for (const auto& c : ref.pairs) {
      bound += c.delta * sim.params().contact.mu * std::abs(c.fn);  // |f_t| <= mu |f_n|
      out.max_overlap = std::max(out.max_overlap, c.delta);
    }
    out.lever_arm_bound += sim.params().dt * bound;
    if (sim.last_sums().contacts > 0) ++out.contact_steps;
    // The cluster stays far from the boundaries, so no coordinate is wrapped.
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_LT(std::abs(p.x[i] - 30.0), 25.0);
  }
  return out;
}

}  // namespace

TEST(IsolatedCluster, FrictionalLinearMomentumIsConservedToRoundOff) {
  const MomentumRun r = run_cluster(1.0, 1500);
  EXPECT_GT(r.contact_steps, 500);
  EXPECT_LT(r.max_dp, 1e-14);
}

TEST(IsolatedCluster, FrictionlessAngularMomentumIsConservedToRoundOff) {
  // mu = 0: central forces only, so no lever-arm violation at all.
  const MomentumRun r = run_cluster(0.0, 1500);
  EXPECT_LT(r.max_dp, 1e-14);
  EXPECT_LT(r.max_dl, 1e-11);
}

TEST(IsolatedCluster, FrictionalAngularMomentumChangesOnlyByTheLeverArmTorque) {
  const MomentumRun r = run_cluster(1.0, 1500);
  // The whole change of L is the lever-arm torque sum(-delta f_t), integrated as the
  // integrator does (trapezoid): nothing else leaks.
  EXPECT_LT(r.max_dl_unexplained, 1e-11);
  // It is bounded by integral sum delta mu |f_n| dt, and small: O(delta/sigma) of the spins.
  EXPECT_LE(r.max_dl, r.lever_arm_bound);
  EXPECT_GT(r.max_dl, 1e-9);  // friction does act through the lever arm
  EXPECT_LT(r.max_dl, 0.01 * r.scale);
  // A less compressed cluster (smaller overlaps) violates less: the error is O(delta / sigma).
  const MomentumRun gentle = run_cluster(1.0, 1500, 0.95);
  EXPECT_LT(gentle.max_dl_unexplained, 1e-11);
  EXPECT_LT(gentle.max_overlap, r.max_overlap);
  EXPECT_LT(gentle.max_dl / gentle.scale, r.max_dl / r.scale);
  for (const MomentumRun* m : {&r, &gentle})
    std::printf("angular momentum: max |dL| = %.3e = %.2e of sum|L_i| = %.3e; lever-arm bound %.3e; max delta = %.3e\n",
                m->max_dl, m->max_dl / m->scale, m->scale, m->lever_arm_bound, m->max_overlap);
  RecordProperty("relative_dL", std::to_string(r.max_dl / r.scale));
  RecordProperty("relative_dL_gentle", std::to_string(gentle.max_dl / gentle.scale));
}
