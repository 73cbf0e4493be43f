#include "sim/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <omp.h>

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

// One parallel region per step with two barriers (on this 2-core VM a fork and join costs
// about two barriers, and there were three of them per step). One thread runs the same body
// without a region (even an if(false) region costs microseconds, which shows at N = 256).
// Every pass uses the force loop's owner rows, so each thread's particles stay in its core's
// cache; the reductions add the threads' parts in thread order (deterministic for a given
// thread count; one thread gives the bits of the serial loops).
template <bool kTeam>
void Simulation::step_rows(int t, double rate, const ForceRequest& req, const NeighborList::RebuildCriterion& criterion) {
  const double dt = params_.dt;
  const std::size_t n = p_.size();
  const std::vector<std::size_t>& rows = forces_.owner_bounds();
  const auto ut = static_cast<std::size_t>(t);
  drift_parts_[ut] = sllod_kick_drift_rows(p_, box_, dt, rate, rows[ut], rows[ut + 1]);
  if constexpr (kTeam) {
#pragma omp barrier
  }
  double max_disp2 = 0.0;  // every thread takes the same decision from the same parts
  for (const DriftSums& d : drift_parts_) max_disp2 = std::max(max_disp2, d.max_disp2);
  if (criterion.due(max_disp2, strain)) {
    if constexpr (kTeam) {
#pragma omp single
      {
        list_.build(p_, box_, strain);  // sorts the particles: new rows for the rest of the step
        forces_.plan(list_, n, params_.threads);
      }
    } else {
      list_.build(p_, box_, strain);
      forces_.plan(list_, n, 1);
    }
  }
  forces_.compute_rows(t, p_, list_, box_, params_.contact, req);
  if constexpr (kTeam) {
#pragma omp barrier
    forces_.merge_rows(t, p_);
  }
  sllod_kick_second_rows(p_, 0.5 * dt, rate, rows[ut], rows[ut + 1]);
}

void Simulation::sllod_step(double rate, bool observe) {
  const double dt = params_.dt;
  const int threads = std::max(1, params_.threads);
  forces_.plan(list_, p_.size(), threads);  // the rows of the last step's second kick
  box_.shear_by(rate * dt);                 // the drift does not read the offset; the wrap needs the new one
  strain += rate * dt;
  time += dt;
  ++step;
  shear_rate = rate;
  drift_parts_.assign(static_cast<std::size_t>(threads), {});
  const ForceRequest req{rate, dt, true, observe, track_energy};
  // The threads decide on a rebuild from this copy: the one that rebuilds overwrites the list's.
  const NeighborList::RebuildCriterion criterion = list_.rebuild_criterion(p_.size());
  if (threads == 1) {
    step_rows<false>(0, rate, req, criterion);
  } else {
#pragma omp parallel num_threads(threads)
    step_rows<true>(omp_get_thread_num(), rate, req, criterion);
  }
  sums_ = forces_.finish(req, p_.size());
  if (track_energy) {
    double sum_uxuy = 0.0;
    for (const DriftSums& d : drift_parts_) sum_uxuy += d.sum_uxuy;
    // Power of the shear: rate V (S + S_K), with the half-step velocities the forces saw.
    shear_work += dt * rate * (-sums_.virial_xy - p_.mass * sum_uxuy);
    dissipated_energy += sums_.dissipated;
  }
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
