// Passivity of the contact law (docs/MODEL.md section 2): without dashpots and without shear,
// kinetic + rotational + elastic (normal and tangential spring) energy of a frictional packing
// must not grow beyond integration error; with the dashpots it only falls. A tangential spring
// that lags one step (h_t from the u_t of the step before) fails both: it acts as a negative
// damping of about k_t dt / 2 on every sticking contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/config/config.hpp"
#include "sim/core/initial_state.hpp"
#include "sim/observe/observables.hpp"
#include "sim/output/state_io.hpp"

using namespace granular;

namespace {

struct EnergyTrace {
  double start = 0, max = 0, min = 0, end = 0;
  double max_rise = 0;      // largest increase from one sample to the next
  double dissipated = 0;    // Simulation's books over the run
  double tangential = 0;    // largest tangential spring energy seen
};

double stored(const Observables& o) { return o.kinetic_energy + o.rotational_energy + o.elastic_energy; }

// A jammed packing (N = 256, phi = 0.86) given small random velocities and spins, then `steps`
// SLLOD steps at rate 0, sampled every `every` steps.
EnergyTrace trace(double mu, double eta, std::int64_t steps, std::int64_t every) {
  RunConfig c = parse_config("[system]\nN = 256\nphi = 0.86\nseed = 11\n", "passivity");
  c.contact.mu = mu;
  c.contact.eta_n = c.contact.eta_t = eta;
  Simulation sim = simulation_from_seed(c);
  Particles& p = sim.particles();
  SplitMix64 rng{42};
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.ux[i] = 1e-3 * (2 * rng.uniform() - 1);
    p.uy[i] = 1e-3 * (2 * rng.uniform() - 1);
    p.omega[i] = 2e-3 * (2 * rng.uniform() - 1);
  }
  sim.sllod_step(0.0, true);
  EnergyTrace t;
  t.start = t.max = t.min = t.end = stored(measure(sim));
  const double d0 = sim.dissipated_energy;
  for (std::int64_t s = 0; s < steps; s += every) {
    sim.sllod_steps(0.0, every, true);
    const Observables o = measure(sim);
    const double e = stored(o);
    t.max_rise = std::max(t.max_rise, e - t.end);
    t.max = std::max(t.max, e);
    t.min = std::min(t.min, e);
    t.end = e;
    t.tangential = std::max(t.tangential, o.tangential_energy);
  }
  t.dissipated = sim.dissipated_energy - d0;
  return t;
}

}  // namespace

// Undamped, at several mu: the energy stays within 1% of its start (measured: the Verlet
// fluctuation is below 1e-3 of it; friction may only remove energy by sliding), and what
// the books call dissipated is what left the stored energy. The lagged spring grows it 3x at
// mu = 10 over these 40000 steps while booking energy as dissipated.
TEST(Passivity, UndampedFrictionalPackingDoesNotGainEnergy) {
  for (double mu : {0.0, 0.5, 1.0, 10.0}) {
    SCOPED_TRACE("mu = " + std::to_string(mu));
    const EnergyTrace t = trace(mu, 0.0, 40000, 1000);
    std::printf("undamped mu = %g: E_max/E_0 = %.6f, E_end/E_0 = %.6f, dissipated/E_0 = %.6f\n", mu, t.max / t.start,
                t.end / t.start, t.dissipated / t.start);
    EXPECT_LT(t.max, 1.01 * t.start);
    EXPECT_NEAR(t.end - t.start, -t.dissipated, 0.01 * t.start);
    EXPECT_GE(t.dissipated, -1e-12 * t.start);
    if (mu > 0) {
      EXPECT_GT(t.tangential, 0.0) << "the tangential springs must be loaded";
    }
  }
}

// With dashpots the energy only falls: no sample is above the one before by more than 1e-5
// of the start (the Verlet fluctuation of the undamped run is 6e-6). The default eta = 1 and a
// weak eta = 0.001, where the lagged spring's negative damping k_t dt / 2 = 0.005 per contact
// is no longer hidden by the dashpot.
TEST(Passivity, DampedFrictionalPackingOnlyLosesEnergy) {
  for (double eta : {1.0, 0.001})
    for (double mu : {0.5, 10.0}) {
      SCOPED_TRACE("mu = " + std::to_string(mu) + ", eta = " + std::to_string(eta));
      const EnergyTrace t = trace(mu, eta, 20000, 500);
      std::printf("eta = %g, mu = %g: largest rise/E_0 = %.3g, E_end/E_0 = %.6f\n", eta, mu, t.max_rise / t.start,
                  t.end / t.start);
      EXPECT_LT(t.max_rise, 1e-5 * t.start);
      EXPECT_LT(t.end, t.start);
    }
}
