// The simulator state (particles, Lees-Edwards box, neighbour list with contact history,
// time, strain) and the one SLLOD step that every shear protocol is built from.
#pragma once
#include <cstdint>
#include <limits>

#include "sim/contact/contact_law.hpp"
#include "sim/contact/pair_forces.hpp"
#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"
#include "sim/core/band_sweep.hpp"
#include "sim/neighbor/neighbor_list.hpp"
#include "sim/integrate/sllod.hpp"

namespace granular {

struct SimulationParams {
  ContactParams contact;
  double dt = 0.05;
  double skin = 0.2;
  int threads = 1;
  // One thread: take up to sweep_steps (2 .. PairForces::kMaxSweepSteps) steps per sweep over
  // the bands where the speed bounds allow (Simulation::sllod_steps; the same bits as
  // without); band_sweeps = false: one step per pass.
  bool band_sweeps = true;
  int sweep_steps = static_cast<int>(PairForces::kMaxSweepSteps);
};

class Simulation {
 public:
  // Wraps positions and builds the neighbour list (which sorts the particles), unless
  // build_list is false (restoring an exact checkpoint whose list is restored after).
  Simulation(Particles particles, LeesEdwardsBox box, SimulationParams params, bool build_list = true);

  // One velocity-Verlet SLLOD step at the given shear rate. With observe = true the contact
  // sums of this step's force evaluation are kept for observables().
  void sllod_step(double shear_rate, bool observe);
  // `count` such steps at one rate, the last observed if observe_last: the same bits as
  // count calls of sllod_step, with one pass over the state fewer per step (each second half
  // kick is done in the next step's first pass).
  void sllod_steps(double shear_rate, std::int64_t count, bool observe_last);
  // Stress control (docs/MODEL.md, SC): after each step the rate follows d(rate)/dt = (S0 - S)/Q by
  // explicit Euler, rate += dt (S0 - S)/Q, with S = -virial_xy/V of that step's contact forces.
  // A stretch with this feedback ends early, after the step at which strain - strain_from
  // reaches strain_span (all threads see the same strain, so they stop together).
  struct StressFeedback {
    double target_stress = 0, Q = 1;
    double strain_from = 0, strain_span = std::numeric_limits<double>::infinity();
  };
  // Up to `count` steps starting at `shear_rate` under the feedback, the last observed if
  // observe_last and the stretch ran to `count`: the same bits as single steps with the rate
  // updated between them. Returns the steps done; the rate for the next one is next_shear_rate().
  std::int64_t sllod_steps(double shear_rate, std::int64_t count, bool observe_last, const StressFeedback& feedback);
  double next_shear_rate() const { return next_rate_; }
  // Recomputes forces at the current positions without touching the contact history
  // (used after a restart or an affine strain step); rebuilds the list first if the skin
  // criterion asks for it, judged from the displacement bound where that is valid.
  void refresh_forces(double shear_rate, bool observe);
  // Forces a neighbour-list build (sorts particles); done at every checkpoint.
  void rebuild();
  // Affine strain step x += d_gamma y and offset += d_gamma L (quasi-static shear); the
  // displacement bound stays valid (grown by the step).
  void affine_strain(double d_gamma);
  // After affine_strain(d_gamma): the tangential springs take the step's motion of the contact
  // points under the stick rule (load_affine_strain, docs/MODEL.md section 4.2), with the list
  // rebuilt first where the skin criterion asks. Returns the contacts that slid.
  std::size_t load_affine_springs(double d_gamma);

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  LeesEdwardsBox& box() { return box_; }
  const LeesEdwardsBox& box() const { return box_; }
  NeighborList& neighbors() { return list_; }
  const NeighborList& neighbors() const { return list_; }
  PairForces& pair_forces() { return forces_; }
  const PairForces& pair_forces() const { return forces_; }
  const ContactSums& last_sums() const { return sums_; }
  const SimulationParams& params() const { return params_; }
  SimulationParams& params() { return params_; }

  std::int64_t step = 0;
  double time = 0.0;
  double strain = 0.0;
  double shear_rate = 0.0;  // the rate of the last step (part of the state for SC)
  // Energy bookkeeping of SLLOD steps (docs/MODEL.md section 3): the work done by the shear,
  // integral of -shear_rate V P_yx dt (sum r_y F_x and the kinetic term, not the S of paper
  // Eq. 1, which is sum r_x F_y), and the energy dissipated in the contacts. With the
  // stored energy H = kinetic + rotational + elastic, W - D - (H - H_0) = 0 up to the
  // integration error.
  double shear_work = 0.0;
  double dissipated_energy = 0.0;
  bool track_energy = true;
  // Fill last_sums().virial_xy on steps that are not observed, as stress control's steps do
  // (the energy books need only virial_yx).
  bool track_stress = false;

  // Checks the state for NaN or overlaps beyond a diameter; throws naming step and particle.
  void check_stability() const;

  // Rebuilds the list if the skin criterion, measured from the positions, asks for it (the
  // measured displacement becomes the bound). Code that moves particles other than through
  // sllod_step or affine_strain calls this or positions_moved().
  void maybe_rebuild();
  // Drops the bound on the displacement since the last build that sllod_step carries from step
  // to step: its next step measures the displacement from the positions.
  void positions_moved() { bound_step_ = -1; }
  // That bound (an upper bound of max|D| of NeighborList::max_displacement2), or infinity
  // where it is not valid for the next sllod_step.
  double displacement_bound() const;
  // How many sllod_steps measured the displacement from the positions (for the benchmark).
  std::int64_t displacement_measurements() const { return displacement_measurements_; }
  // How many sweeps sllod_steps made, and how many steps they took (for the benchmark and the
  // tests).
  std::int64_t sweeps() const { return sweeps_; }
  std::int64_t swept_steps() const { return swept_steps_; }

 private:
  void rebuild_if_due(bool trust_bound);
  void set_bound(double bound) {
    displacement_bound_ = bound;
    bound_step_ = step;
    bound_builds_ = list_.builds();
  }
  // A stretch of sllod_steps: what every thread starts from.
  struct Stretch {
    double rate;
    std::int64_t count;
    bool observe_last;
    const StressFeedback* feedback;  // null: one rate for the whole stretch
    double bound;  // displacement_bound() at the start
    LeesEdwardsBox box;
    double strain;
  };
  std::int64_t run_stretch(double shear_rate, std::int64_t count, bool observe_last, const StressFeedback* feedback);
  // The rows of thread t in a stretch of SLLOD steps (kTeam: inside sllod_steps' region).
  template <bool kTeam>
  void stretch_rows(int t, const Stretch& run, class TeamBarrier* barrier, class TeamFlags* loops_done);
  // Steps 0 .. m - 1 of a sweep of a one-thread stretch and the first pass of step m, over the
  // bands (sim/core/band_sweep.hpp): boxes[s] is step s's (boxes[m] the one the pass of step m
  // drifts in), req the request of every loop. loops[s] are the sums of step s's loop, drifts[s]
  // those of step s's pass (s >= 1).
  struct SweepSums {
    std::vector<ContactSums> loops;
    std::vector<DriftSums> drifts;
  };
  void band_sweep(const std::vector<LeesEdwardsBox>& boxes, double rate, const ForceRequest& req, SweepSums& out);
  std::vector<std::vector<SweepTask>> sweep_orders_;  // by steps per sweep
  std::uint64_t sweep_layout_ = 0;
  std::size_t sweep_bands_ = 0;
  std::vector<DriftSums> band_drift_;  // per-band sums of the sweep's passes
  SweepSums sweep_sums_;
  std::vector<LeesEdwardsBox> sweep_boxes_;
  std::vector<double> sweep_strains_;
  std::int64_t sweeps_ = 0, swept_steps_ = 0;
  Particles p_;
  LeesEdwardsBox box_;
  SimulationParams params_;
  NeighborList list_;
  PairForces forces_;
  ContactSums sums_;
  std::vector<DriftSums> drift_parts_;  // per-thread sums of the kick-drift, of even and odd steps
  std::vector<double> exact_parts_;     // per-thread max|D|^2, on the steps that measure it
  // Upper bound of max|D| since the last build, valid for the sllod_step that starts at step
  // bound_step_ with the list of build bound_builds_; next_bound_ is thread 0's new one.
  double displacement_bound_ = 0.0, next_bound_ = 0.0;
  double next_rate_ = 0.0, last_rate_ = 0.0;  // thread 0's: the rate after the stretch, and of its last step
  std::int64_t steps_done_ = 0;               // thread 0's: the steps of the stretch
  std::int64_t bound_step_ = -1, bound_builds_ = -1;
  std::int64_t displacement_measurements_ = 0;
};

}  // namespace granular
