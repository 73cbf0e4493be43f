// Sums over the particle rows (virial, energies, the kinetic shear stress) are taken in fixed
// blocks of kRowBlock rows, each block from zero, and the blocks are then added in block
// order; threads split the rows only at block boundaries, and a thread's forces on rows that
// other threads also reach are added in the serial order (pair_forces.cpp). So no result
// depends on the thread count or on where the rows are split, and the split may follow the
// measured speed of each core (Simulation::sllod_step).
#pragma once
#include <cstddef>

namespace granular {

constexpr std::size_t kRowBlock = 32;

constexpr std::size_t row_blocks(std::size_t rows) { return (rows + kRowBlock - 1) / kRowBlock; }

}  // namespace granular
