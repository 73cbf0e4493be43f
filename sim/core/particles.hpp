// Particle state as structure of arrays (hot loops stream over these). Rows are in memory
// order, which the neighbour list may permute for locality; `id` is the stable identity.
#pragma once
#include <cstdint>
#include <vector>

namespace granular {

struct Particles {
  std::vector<double> x, y;          // positions, wrapped into [0, L)
  std::vector<double> ux, uy;        // peculiar velocity p_i / m (lab velocity minus shear_rate*y e_x)
  std::vector<double> omega;         // angular velocity, counter-clockwise positive
  std::vector<double> fx, fy;        // total contact force on i
  std::vector<double> torque;        // total contact torque on i
  std::vector<double> radius;        // sigma_i / 2
  std::vector<double> inv_inertia;   // 1 / I_i
  std::vector<double> build_x, build_y;  // position at the last neighbour build (skin criterion)
  std::vector<std::int32_t> species; // 0..3 for diameters 0.7, 0.8, 0.9, 1.0
  std::vector<std::int32_t> id;      // stable identity 0..N-1
  double mass = 1.0;                 // all grains have the same mass m

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Reorder every per-particle array: new row k takes old row order[k].
  void permute(const std::vector<std::int32_t>& order);
  // Bytes held by the per-particle arrays (capacity), for the memory report of the benchmark.
  std::size_t memory_bytes() const;
};

}  // namespace granular
