#include "sim/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
  set_bound(0.0);
}

void Simulation::maybe_rebuild() {
  if (list_.needs_rebuild(p_, box_, strain)) {
    rebuild();
  } else {
    positions_moved();
  }
}

void Simulation::rebuild() {
  list_.build(p_, box_, strain);
  set_bound(0.0);
}

double Simulation::displacement_bound() const {
  const bool valid = bound_step_ == step && bound_builds_ == list_.builds();
  return valid ? displacement_bound_ : std::numeric_limits<double>::infinity();
}

// One parallel region per step with two barriers (on this 2-core VM a fork and join costs
// about two barriers, and there were three of them per step), and a third on the few steps
// that measure the displacement since the last build. One thread runs the same body
// without a region (even an if(false) region costs microseconds, which shows at N = 256).
// Every pass uses the force loop's owner rows, so each thread's particles stay in its core's
// cache; the reductions add the threads' parts in thread order (deterministic for a given
// thread count; one thread gives the bits of the serial loops).
template <bool kTeam>
void Simulation::step_rows(int t, double rate, const ForceRequest& req, const NeighborList::RebuildCriterion& criterion,
                           double bound_before, const SecondKick* kick_before, bool defer_kick) {
  const double dt = params_.dt;
  const std::size_t n = p_.size();
  const std::vector<std::size_t>& rows = forces_.owner_bounds();
  const auto ut = static_cast<std::size_t>(t);
  drift_parts_[ut] = sllod_kick_drift_rows(p_, box_, dt, rate, rows[ut], rows[ut + 1], kick_before);
  if constexpr (kTeam) {
#pragma omp barrier
  }
  // Every thread takes the same decisions from the same parts.
  double max_speed2 = 0.0;
  for (const DriftSums& d : drift_parts_) max_speed2 = std::max(max_speed2, d.max_speed2);
  // The bound on max|D| (neighbor_list.cpp) after this drift: it moved each grain by dt u plus
  // the streaming dt rate (y + dt u_y / 2), whose part dt rate (y - y(0)) is not affine; 8 ulps
  // of L per step cover the rounding of the positions. Only when the bound may be due is D
  // measured from the positions (a pass over 4 arrays): most steps write no per-grain sum.
  double bound = std::numeric_limits<double>::infinity();
  if (bound_before < bound) {
    const double speed = std::sqrt(max_speed2), abs_rate = std::fabs(rate);
    bound = bound_before + dt * speed * (1.0 + 0.5 * dt * abs_rate) + dt * abs_rate * bound_before +
            8.0 * std::numeric_limits<double>::epsilon() * (box_.length + 1.0);
  }
  if (criterion.due(bound * bound, strain)) {
    exact_parts_[ut] = list_.max_displacement2(p_, box_, strain, rows[ut], rows[ut + 1]);
    if constexpr (kTeam) {
#pragma omp barrier
    }
    double exact2 = 0.0;
    for (double e : exact_parts_) exact2 = std::max(exact2, e);
    if (t == 0) ++displacement_measurements_;
    bound = std::sqrt(exact2);
    if (criterion.due(exact2, strain)) {
      bound = 0.0;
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
  }
  if (t == 0) next_bound_ = bound;
  forces_.compute_rows(t, p_, list_, box_, params_.contact, req);
  if constexpr (kTeam) {
#pragma omp barrier
    forces_.merge_rows(t, p_);
  }
  if (!defer_kick) sllod_kick_second_rows(p_, 0.5 * dt, rate, rows[ut], rows[ut + 1]);
}

void Simulation::sllod_step(double rate, bool observe) { advance(rate, observe, nullptr, false); }

// The second half kick of each step but the last is done in the next step's first pass (the
// same operations on the same rows: each thread's rows of the merge are its rows of the next
// drift, since the rows change only at a rebuild, which comes after the drift). Between the
// steps the velocities are at the half step, so nothing outside sees them.
void Simulation::sllod_steps(double rate, std::int64_t count, bool observe_last) {
  const SecondKick kick{0.5 * params_.dt, rate};
  for (std::int64_t k = 0; k < count; ++k)
    advance(rate, observe_last && k + 1 == count, k > 0 ? &kick : nullptr, k + 1 < count);
}

void Simulation::advance(double rate, bool observe, const SecondKick* kick_before, bool defer_kick) {
  const double dt = params_.dt;
  const int threads = std::max(1, params_.threads);
  const double bound_before = displacement_bound();  // read before the step moves on
  forces_.plan(list_, p_.size(), threads);  // the rows of the last step's second kick
  box_.shear_by(rate * dt);                 // the drift does not read the offset; the wrap needs the new one
  strain += rate * dt;
  time += dt;
  ++step;
  shear_rate = rate;
  drift_parts_.assign(static_cast<std::size_t>(threads), {});
  exact_parts_.assign(static_cast<std::size_t>(threads), 0.0);
  const ForceRequest req{rate, dt, true, observe, track_energy};
  // The threads decide on a rebuild from this copy: the one that rebuilds overwrites the list's.
  const NeighborList::RebuildCriterion criterion = list_.rebuild_criterion(p_.size());
  if (threads == 1) {
    step_rows<false>(0, rate, req, criterion, bound_before, kick_before, defer_kick);
  } else {
#pragma omp parallel num_threads(threads)
    step_rows<true>(omp_get_thread_num(), rate, req, criterion, bound_before, kick_before, defer_kick);
  }
  set_bound(next_bound_);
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
  positions_moved();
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
