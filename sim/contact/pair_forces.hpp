// The pair loop: the contact law of contact_law.hpp over the Verlet list, written once.
// Forces use lab-frame relative velocities: for the minimum-image separation dy, the lab
// velocity difference is (u_i - u_j) + shear_rate * dy e_x (docs/MODEL.md section 3).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/contact/contact_law.hpp"
#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"
#include "sim/neighbor/neighbor_list.hpp"

namespace granular {

// Sums over contacts that the observables need (paper Eqs. 1-2 are -virial_xy/V and
// (virial_xx + virial_yy)/(2V)).
struct ContactSums {
  double virial_xy = 0, virial_xx = 0, virial_yy = 0, virial_yx = 0;  // sum r_a f_b
  double elastic_energy = 0;     // sum k_n delta^2 / 2 + k_t u_t^2 / 2
  double tangential_energy = 0;  // its tangential part, sum k_t u_t^2 / 2
  double dissipated = 0;  // energy removed in this step by dashpots, sliding, and discarded springs (>= 0)
  std::int64_t contacts = 0;
  double max_force2 = 0;  // largest |F|^2 of one contact (for Simulation's sweeps)
};

// The reaction on a partner owned by another thread, added by that thread after the loop.
struct ForeignForce {
  std::int32_t j;
  double fx, fy, tq;
};

struct ForceRequest {
  double shear_rate = 0;   // enters the relative velocity across the sheared images
  double dt = 0;           // for the tangential displacement update
  bool update_history = true;
  bool observe = false;    // fill ContactSums and per-particle contact counts
  bool energy = false;     // fill virial_yx and dissipated (energy balance)
  bool stress = false;     // with energy: also virial_xy (stress control); observe fills every sum
};

// The tangential springs' share of an affine strain step x_i += d_gamma y_i (QS, docs/MODEL.md
// section 4.2), at the strained positions: each contact point moves by d_gamma (y_i - y_j) e_x
// relative to its partner, so u_t is offered du = d_gamma dy (e_x . t) = -d_gamma dy n_y
// (dy the minimum-image y_i - y_j) and takes it under the stick rule of a step of SL: if
// k_t |u_t + du| < mu k_n delta (the static forces; the step has no velocity), or if du unloads
// the spring (u_t du < 0); otherwise it slides and u_t stays. Returns the contacts that slid.
std::size_t load_affine_strain(NeighborList& list, const Particles& p, const LeesEdwardsBox& box,
                               const ContactParams& law, double d_gamma);

class PairForces {
 public:
  // Clears and recomputes p.fx, p.fy, p.torque; updates u_t in the list's slots.
  ContactSums compute(Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                      const ContactParams& law, const ForceRequest& req, int threads);

  // The same computation in parts, for a caller that already runs a team of `threads`
  // (Simulation::sllod_steps keeps one parallel region per stretch of steps): plan() outside or in a
  // single, then compute_rows(t) on every thread; merge_rows(t) once the threads before t
  // have finished theirs (a barrier, or Simulation's per-thread flags), and finish() after
  // the region. Thread t owns the rows [owner_bounds()[t], owner_bounds()[t + 1]),
  // balanced by pair count; the integrator's passes use the same rows, so a thread's
  // particles stay in its core's cache from one pass to the next.
  void plan(const NeighborList& list, std::size_t n, int threads);
  const std::vector<std::size_t>& owner_bounds() const { return bounds_; }
  void compute_rows(int t, Particles& p, NeighborList& list, const LeesEdwardsBox& box, const ContactParams& law,
                    const ForceRequest& req);
  void merge_rows(int t, Particles& p);
  // The rows of thread t that the loops of threads before it read (their partners) or add
  // reactions to: sorted, disjoint ranges. Thread t may move its other rows as soon as its own
  // loop is done; these only once the threads before it are done too, and after merge_rows(t).
  using RowRanges = std::vector<std::pair<std::size_t, std::size_t>>;
  const RowRanges& shared_rows(int t) const { return shared_[static_cast<std::size_t>(t)]; }
  ContactSums finish(const ForceRequest& req, std::size_t n);
  // The sums of the last call in thread order (what finish returns), without its per-particle
  // contact counts: safe on one thread after the barrier that ends compute_rows.
  ContactSums total() const;
  // Per-particle number of contacts (delta >= 0) and the contact pairs of the last observed call.
  const std::vector<std::int32_t>& contact_count() const { return contact_count_; }
  const std::vector<std::int32_t>& contact_pairs() const { return contact_pairs_; }
  // Reactions of the last threaded call that crossed to another thread's rows (0 for one thread).
  std::size_t foreign_reactions() const {
    std::size_t c = 0;
    for (const auto& v : thread_foreign_) c += v.size();
    return c;
  }
  // Bytes held by the scratch buffers (capacity), for the memory report of the benchmark.
  std::size_t memory_bytes() const;

  // One thread (plan(list, n, 1)) runs the loop band by band (NeighborList::bands) in band
  // order. The reactions of band b - 1 on band b for b = 1 .. halo_bands() (at most
  // kHaloBands), and those of band 0 on the last band (its partners across the periodic
  // boundary), go to halos, which are added to those bands' rows after their own sums
  // (F = own + halo); each band keeps its own sums, added in band order at the end. Every
  // band's forces and sums are then the same whatever the order of the bands' loops, given
  // that the loop of a band above halo_bands() comes after the loop of the band below (its
  // reactions come first). Simulation's sweeps use this to run the loops of up to
  // kMaxSweepSteps steps in one pass over the bands, with the bits of single steps (a sweep's
  // step s runs the loops of bands 0 .. s - 1 last, after those of band s on). With fewer
  // than 4 bands (or a list whose partners are not local) there are no halos.
  static constexpr std::size_t kHaloBands = 3;
  static constexpr std::size_t kMaxSweepSteps = kHaloBands + 1;
  std::size_t halo_bands() const { return halo_bands_; }
  bool banded() const { return banded_; }
  std::size_t band_count() const { return band_.size() - 1; }
  std::size_t band_begin(std::size_t b) const { return band_[b]; }
  std::size_t band_end(std::size_t b) const { return band_[b + 1]; }
  // Zero the force rows of band b and its halo (bands 1 .. halo_bands() and the last).
  void clear_band(std::size_t b, Particles& p);
  // The loop over the owners of band b (forces added; its sums kept for close_bands(set):
  // a sweep keeps the sums of its step s in set s < kMaxSweepSteps).
  void band_loop(std::size_t b, Particles& p, NeighborList& list, const LeesEdwardsBox& box, const ContactParams& law,
                 const ForceRequest& req, int set = 0);
  // Adds the halo of band b (bands 1 .. halo_bands() and the last) into its force rows: once
  // b's forces are complete (the loops of bands b - 1, b and, for the last, 0 are done).
  void fold_band(std::size_t b, Particles& p);
  // The bands' sums in band order, as the step's total (total(), finish()).
  ContactSums close_bands(int set = 0);
  // The most neighbour-list partners of one particle (counted both ways), for the bound on
  // its force.
  std::size_t max_neighbours() const { return max_neighbours_; }

 private:
  std::vector<std::size_t> bounds_;                     // owner ranges of the threads
  std::vector<RowRanges> shared_;                       // shared_rows of each thread
  std::uint64_t shared_layout_ = 0;                     // the list layout shared_ was found for
  std::vector<std::uint8_t> read_by_earlier_;           // scratch of find_shared_rows
  std::vector<std::vector<ForeignForce>> thread_foreign_;  // reactions on other threads' rows
  void find_shared_rows(const NeighborList& list, std::size_t n, int threads);
  // One thread: bands, halos (fx, fy, torque of the rows of bands 1 .. halo_bands_ and of the
  // last band) and each band's sums.
  void plan_bands(const NeighborList& list, std::size_t n);
  std::vector<std::size_t> band_{0, 0};
  bool banded_ = false;
  std::uint64_t band_layout_ = 0;
  std::size_t band_n_ = 0;
  std::vector<std::vector<double>> halo_low_;  // of bands 1 .. kHaloBands
  std::vector<double> halo_top_;
  std::size_t halo_bands_ = 0;
  std::vector<ContactSums> band_sums_;
  std::size_t max_neighbours_ = 0;
  std::vector<std::int32_t> neighbour_count_;  // scratch of plan_bands
  std::vector<ContactSums> thread_sums_;
  std::vector<std::vector<std::int32_t>> thread_pairs_;
  std::vector<std::int32_t> contact_count_, contact_pairs_;
};

}  // namespace granular
