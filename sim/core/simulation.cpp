#include "sim/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "sim/core/team_barrier.hpp"
#include "sim/integrate/sllod.hpp"
#include "sim/integrate/speed_bound.hpp"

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

namespace {
// What rounding may add to max|D| when positions are updated: 8 ulps of L (the SLLOD step and
// the affine strain step both add it to their bound).
double position_rounding(const LeesEdwardsBox& box) {
  return 8.0 * std::numeric_limits<double>::epsilon() * (box.length + 1.0);
}

// The bound on max|D| (neighbor_list.cpp) after a drift with largest speed^2 max_speed2: it
// moved each grain by dt u plus the streaming dt rate (y + dt u_y / 2), whose part
// dt rate (y - y(0)) is not affine; 8 ulps of L per step cover the rounding of the positions.
double advance_bound(double bound, double max_speed2, double dt, double rate, const LeesEdwardsBox& box) {
  if (!(bound < std::numeric_limits<double>::infinity())) return std::numeric_limits<double>::infinity();
  const double speed = std::sqrt(max_speed2), abs_rate = std::fabs(rate);
  return bound + dt * speed * (1.0 + 0.5 * dt * abs_rate) + dt * abs_rate * bound + position_rounding(box);
}

void add_drift(DriftSums& total, const DriftSums& part) {
  total.sum_uxuy += part.sum_uxuy;
  total.max_speed2 = std::max(total.max_speed2, part.max_speed2);
}

// Sweeps need a few bands between the first ones and the last (whose tasks wait for the end
// of the sweep) for the state of a band to be reused.
constexpr std::size_t kSweepBands = 6;
}  // namespace

// The skin criterion, judged from the displacement bound where trust_bound and the bound is
// valid, else from D measured at the positions (which then becomes the bound).
void Simulation::rebuild_if_due(bool trust_bound) {
  const NeighborList::RebuildCriterion criterion = list_.rebuild_criterion(p_.size());
  const double bound = trust_bound ? displacement_bound() : std::numeric_limits<double>::infinity();
  if (std::isfinite(bound) && !criterion.due(bound * bound, strain)) return;
  const double exact2 = list_.max_displacement2(p_, box_, strain, 0, p_.size());
  if (criterion.due(exact2, strain))
    rebuild();
  else
    set_bound(std::sqrt(exact2));
}

void Simulation::maybe_rebuild() { rebuild_if_due(false); }

void Simulation::rebuild() {
  list_.build(p_, box_, strain);
  set_bound(0.0);
}

double Simulation::displacement_bound() const {
  const bool valid = bound_step_ == step && bound_builds_ == list_.builds();
  return valid ? displacement_bound_ : std::numeric_limits<double>::infinity();
}

// A stretch of steps at one rate is one parallel region: one barrier per step (after the
// drift: the list's criterion needs every thread's largest speed, and the force loop reads the
// rows at the ends of the other threads' ranges), a second on the few steps that measure the
// displacement since the last build, and one fork and join for the whole stretch (on this
// 2-core VM a fork and join costs about two barriers). After its force loop a thread moves
// the rows that no other thread reads at once; its shared rows wait only for the earlier
// threads' loops (TeamFlags), as do the sums that the energy books and the SC feedback read. One thread runs the same body without a region (even an
// if(false) region costs microseconds, which shows at N = 256). Every pass uses the force
// loop's owner rows, which change only at a rebuild (after the drift): each thread's particles
// stay in its core's cache, and each second half kick but the last is done in the next step's
// first pass over the same rows (the same operations, one pass fewer). Every thread keeps its
// own copy of the box, strain and bound, computed alike, so that no step needs a serial part;
// thread 0 keeps the energy books. The reductions add the threads' parts in thread order
// (deterministic for a given thread count; one thread gives the bits of the serial loops).
template <bool kTeam>
void Simulation::stretch_rows(int t, const Stretch& run, TeamBarrier* barrier, TeamFlags* done) {
  const double dt = params_.dt;
  const StressFeedback* feedback = run.feedback;
  double rate = run.rate, rate_before = run.rate;  // this step's, and the last step's (its second kick)
  const std::size_t n = p_.size();
  const std::vector<std::size_t>& rows = forces_.owner_bounds();  // re-planned only in the rebuild
  const auto ut = static_cast<std::size_t>(t);
  const int threads = kTeam ? params_.threads : 1;
  LeesEdwardsBox box = run.box;
  const double volume = box.area();
  double strain_now = run.strain, bound_before = run.bound;
  bool sense = false;  // this thread's side of the barrier
  // A pass over this thread's rows: first those that no other thread reads, then, once the
  // threads before this one have finished their force loop of this step and their reactions
  // on these rows are added, the shared rows (PairForces::shared_rows). `pass(b, e)` moves rows
  // [b, e); the rows go in order within each group.
  // The first pass of a stretch takes the rows in the same order (without waiting), so that
  // its sums add up as every later pass's do: a stretch gives the bits of single steps.
  auto in_pass_order = [&](std::int64_t step_count, bool after_loop, auto&& pass) {
    if constexpr (kTeam) {
      std::size_t from = rows[ut];
      for (const auto& [b, e] : forces_.shared_rows(t)) {
        if (b > from) pass(from, b);
        from = e;
      }
      if (from < rows[ut + 1]) pass(from, rows[ut + 1]);
      if (after_loop) {
        for (int u = 0; u < t; ++u) done->wait_for(u, step_count);
        forces_.merge_rows(t, p_);
      }
      for (const auto& [b, e] : forces_.shared_rows(t)) pass(b, e);
    } else {  // one thread: band by band (the bands' sums are added in band order)
      (void)step_count;
      (void)after_loop;
      for (std::size_t band = 0; band < forces_.band_count(); ++band) pass(forces_.band_begin(band), forces_.band_end(band));
    }
  };
  // The first half kick and drift of rows [b, e) in the current box (with the last step's
  // second half kick first where `kick`); one thread adds each band's sums as a whole, as a
  // sweep does.
  auto drift_rows = [&](std::size_t b, std::size_t e, DriftSums& sums, const SecondKick* kick) {
    if constexpr (kTeam) {
      sllod_kick_drift_rows(p_, box, dt, rate, b, e, sums, kick);
    } else {
      DriftSums part;
      sllod_kick_drift_rows(p_, box, dt, rate, b, e, part, kick);
      add_drift(sums, part);
    }
  };
  // One thread: the largest speed of the last step's drift and force of one contact, for the
  // speed bounds of a sweep (sim/integrate/speed_bound.hpp).
  bool have_before = false;
  double speed2_before = 0.0, force2_before = 0.0;
  // The first step's first half kick and drift, with the forces of the step before the stretch
  // (the drift does not read the offset; the wrap needs the new one). The drift's sums go to
  // alternate halves of drift_parts_, so that a thread writing the next step's never meets one
  // still reading this step's (a barrier lies between).
  box.shear_by(rate * dt);
  strain_now += rate * dt;
  // Read before any thread can rebuild (that comes after the next barrier).
  NeighborList::RebuildCriterion criterion = list_.rebuild_criterion(n);
  DriftSums* parts = drift_parts_.data();
  const auto nt = static_cast<std::size_t>(threads);
  parts[ut] = {};
  in_pass_order(0, false, [&](std::size_t b, std::size_t e) { drift_rows(b, e, parts[ut], nullptr); });
  if constexpr (kTeam) barrier->wait(sense);
  std::int64_t k = 0;
  for (; k < run.count; ++k) {
    const bool stop = feedback && strain_now - feedback->strain_from >= feedback->strain_span;
    const bool last = k + 1 == run.count || stop;
    const ForceRequest req{rate, dt, true, run.observe_last && k + 1 == run.count,
                           track_energy || feedback || track_stress, feedback || track_stress};
    const DriftSums* this_step = parts + (static_cast<std::size_t>(k) % 2) * nt;
    // Every thread takes the same decisions from the same parts.
    DriftSums drift;
    for (std::size_t u = 0; u < nt; ++u) add_drift(drift, this_step[u]);
    const double max_speed2 = drift.max_speed2, sum_uxuy = drift.sum_uxuy;
    // The bound on max|D| after this drift (advance_bound). Only when the bound may be due is D
    // measured from the positions (a pass over 4 arrays): most steps write no per-grain sum.
    double bound = advance_bound(bound_before, max_speed2, dt, rate, box);
    if (criterion.due(bound * bound, strain_now)) {
      exact_parts_[ut] = list_.max_displacement2(p_, box, strain_now, rows[ut], rows[ut + 1]);
      if constexpr (kTeam) barrier->wait(sense);
      double exact2 = 0.0;
      for (double e : exact_parts_) exact2 = std::max(exact2, e);
      if (t == 0) ++displacement_measurements_;
      bound = std::sqrt(exact2);
      if (criterion.due(exact2, strain_now)) {
        bound = 0.0;
        if constexpr (kTeam) {
#pragma omp single
          {
            list_.build(p_, box, strain_now);  // sorts the particles: new rows from here on
            forces_.plan(list_, n, params_.threads);
          }
        } else {
          list_.build(p_, box, strain_now);
          forces_.plan(list_, n, 1);
        }
      }
    }
    bound_before = bound;
    if constexpr (!kTeam) {
      // Up to sweep_steps steps in one sweep over the bands when the lists of the steps after
      // this one are sure to be valid: the chained bounds on their largest speeds keep the
      // skin criterion clear (so none of them would measure or rebuild). The same operations
      // as single steps, in the same order within each band: the same bits.
      const std::size_t nb = forces_.band_count();
      std::size_t steps = 0;  // of the sweep: 0 (none) or 2 .. sweep_steps
      // The boxes and strains that single steps reach (step s's at s): probed below, and kept
      // for the sweep.
      std::vector<LeesEdwardsBox>& boxes = sweep_boxes_;
      std::vector<double>& strains = sweep_strains_;
      boxes.assign(1, box);
      strains.assign(1, strain_now);
      auto add_step = [&]() {
        boxes.push_back(boxes.back());
        boxes.back().shear_by(rate * dt);
        strains.push_back(strains.back() + rate * dt);
      };
      if (params_.band_sweeps && !feedback && have_before && forces_.banded() && nb >= kSweepBands &&
          std::isfinite(bound)) {
        const auto most = std::min({static_cast<std::size_t>(std::max(params_.sweep_steps, 0)),
                                    forces_.halo_bands() + 1, nb - 3, static_cast<std::size_t>(run.count - k - 1)});
        SpeedBoundInputs in;
        in.speed_before = std::sqrt(speed2_before);
        in.force_before = std::sqrt(force2_before);
        in.speed_now = std::sqrt(max_speed2);
        in.neighbours = forces_.max_neighbours();
        in.mass = p_.mass;
        in.shear_rate = rate;
        in.dt = dt;
        in.max_diameter = criterion.max_diameter;
        in.skin = criterion.skin;
        double worst = bound;
        for (std::size_t s = 1; s < most; ++s) {  // may step s's loop run in the sweep?
          add_step();
          const double v = next_speed_bound(in, params_.contact);
          worst = advance_bound(worst, v * v, dt, rate, boxes[s]);
          if (criterion.due(worst * worst, strains[s])) break;
          steps = s + 1;
          const double f = contact_force_bound(in, params_.contact);  // step s - 1's, for step s + 1
          in.speed_before = in.speed_now;
          in.force_before = f;
          in.speed_now = v;
        }
      }
      if (steps >= 2) {
        if (boxes.size() == steps) add_step();  // the box of the sweep's last pass (step `steps`)
        SweepSums& r = sweep_sums_;
        band_sweep(boxes, rate, req, r);
        if (track_energy) {  // as books() for each step
          for (std::size_t s = 0; s < steps; ++s) {
            shear_work += dt * rate * (-r.loops[s].virial_yx - p_.mass * (s == 0 ? sum_uxuy : r.drifts[s].sum_uxuy));
            dissipated_energy += r.loops[s].dissipated;
          }
        }
        // Each step's bound, as its own iteration computes it; the speed bounds say none is due.
        for (std::size_t s = 1; s < steps; ++s) {
          bound_before = advance_bound(bound_before, r.drifts[s].max_speed2, dt, rate, boxes[s]);
          if (criterion.due(bound_before * bound_before, strains[s]))
            throw std::logic_error("sweep at step " + std::to_string(step + k + s) +
                                   ": the speed bound (sim/integrate/speed_bound.hpp) did not hold; please report this");
        }
        speed2_before = r.drifts[steps - 1].max_speed2;
        force2_before = r.loops[steps - 1].max_force2;
        box = boxes[steps];
        strain_now = strains[steps];
        criterion = list_.rebuild_criterion(n);
        parts[(static_cast<std::size_t>(k) + steps) % 2 * nt + ut] = r.drifts[steps];
        rate_before = rate;
        ++sweeps_;
        swept_steps_ += static_cast<std::int64_t>(steps);
        k += static_cast<std::int64_t>(steps) - 1;  // with the loop's ++k: the next iteration is the step after
        continue;
      }
    }
    forces_.compute_rows(t, p_, list_, box, params_.contact, req);
    if constexpr (!kTeam) {
      have_before = true;
      speed2_before = max_speed2;
      force2_before = forces_.total().max_force2;
    }
    // No barrier here: a thread's rows that no other thread reads move on at once (below); the
    // sums of all threads are read only once each thread has published its loop's end.
    if constexpr (kTeam) done->publish(t, k + 1);
    // The sums of all threads' loops (written again only after the next barrier), once each
    // thread has published its loop's end: thread 0 keeps the energy books with them.
    auto books = [&]() {
      if constexpr (kTeam)
        for (int u = 0; u < threads; ++u) done->wait_for(u, k + 1);
      const ContactSums sums = forces_.total();
      if (t == 0 && track_energy) {
        // Power of the shear, -rate V P_yx = -rate (sum r_y F_x + m sum u_x u_y) with the
        // half-step velocities the forces saw (docs/MODEL.md section 3): not -rate sum r_x F_y,
        // which differs by the tangential forces at O(delta/sigma).
        shear_work += dt * rate * (-sums.virial_yx - p_.mass * sum_uxuy);
        dissipated_energy += sums.dissipated;
      }
      return sums;
    };
    rate_before = rate;
    if (feedback) {  // every thread, from the same sums: the next step's rate before its first pass
      const double S = -books().virial_xy / volume;
      rate += dt * (feedback->target_stress - S) / feedback->Q;
    }
    const bool books_after_pass = !feedback && t == 0 && track_energy;
    if (last) {
      in_pass_order(k + 1, true, [&](std::size_t b, std::size_t e) { sllod_kick_second_rows(p_, 0.5 * dt, rate_before, b, e); });
      if (books_after_pass) books();
      ++k;
      break;
    }
    // The next step: its box, its criterion, and its first pass (this step's second half kick,
    // the next one's first half kick and drift).
    box.shear_by(rate * dt);
    strain_now += rate * dt;
    criterion = list_.rebuild_criterion(n);
    DriftSums& next = parts[(static_cast<std::size_t>(k + 1) % 2) * nt + ut];
    next = {};
    const SecondKick kick{0.5 * dt, rate_before};
    in_pass_order(k + 1, true, [&](std::size_t b, std::size_t e) { drift_rows(b, e, next, &kick); });
    if (books_after_pass) books();
    if constexpr (kTeam) barrier->wait(sense);
  }
  if (t == 0) {  // no thread reads these members inside the stretch (each has its copies)
    box_ = box;
    strain = strain_now;
    next_bound_ = bound_before;
    steps_done_ = k;
    last_rate_ = rate_before;
    next_rate_ = rate;
  }
}

// The tasks of sweep_schedule, with what each does: a loop adds its band's forces; a pass
// adds the halo of its band (PairForces::fold_band: its forces are then complete), kicks and
// drifts it, and clears its forces for the next step's loop. Step 0's forces are cleared band
// by band just before the loop that first adds to them.
void Simulation::band_sweep(const std::vector<LeesEdwardsBox>& boxes, double rate, const ForceRequest& req,
                            SweepSums& out) {
  const double dt = params_.dt;
  const SecondKick kick{0.5 * dt, rate};
  const std::size_t steps = boxes.size() - 1, nb = forces_.band_count(), last = nb - 1;
  if (sweep_layout_ != list_.layout_version() || sweep_bands_ != nb) {
    sweep_orders_.assign(PairForces::kMaxSweepSteps + 1, {});
    sweep_layout_ = list_.layout_version();
    sweep_bands_ = nb;
  }
  std::vector<SweepTask>& order = sweep_orders_[steps];
  if (order.empty()) order = sweep_schedule(nb, steps, forces_.halo_bands());
  band_drift_.assign((steps + 1) * nb, {});
  forces_.clear_band(0, p_);
  forces_.clear_band(1, p_);
  forces_.clear_band(last, p_);
  for (const SweepTask& task : order) {
    const std::size_t k = task.band, s = task.stage / 2;
    if (task.stage % 2 == 0) {
      if (s == 0 && k >= 1 && k + 1 < last) forces_.clear_band(k + 1, p_);
      forces_.band_loop(k, p_, list_, boxes[s], params_.contact, req, static_cast<int>(s));
    } else {  // the pass of step s + 1
      forces_.fold_band(k, p_);
      sllod_kick_drift_rows(p_, boxes[s + 1], dt, rate, forces_.band_begin(k), forces_.band_end(k),
                            band_drift_[(s + 1) * nb + k], &kick);
      if (s + 1 < steps) forces_.clear_band(k, p_);
    }
  }
  out.loops.resize(steps);
  for (std::size_t s = 0; s < steps; ++s) out.loops[s] = forces_.close_bands(static_cast<int>(s));
  out.drifts.assign(steps + 1, {});
  for (std::size_t s = 1; s <= steps; ++s)
    for (std::size_t k = 0; k < nb; ++k) add_drift(out.drifts[s], band_drift_[s * nb + k]);
}

void Simulation::sllod_step(double rate, bool observe) { sllod_steps(rate, 1, observe); }

void Simulation::sllod_steps(double rate, std::int64_t count, bool observe_last) {
  run_stretch(rate, count, observe_last, nullptr);
}

std::int64_t Simulation::sllod_steps(double rate, std::int64_t count, bool observe_last,
                                     const StressFeedback& feedback) {
  return run_stretch(rate, count, observe_last, &feedback);
}

std::int64_t Simulation::run_stretch(double rate, std::int64_t count, bool observe_last,
                                     const StressFeedback* feedback) {
  next_rate_ = rate;
  if (count <= 0) return 0;
  const double dt = params_.dt;
  const int threads = std::max(1, params_.threads);
  const Stretch run{rate, count, observe_last, feedback, displacement_bound(), box_, strain};
  forces_.plan(list_, p_.size(), threads);  // the rows of the last second kick
  drift_parts_.assign(2 * static_cast<std::size_t>(threads), {});
  exact_parts_.assign(static_cast<std::size_t>(threads), 0.0);
  if (threads == 1) {
    stretch_rows<false>(0, run, nullptr, nullptr);
  } else {
    TeamBarrier barrier(threads);
    TeamFlags loops_done(threads);
    bool full_team = true;
#pragma omp parallel num_threads(threads)
    {
      // The rows are planned for `threads`; a smaller team (OMP_THREAD_LIMIT) would leave
      // rows out and wait forever at the barrier: it does nothing, and the step fails.
      if (omp_get_num_threads() == threads) {
        stretch_rows<true>(omp_get_thread_num(), run, &barrier, &loops_done);
      } else {
#pragma omp master
        full_team = false;
      }
    }
    if (!full_team)
      throw std::runtime_error("OpenMP gave fewer than the " + std::to_string(threads) +
                               " threads asked for (OMP_THREAD_LIMIT?); run with fewer --threads");
  }
  const std::int64_t done = steps_done_;
  for (std::int64_t k = 0; k < done; ++k) time += dt;  // as single steps add it
  step += done;
  shear_rate = last_rate_;
  set_bound(next_bound_);
  sums_ = forces_.finish(ForceRequest{last_rate_, dt, true, observe_last && done == count, track_energy || feedback},
                         p_.size());
  return done;
}

void Simulation::refresh_forces(double rate, bool observe) {
  // The positions are those the bound was last carried to (a step, an affine strain or a
  // measurement): the list is rebuilt exactly when a measurement would rebuild it.
  rebuild_if_due(true);
  ForceRequest req{rate, params_.dt, false, observe};
  sums_ = forces_.compute(p_, list_, box_, params_.contact, req, params_.threads);
}

// The bound on max|D| (neighbor_list.cpp) goes along: the map x += d_gamma y moves D by
// d_gamma D_y (the affine part d_gamma (y - y(0)) of the new strain is taken out, and across
// the boundary in y the new offset makes up the difference), so |D| grows by at most
// |d_gamma| |D|; 8 ulps of L cover the rounding, as in the SLLOD step.
void Simulation::affine_strain(double d_gamma) {
  const double bound = displacement_bound();
  for (std::size_t i = 0; i < p_.size(); ++i) p_.x[i] += d_gamma * p_.y[i];
  box_.shear_by(d_gamma);
  for (std::size_t i = 0; i < p_.size(); ++i) box_.wrap(p_.x[i], p_.y[i]);
  strain += d_gamma;
  if (std::isfinite(bound))
    set_bound(bound * (1.0 + std::fabs(d_gamma)) + position_rounding(box_));
  else
    positions_moved();
}

std::size_t Simulation::load_affine_springs(double d_gamma) {
  rebuild_if_due(true);
  return load_affine_strain(list_, p_, box_, params_.contact, d_gamma);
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
