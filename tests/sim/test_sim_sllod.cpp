// SLLOD with Lees-Edwards boundaries (paper Eqs. 3-4, docs/MODEL.md section 3): a dilute
// frictionless gas keeps a zero mean peculiar velocity in every y-slab, and its lab-frame
// profile, measured from the particles' displacements, is the imposed shear_rate * y; a
// dense packing under positive shear has S > 0, P > 0.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sim/observe/observables.hpp"
#include "same_state.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

TEST(Sllod, DiluteGasDevelopsNoSpuriousVelocityProfile) {
  LeesEdwardsBox box;
  Particles p0 = random_particles(2000, 0.05, 3, 0.125, box);
  SimulationParams sp;
  sp.contact.mu = 0.0;
  Simulation sim(p0, box, sp);
  relax_overlaps(sim, 1e-8, 5000);
  Particles& p = sim.particles();
  SplitMix64 rng{17};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.ux[i] = 0.05 * (2 * rng.uniform() - 1);
    p.uy[i] = 0.05 * (2 * rng.uniform() - 1);
  }
  const double mux = std::accumulate(p.ux.begin(), p.ux.end(), 0.0) / double(p.size());
  const double muy = std::accumulate(p.uy.begin(), p.uy.end(), 0.0) / double(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) p.ux[i] -= mux, p.uy[i] -= muy;

  const double rate = 0.01, L = sim.box().length, dt = sp.dt;
  constexpr int kSlabs = 8;
  std::vector<double> peculiar(kSlabs, 0.0), lab(kSlabs, 0.0), count(kSlabs, 0.0), moved(kSlabs, 0.0);
  std::vector<double> x0(p.size()), y0(p.size());  // by id: the memory order changes at rebuilds
  std::int64_t collisions = 0;
  for (int s = 0; s < 2000; ++s) {  // strain 1
    const bool sample = s % 10 == 0;
    if (sample)
      for (std::size_t i = 0; i < p.size(); ++i) x0[p.id[i]] = p.x[i], y0[p.id[i]] = p.y[i];
    sim.sllod_step(rate, true);
    collisions += sim.last_sums().contacts;
    if (!sample) continue;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int k = std::min(kSlabs - 1, static_cast<int>(p.y[i] / L * kSlabs));
      peculiar[k] += p.ux[i];
      count[k] += 1;
      // The lab velocity from the displacement of this step (dx/dt = u_x + rate y, Eq. 3),
      // not from u_x: particles that crossed the y boundary (x shifted by the Lees-Edwards
      // offset) are left out; x is periodic.
      const auto j = static_cast<std::size_t>(p.id[i]);
      if (std::fabs(p.y[i] - y0[j]) > 0.5 * L) continue;
      const double dx = std::remainder(p.x[i] - x0[j], L);
      const int k0 = std::min(kSlabs - 1, static_cast<int>(y0[j] / L * kSlabs));
      lab[k0] += dx / dt;
      moved[k0] += 1;
    }
  }
  EXPECT_GT(collisions, 0);  // a few collisions happen
  // The total peculiar momentum stays zero (d/dt sum u_x = -rate sum u_y = 0).
  EXPECT_NEAR(std::accumulate(p.ux.begin(), p.ux.end(), 0.0), 0.0, 1e-11);
  EXPECT_NEAR(std::accumulate(p.uy.begin(), p.uy.end(), 0.0), 0.0, 1e-11);
  // Per slab: mean peculiar velocity ~ 0 on the scale of the profile step rate L / slabs.
  double sy = 0, sv = 0, syy = 0, syv = 0;
  for (int k = 0; k < kSlabs; ++k) {
    const double u = peculiar[k] / count[k], v = lab[k] / moved[k], y = (k + 0.5) * L / kSlabs;
    EXPECT_LT(std::abs(u), 0.1 * rate * L / kSlabs) << "slab " << k;
    sy += y, sv += v, syy += y * y, syv += y * v;
  }
  // The lab-frame profile is the imposed one: slope rate, through rate * y (zero at y = 0).
  const double slope = (kSlabs * syv - sy * sv) / (kSlabs * syy - sy * sy);
  EXPECT_NEAR(slope, rate, 0.03 * rate);
  EXPECT_NEAR((sv - slope * sy) / kSlabs, 0.0, 0.03 * rate * L);
}

TEST(Sllod, DenseShearGivesPositiveShearStressAndPressure) {
  LeesEdwardsBox box;
  Particles p0 = random_particles(400, 0.85, 21, 0.125, box);
  SimulationParams sp;
  sp.contact.mu = 1.0;
  Simulation sim(p0, box, sp);
  relax_overlaps(sim, 1e-6, 20000);
  const double rate = 1e-3;
  for (int s = 0; s < 2000; ++s) sim.sllod_step(rate, false);  // warm-up, strain 0.1
  double S = 0, P = 0, Z = 0;
  int samples = 0;
  for (int s = 0; s < 4000; ++s) {  // strain 0.2
    const bool observe = s % 20 == 0;
    sim.sllod_step(rate, observe);
    if (!observe) continue;
    const Observables o = measure(sim);
    S += o.shear_stress;
    P += o.pressure;
    Z += o.coordination_number;
    ++samples;
  }
  S /= samples, P /= samples, Z /= samples;
  std::printf("phi 0.85, mu 1, rate 1e-3, N 400: S = %.4g, P = %.4g, S/P = %.3f, Z = %.3f\n", S, P, S / P, Z);
  EXPECT_GT(P, 1e-3);
  EXPECT_GT(S, 1e-4);
  EXPECT_LT(S / P, 1.0);  // macroscopic friction below the microscopic one
  EXPECT_GT(Z, 3.0);      // above frictional isostaticity: a jammed, sheared solid
  // Reversing the shear reverses the sign of S (after the memory of the forward shear is gone).
  for (int s = 0; s < 6000; ++s) sim.sllod_step(-rate, false);
  double Sr = 0;
  samples = 0;
  for (int s = 0; s < 4000; ++s) {
    const bool observe = s % 20 == 0;
    sim.sllod_step(-rate, observe);
    if (observe) Sr += measure(sim).shear_stress, ++samples;
  }
  EXPECT_LT(Sr / samples, -1e-4);
}

// sllod_steps does each second half kick in the next step's first pass: the same operations,
// so a run in stretches gives the bits of the same run step by step, at one thread and at two,
// through list rebuilds, with observed steps, and with a change of rate between stretches.
TEST(Sllod, RunsOfStepsGiveTheBitsOfSingleSteps) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(900, 0.8, 99, 0.2, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  sp.skin = 0.05;  // rebuilds within the stretches
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    sp.threads = threads;
    Simulation single(p0, box, sp), runs(p0, box, sp);
    const std::vector<std::pair<double, int>> stretches = {{1e-2, 1}, {1e-2, 37}, {2e-2, 50}, {-1e-2, 12}};
    std::vector<double> stress_single, stress_runs;
    for (const auto& [rate, count] : stretches) {
      for (int k = 0; k < count; ++k) single.sllod_step(rate, k + 1 == count);
      runs.sllod_steps(rate, count, true);
      stress_single.push_back(measure(single).shear_stress);
      stress_runs.push_back(measure(runs).shear_stress);
    }
    EXPECT_GE(runs.neighbors().builds(), 3) << "the run must cross list rebuilds";
    expect_same_state(single, runs);
    EXPECT_EQ(stress_single, stress_runs);
  }
}

// Stress control in stretches (Simulation::StressFeedback): the rate equation applied inside a
// stretch after every step gives the bits of single steps with the protocol's update between
// them, rate += dt (S0 - S)/Q with S = -virial_xy/V, at one thread and at two, through list
// rebuilds; a stretch bounded by a strain stops at the step at which single steps would.
TEST(Sllod, StressFeedbackInStretchesGivesTheBitsOfSingleSteps) {
  LeesEdwardsBox box;
  const Particles p0 = random_moving_state(900, 0.8, 7, 0.2, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  sp.skin = 0.05;  // rebuilds within the stretches
  const double dt = sp.dt;
  Simulation::StressFeedback law;
  law.target_stress = 2e-3;
  law.Q = 0.5;  // strong feedback: the rate moves by a large factor within the run
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    sp.threads = threads;
    Simulation single(p0, box, sp), runs(p0, box, sp);
    double rate_single = 1e-2, rate_runs = 1e-2;
    std::vector<double> rates;
    for (int count : {1, 40, 64, 23}) {
      for (int k = 0; k < count; ++k) {
        rate_single = step_then_feedback(single, rate_single, law, k + 1 == count);
        rates.push_back(rate_single);
      }
      EXPECT_EQ(runs.sllod_steps(rate_runs, count, true, law), count);
      rate_runs = runs.next_shear_rate();
      EXPECT_EQ(rate_runs, rate_single);
      EXPECT_EQ(runs.shear_rate, single.shear_rate);
      EXPECT_EQ(measure(single).shear_stress, measure(runs).shear_stress);
    }
    EXPECT_GT(std::fabs(rates.back() / rates.front() - 1.0), 0.2) << "the feedback must move the rate";
    EXPECT_GE(runs.neighbors().builds(), 2) << "the run must cross list rebuilds";
    expect_same_state(single, runs);

    // To a strain: single steps until strain - from >= span; the stretch asked for more steps.
    Simulation::StressFeedback to_strain = law;
    to_strain.strain_from = single.strain;
    to_strain.strain_span = 20.5 * dt * rate_single;  // about 20 steps at the current rate
    std::int64_t steps_single = 0;
    while (single.strain - to_strain.strain_from < to_strain.strain_span) {
      rate_single = step_then_feedback(single, rate_single, law, false);
      ++steps_single;
    }
    const std::int64_t done = runs.sllod_steps(rate_runs, 1000, true, to_strain);
    EXPECT_EQ(done, steps_single);
    EXPECT_GT(done, 5);
    EXPECT_LT(done, 1000);
    EXPECT_EQ(runs.next_shear_rate(), rate_single);
    expect_same_state(single, runs);
  }
}
