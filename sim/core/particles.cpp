#include "sim/core/particles.hpp"

namespace granular {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &ux, &uy, &omega, &fx, &fy, &torque, &radius, &inv_inertia, &build_x, &build_y})
    v->assign(n, 0.0);
  species.assign(n, 0);
  id.assign(n, 0);
}

void Particles::permute(const std::vector<std::int32_t>& order) {
  std::vector<double> tmp(order.size());
  for (auto* v : {&x, &y, &ux, &uy, &omega, &fx, &fy, &torque, &radius, &inv_inertia, &build_x, &build_y}) {
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = (*v)[static_cast<std::size_t>(order[k])];
    v->swap(tmp);
  }
  std::vector<std::int32_t> itmp(order.size());
  for (auto* v : {&species, &id}) {
    for (std::size_t k = 0; k < order.size(); ++k) itmp[k] = (*v)[static_cast<std::size_t>(order[k])];
    v->swap(itmp);
  }
}

std::size_t Particles::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto* v : {&x, &y, &ux, &uy, &omega, &fx, &fy, &torque, &radius, &inv_inertia, &build_x, &build_y})
    bytes += v->capacity() * sizeof(double);
  return bytes + (species.capacity() + id.capacity()) * sizeof(std::int32_t);
}

}  // namespace granular
