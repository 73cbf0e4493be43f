// Initial states: the bidisperse-by-four packing of docs/MODEL.md section 1 at area fraction phi,
// from a seed, and the relaxation of its overlaps before shear starts.
#pragma once
#include <cstdint>

#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"
#include "sim/core/simulation.hpp"

namespace granular {

// Diameters 0.7, 0.8, 0.9, 1.0 sigma_0, N/4 each (species = id mod 4), I = factor m sigma^2.
// Box side L = sqrt(sum_i pi sigma_i^2 / 4 / phi). Positions uniform from the seed;
// velocities zero. N must be divisible by 4.
Particles random_particles(std::int64_t n, double phi, std::uint64_t seed, double inertia_factor,
                           LeesEdwardsBox& box);

// Removes the overlaps of a random state: FIRE minimisation of the elastic energy with the
// contact law made frictionless and undamped (k_n only), to max |F| < tolerance or the
// iteration cap, then velocities and contact history are cleared. Above jamming the result
// is a force-balanced packing with small overlaps. Returns the FIRE iterations used.
std::int64_t relax_overlaps(Simulation& sim, double force_tolerance, std::int64_t max_iterations);

// splitmix64: a portable, documented generator, so the same seed gives the same state on
// every platform and library version.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace granular
