#include "sim/core/initial_state.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim/integrate/fire.hpp"

namespace granular {

Particles random_particles(std::int64_t n, double phi, std::uint64_t seed, double inertia_factor,
                           LeesEdwardsBox& box) {
  if (n <= 0 || n % 4 != 0) throw std::invalid_argument("system.N must be a positive multiple of 4");
  constexpr double kDiameters[4] = {0.7, 0.8, 0.9, 1.0};
  Particles p;
  p.resize(static_cast<std::size_t>(n));
  double area = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    p.id[k] = static_cast<std::int32_t>(i);
    p.species[k] = static_cast<std::int32_t>(i % 4);
    const double d = kDiameters[i % 4];
    p.radius[k] = 0.5 * d;
    p.inv_inertia[k] = 1.0 / (inertia_factor * p.mass * d * d);
    area += std::numbers::pi * d * d / 4.0;
  }
  box.length = std::sqrt(area / phi);
  box.offset = 0.0;
  SplitMix64 rng{seed};
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.x[k] = rng.uniform() * box.length;
    p.y[k] = rng.uniform() * box.length;
  }
  return p;
}

std::int64_t relax_overlaps(Simulation& sim, double force_tolerance, std::int64_t max_iterations) {
  const ContactParams law = sim.params().contact;
  ContactParams elastic = law;
  elastic.mu = 0.0;
  elastic.eta_n = 0.0;
  elastic.eta_t = 0.0;
  elastic.kt = 0.0;
  elastic.normal_force = NormalForce::unclipped;  // pure spring: unclipped = clipped without damping
  sim.params().contact = elastic;
  FireOptions o;
  o.force_tolerance = force_tolerance;
  o.max_iterations = max_iterations;
  o.update_history = false;
  const FireResult r = fire_minimize(sim, o);
  sim.params().contact = law;
  Particles& p = sim.particles();
  std::fill(p.ux.begin(), p.ux.end(), 0.0);
  std::fill(p.uy.begin(), p.uy.end(), 0.0);
  std::fill(p.omega.begin(), p.omega.end(), 0.0);
  std::fill(sim.neighbors().tangential_displacement().begin(), sim.neighbors().tangential_displacement().end(), 0.0);
  sim.rebuild();
  sim.refresh_forces(0.0, true);
  return r.iterations;
}

}  // namespace granular
