// The contact law over a block of neighbour-list slots at once (the inner part of the pair
// loop of pair_forces.cpp). Every slot is evaluated and non-contacts are masked by selects,
// so the loop has no branch and the compiler vectorises it with gathers; pair_forces.cpp
// then sums the slots' forces in slot order, exactly as a loop with a branch per slot would.
#pragma once
#include <cstddef>
#include <cstdint>

#include "sim/core/box.hpp"

namespace granular {

constexpr std::size_t kSlotBlock = 256;

// Per-slot results, one row of kSlotBlock values per quantity (rows indexed by SlotRow).
enum SlotRow : std::size_t {
  kFx, kFy,         // force on the owner (zero for non-contacts)
  kTi, kTj,         // sigma_i/2 f_t and sigma_j/2 f_t (the torques are minus these)
  kDissipated,      // energy lost in this slot this step
  kVxy, kVyx, kVxx, kVyy,  // r_a F_b
  kElastic,         // k_n delta^2/2
  kElasticT,        // k_t u_t^2/2 (the tangential spring)
  kUtNext,          // u_t after this step (zero where the contact ended); the caller stores it
  kContact,         // 1 where delta > 0, else 0 (a double: one lane width for the whole loop)
  kSlotRows
};

struct SlotBlock {
  alignas(64) double v[kSlotRows][kSlotBlock];
};

struct SlotInputs {
  const std::int32_t* owner;
  const std::int32_t* partner;
  const double *x, *y, *ux, *uy, *om, *rad;
  const double* ut_slot;  // u_t per slot at the start of the step
  LeesEdwardsBox box;
  double kn, kt, eta_n, eta_t, mu, rate, dt;
  bool clipped, update_history;
  int rows;  // which rows beyond the forces, torques, u_t and kContact to fill (SlotRowSet)
};

// kRowsForces: none; kRowsWork: kDissipated and kVyx (the energy books); kRowsStress: also kVxy
// (stress control); kRowsAll: every row (observables).
enum SlotRowSet : int { kRowsForces = 0, kRowsWork = 1, kRowsStress = 2, kRowsAll = 3 };

// Slots [k0, k0 + count), count <= kSlotBlock, into out (kSlotRows rows of kSlotBlock).
// Returns the largest |F|^2 of one contact among them (0 without contacts).
// A plain restrict pointer: GCC 12 does not vectorise stores into the arrays of a struct
// reached through a reference.
double contact_block(std::size_t k0, std::size_t count, const SlotInputs& in, double* __restrict out);

}  // namespace granular
