// Small builders shared by the simulator tests: hand-placed disks, random dense states with
// random velocities, and id-keyed views of the state and of the neighbour list.
#pragma once
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "reference_forces.hpp"
#include "sim/core/initial_state.hpp"
#include "sim/core/simulation.hpp"

namespace granular::testing {

struct Disk {
  double x, y, ux = 0, uy = 0, omega = 0, diameter = 1.0;
};

// Disks of mass 1 with the uniform-disk moment of inertia I = m sigma^2 / 8 (docs/MODEL.md section 1).
inline Particles make_disks(const std::vector<Disk>& disks) {
  Particles p;
  p.resize(disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const Disk& d = disks[k];
    p.x[k] = d.x;
    p.y[k] = d.y;
    p.ux[k] = d.ux;
    p.uy[k] = d.uy;
    p.omega[k] = d.omega;
    p.radius[k] = 0.5 * d.diameter;
    p.inv_inertia[k] = 8.0 / (p.mass * d.diameter * d.diameter);
    p.id[k] = static_cast<std::int32_t>(k);
    p.species[k] = 3;
  }
  return p;
}

inline LeesEdwardsBox make_box(double L, double offset = 0.0) {
  LeesEdwardsBox b;
  b.length = L;
  b.offset = offset;
  return b;
}

// Row of each id in the current memory order (the list sorts particles on every build).
inline std::size_t row_of(const Particles& p, std::int32_t id) {
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.id[k] == id) return k;
  return p.size();
}

inline std::vector<double> by_id(const Particles& p, const std::vector<double>& v) {
  std::vector<double> out(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) out[static_cast<std::size_t>(p.id[k])] = v[k];
  return out;
}

using IdPair = std::pair<std::int32_t, std::int32_t>;
inline IdPair ordered(std::int32_t a, std::int32_t b) { return a < b ? IdPair{a, b} : IdPair{b, a}; }

// Pairs of the neighbour list, as id pairs.
inline std::set<IdPair> list_pairs(const Particles& p, const NeighborList& list) {
  std::set<IdPair> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      s.insert(ordered(p.id[i], p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]));
  return s;
}

// Brute force: every pair closer than sigma_ij + extra at any image.
inline std::set<IdPair> brute_pairs(const Particles& p, const LeesEdwardsBox& box, double extra) {
  std::set<IdPair> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = 0, dy = 0;
      int ky = 0;
      reference_nearest_image(p.x[i], p.y[i], p.x[j], p.y[j], box.length, box.offset, dx, dy, ky);
      const double rc = p.radius[i] + p.radius[j] + extra;
      if (dx * dx + dy * dy < rc * rc) s.insert(ordered(p.id[i], p.id[j]));
    }
  return s;
}

// A random state of docs/MODEL.md section 1 with random peculiar and angular velocities.
inline Particles random_moving_state(std::int64_t n, double phi, std::uint64_t seed, double speed,
                                     LeesEdwardsBox& box) {
  Particles p = random_particles(n, phi, seed, 0.125, box);
  SplitMix64 rng{seed ^ 0xABCDEF12345ULL};
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.ux[k] = speed * (2 * rng.uniform() - 1);
    p.uy[k] = speed * (2 * rng.uniform() - 1);
    p.omega[k] = speed * (2 * rng.uniform() - 1);
  }
  return p;
}

// A deterministic, pair-symmetric pseudo-random tangential displacement for planted histories.
inline double planted_ut(std::int32_t a, std::int32_t b) {
  if (a > b) std::swap(a, b);
  SplitMix64 rng{static_cast<std::uint64_t>(a) * 1000003ULL + static_cast<std::uint64_t>(b)};
  return 0.02 * (2 * rng.uniform() - 1);
}

}  // namespace granular::testing
