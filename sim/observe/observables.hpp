// Observables of docs/MODEL.md section 5 as free functions of the simulator state.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/core/simulation.hpp"

namespace granular {

struct Observables {
  double shear_stress = 0;          // S, paper Eq. (1), contact part
  double pressure = 0;              // P, paper Eq. (2), contact part
  double kinetic_shear_stress = 0;  // S_K = -sum p_x p_y / (m V)
  double kinetic_pressure = 0;      // P_K = sum |p|^2 / (2 m V)
  double coordination_number = 0;   // Z = 2 N_c / N
  double coordination_number_nonrattler = 0;
  double temperature = 0;           // T = sum |p|^2 / (2 m N)
  double kinetic_energy = 0, rotational_energy = 0, elastic_energy = 0;  // elastic: normal + tangential
  double tangential_energy = 0;     // the tangential springs' part of elastic_energy, sum k_t u_t^2 / 2
  std::int64_t contacts = 0;
};

// Uses the contact sums of the simulator's last observed force evaluation.
Observables measure(const Simulation& sim);

// Rattlers: particles with fewer than z_min contacts, removed recursively (z_min = 2 for
// mu > 0, 3 for mu = 0). Returns true for rattlers. `pairs` holds contact pairs i0 j0 i1 j1...
std::vector<bool> find_rattlers(std::size_t n, const std::vector<std::int32_t>& pairs, int z_min);

}  // namespace granular
