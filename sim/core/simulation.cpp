#include "sim/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/integrate/sllod.hpp"

namespace granular {

Simulation::Simulation(Particles particles, LeesEdwardsBox box, SimulationParams params, bool build_list)
    : p_(std::move(particles)), box_(box), params_(params) {
  double dmax = 0.0;
  for (double r : p_.radius) dmax = std::max(dmax, 2.0 * r);
  list_ = NeighborList(params_.skin, dmax);
  if (!build_list) return;
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.y[i]);
  list_.build(p_, box_, strain);
}

void Simulation::maybe_rebuild() {
  if (list_.needs_rebuild(p_, strain)) list_.build(p_, box_, strain);
}

void Simulation::rebuild() { list_.build(p_, box_, strain); }

void Simulation::sllod_step(double rate, bool observe) {
  const double dt = params_.dt;
  const DriftSums drift = sllod_kick_drift(p_, box_, dt, rate, params_.threads);
  const double sum_uxuy = drift.sum_uxuy;
  strain += rate * dt;
  time += dt;
  ++step;
  shear_rate = rate;
  if (list_.needs_rebuild(p_.size(), drift.max_disp2, strain)) list_.build(p_, box_, strain);
  ForceRequest req{rate, dt, true, observe, track_energy};
  sums_ = forces_.compute(p_, list_, box_, params_.contact, req, params_.threads);
  if (track_energy) {
    // Power of the shear: rate V (S + S_K), with the half-step velocities the forces saw.
    shear_work += dt * rate * (-sums_.virial_xy - p_.mass * sum_uxuy);
    dissipated_energy += sums_.dissipated;
  }
  sllod_kick_second(p_, 0.5 * dt, rate, params_.threads);
}

void Simulation::refresh_forces(double rate, bool observe) {
  maybe_rebuild();
  ForceRequest req{rate, params_.dt, false, observe};
  sums_ = forces_.compute(p_, list_, box_, params_.contact, req, params_.threads);
}

void Simulation::affine_strain(double d_gamma) {
  for (std::size_t i = 0; i < p_.size(); ++i) p_.x[i] += d_gamma * p_.y[i];
  box_.shear_by(d_gamma);
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.y[i]);
  strain += d_gamma;
}

void Simulation::check_stability() const {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.y[i]) || !std::isfinite(p_.ux[i]) ||
        !std::isfinite(p_.uy[i]) || !std::isfinite(p_.omega[i]))
      throw std::runtime_error("unstable run: non-finite state at step " + std::to_string(step) +
                               ", particle id " + std::to_string(p_.id[i]) +
                               " (reduce integrator.dt)");
  }
  const auto& start = list_.start();
  const auto& partner = list_.partner();
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (auto k = start[i]; k < start[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(partner[static_cast<std::size_t>(k)]);
      double dx = p_.x[i] - p_.x[j], dy = p_.y[i] - p_.y[j];
      box_.minimum_image(dx, dy);
      const double half_sigma = 0.5 * (p_.radius[i] + p_.radius[j]);
      if (dx * dx + dy * dy < half_sigma * half_sigma)
        throw std::runtime_error("unstable run: particles " + std::to_string(p_.id[i]) + " and " +
                                 std::to_string(p_.id[j]) + " overlap by more than half their contact distance at step " +
                                 std::to_string(step) + " (reduce integrator.dt)");
    }
}

}  // namespace granular
