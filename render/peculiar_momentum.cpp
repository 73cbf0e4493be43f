#include "peculiar_momentum.hpp"

#include <cmath>
#include <stdexcept>

namespace granular::render {

ScaledMomenta scaled_peculiar_momenta(const std::vector<double>& position,
                                      const std::vector<double>& velocity,
                                      const std::vector<double>& mass, double shear_rate) {
  const std::size_t n = mass.size();
  if (position.size() != 2 * n || velocity.size() != 2 * n)
    throw std::invalid_argument("scaled_peculiar_momenta: position/velocity must be N x 2");
  ScaledMomenta out;
  out.q.resize(2 * n, 0.0);
  if (n == 0) return out;
  double sum = 0;  // sum |p_i|^2 / m_i = 2 N T
  for (std::size_t i = 0; i < n; ++i) {
    const double px = mass[i] * (velocity[2 * i] - shear_rate * position[2 * i + 1]);
    const double py = mass[i] * velocity[2 * i + 1];
    out.q[2 * i] = px;
    out.q[2 * i + 1] = py;
    sum += (px * px + py * py) / mass[i];
  }
  out.temperature = sum / (2.0 * double(n));
  if (out.temperature <= 0) {
    out.q.assign(2 * n, 0.0);
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 1.0 / std::sqrt(mass[i] * out.temperature);
    out.q[2 * i] *= s;
    out.q[2 * i + 1] *= s;
  }
  return out;
}

}  // namespace granular::render
