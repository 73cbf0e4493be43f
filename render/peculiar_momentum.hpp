// The scaled peculiar momentum drawn as arrows (issue 5):
//   p_i = m_i (v_i - rate * y_i e_x)        SLLOD peculiar momentum (paper Eqs. 3-4),
//   T   = sum_i |p_i|^2 / (2 m_i N)         granular temperature of the frame (FORMAT.md),
//   q_i = p_i / sqrt(m_i T)                 the scaled momentum, sum_i |q_i|^2 = 2 N.
// y_i is the wrapped position in [0, L): the shear profile has its origin at the box bottom.
#pragma once
#include <vector>

namespace granular::render {

struct ScaledMomenta {
  std::vector<double> q;  // N x 2, p_i / sqrt(m_i T)
  double temperature = 0; // T of the frame
};

// position, velocity: N x 2 (lab frame); mass: N. With T = 0 (all at rest in the shear
// frame) every q_i is zero.
ScaledMomenta scaled_peculiar_momenta(const std::vector<double>& position,
                                      const std::vector<double>& velocity,
                                      const std::vector<double>& mass, double shear_rate);

}  // namespace granular::render
