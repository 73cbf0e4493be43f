#include "sim/contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "sim/contact/contact_block.hpp"

namespace granular {
namespace {

// Sums of one thread, kept in registers by the loop (members of a struct passed by
// reference would be reloaded after every store through the force pointers, which may alias).
struct LocalSums {
  double virial_xy = 0, virial_xx = 0, virial_yy = 0, virial_yx = 0, elastic = 0, elastic_t = 0, dissipated = 0;
  std::int64_t contacts = 0;
  double max_force2 = 0;
};

// Where a force on partner j goes: the arrays (fx, fy, tq) for j < direct_end, else a
// record in `foreign` (a partner owned by another thread, added after a barrier), or with no
// `foreign`, a halo (the low bands of one thread, PairForces::band_loop): `next` for the rows
// from next_begin (the next band), `top` for those from top_begin (the last band, band 0's
// partners across the boundary); a halo of r rows holds fx, fy and torque, r values each.
struct Sink {
  double* fx;
  double* fy;
  double* tq;
  std::size_t direct_end;
  std::vector<ForeignForce>* foreign;
  double* next = nullptr;
  std::size_t next_begin = 0, next_rows = 0;
  double* top = nullptr;
  std::size_t top_begin = 0, top_rows = 0;
};

// The loop over owners [begin, end). The contact law is evaluated a block of slots at a time
// by contact_block (vectorised, no branch); this loop then adds the slots' forces, in slot
// order, to the owner's sums and to the partners' arrays: the same additions in the same
// order as a loop that evaluates each slot in turn and skips non-contacts (their forces are
// zero, and subtracting +0 changes nothing).
template <int kRows>
void pair_loop(std::size_t begin, std::size_t end, const Particles& p, NeighborList& list,
               const LeesEdwardsBox& box, const ContactParams& law, const ForceRequest& req, Sink sink,
               ContactSums& out, std::vector<std::int32_t>* pairs) {
  const std::int32_t* __restrict start = list.start().data();
  const std::int32_t* __restrict partner = list.partner().data();
  double* ut_slot = list.tangential_displacement().data();  // also read by contact_block: no restrict
  double* __restrict fx = sink.fx;
  double* __restrict fy = sink.fy;
  double* __restrict tq = sink.tq;
  const std::size_t direct_end = sink.direct_end;
  const SlotInputs in{list.owner().data(), partner, p.x.data(), p.y.data(), p.ux.data(), p.uy.data(),
                      p.omega.data(), p.radius.data(), list.tangential_displacement().data(), box,
                      law.kn, law.kt, law.eta_n, law.eta_t, law.mu, req.shear_rate, req.dt,
                      law.normal_force == NormalForce::clipped, req.update_history, kRows};
  constexpr bool kObserve = kRows == kRowsAll, kEnergy = kRows >= kRowsWork;
  SlotBlock blk;
  const auto k_last = static_cast<std::size_t>(start[end]);
  std::size_t kb = static_cast<std::size_t>(start[begin]), kb_end = kb;
  LocalSums s;
  for (std::size_t i = begin; i < end; ++i) {
    double fxi = 0, fyi = 0, tqi = 0;
    const auto k_end = static_cast<std::size_t>(start[i + 1]);
    for (auto k = static_cast<std::size_t>(start[i]); k < k_end; ++k) {
      if (k == kb_end) {
        kb = k;
        kb_end = std::min(k_last, k + kSlotBlock);
        s.max_force2 = std::max(s.max_force2, contact_block(kb, kb_end - kb, in, &blk.v[0][0]));
        // The block's new u_t in one vector copy (a store per slot in the loop below would not be).
        std::copy(blk.v[kUtNext], blk.v[kUtNext] + (kb_end - kb), ut_slot + kb);
      }
      const std::size_t m = k - kb;
      const auto j = static_cast<std::size_t>(partner[k]);
      const double Fx = blk.v[kFx][m], Fy = blk.v[kFy][m];
      if constexpr (kEnergy) {
        s.dissipated += blk.v[kDissipated][m];
        s.virial_yx += blk.v[kVyx][m];
      }
      if constexpr (kRows >= kRowsStress) s.virial_xy += blk.v[kVxy][m];
      fxi += Fx;
      fyi += Fy;
      tqi -= blk.v[kTi][m];
      if (j < direct_end) [[likely]] {
        fx[j] -= Fx;
        fy[j] -= Fy;
        tq[j] -= blk.v[kTj][m];
      } else if (sink.foreign) {
        if (blk.v[kContact][m] != 0.0) sink.foreign->push_back({static_cast<std::int32_t>(j), Fx, Fy, blk.v[kTj][m]});
      } else {
        const bool top = j >= sink.top_begin;
        const std::size_t rows = top ? sink.top_rows : sink.next_rows;
        double* h = top ? sink.top + (j - sink.top_begin) : sink.next + (j - sink.next_begin);
        h[0] -= Fx;
        h[rows] -= Fy;
        h[2 * rows] -= blk.v[kTj][m];
      }
      if constexpr (kObserve) {
        if (blk.v[kContact][m] != 0.0) {
          s.virial_xx += blk.v[kVxx][m];
          s.virial_yy += blk.v[kVyy][m];
          s.elastic += blk.v[kElastic][m];
          s.elastic_t += blk.v[kElasticT][m];
          ++s.contacts;
          pairs->push_back(static_cast<std::int32_t>(i));
          pairs->push_back(static_cast<std::int32_t>(j));
        }
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    tq[i] += tqi;
  }
  out.virial_xy = s.virial_xy;
  out.virial_xx = s.virial_xx;
  out.virial_yy = s.virial_yy;
  out.virial_yx = s.virial_yx;
  out.elastic_energy = s.elastic + s.elastic_t;
  out.tangential_energy = s.elastic_t;
  out.dissipated = s.dissipated;
  out.contacts = s.contacts;
  out.max_force2 = s.max_force2;
}

// Adds the sums of a part (a band, a thread) to those of the parts before it.
void add_sums(ContactSums& total, const ContactSums& s) {
  total.virial_xy += s.virial_xy;
  total.virial_yx += s.virial_yx;
  total.virial_xx += s.virial_xx;
  total.virial_yy += s.virial_yy;
  total.elastic_energy += s.elastic_energy;
  total.tangential_energy += s.tangential_energy;
  total.dissipated += s.dissipated;
  total.contacts += s.contacts;
  total.max_force2 = std::max(total.max_force2, s.max_force2);
}

void dispatch(std::size_t begin, std::size_t end, const Particles& p, NeighborList& list, const LeesEdwardsBox& box,
              const ContactParams& law, const ForceRequest& req, Sink sink, ContactSums& sums,
              std::vector<std::int32_t>* pairs) {
  if (req.observe)
    pair_loop<kRowsAll>(begin, end, p, list, box, law, req, sink, sums, pairs);
  else if (req.energy && req.stress)
    pair_loop<kRowsStress>(begin, end, p, list, box, law, req, sink, sums, pairs);
  else if (req.energy)
    pair_loop<kRowsWork>(begin, end, p, list, box, law, req, sink, sums, pairs);
  else
    pair_loop<kRowsForces>(begin, end, p, list, box, law, req, sink, sums, pairs);
}

}  // namespace

std::size_t load_affine_strain(NeighborList& list, const Particles& p, const LeesEdwardsBox& box,
                               const ContactParams& law, double d_gamma) {
  const auto& start = list.start();
  const auto& partner = list.partner();
  auto& ut = list.tangential_displacement();
  std::size_t slid = 0;
  for (std::size_t i = 0; i + 1 < start.size(); ++i)
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(partner[k]);
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      box.minimum_image(dx, dy);
      const double sigma = p.radius[i] + p.radius[j], r2 = dx * dx + dy * dy;
      if (!(r2 < sigma * sigma)) continue;
      const double r = std::sqrt(r2), delta = sigma - r;
      const double du = -d_gamma * dy * (dy / r);  // e_x . t = -n_y
      const double moved = ut[k] + du;
      const bool sticks = law.kt * std::fabs(moved) < law.mu * std::fabs(law.kn * delta);
      if (sticks || ut[k] * du < 0.0)
        ut[k] = moved;
      else
        ++slid;
    }
  return slid;
}

void PairForces::plan(const NeighborList& list, std::size_t n, int threads) {
  threads = std::max(1, threads);
  if (static_cast<int>(thread_sums_.size()) != threads) {
    thread_sums_.assign(static_cast<std::size_t>(threads), {});
    thread_pairs_.assign(static_cast<std::size_t>(threads), {});
    thread_foreign_.assign(static_cast<std::size_t>(threads), {});
  }
  // Owner ranges balanced by pair count (the block kernel's cost is per slot).
  const auto& start = list.start();
  bounds_.assign(static_cast<std::size_t>(threads) + 1, n);
  bounds_[0] = 0;
  if (threads == 1) plan_bands(list, n);
  if (start.size() != n + 1) {  // no list (yet): equal rows
    for (int k = 1; k < threads; ++k) bounds_[static_cast<std::size_t>(k)] = n * static_cast<std::size_t>(k) / static_cast<std::size_t>(threads);
    shared_.assign(static_cast<std::size_t>(threads), {});
    shared_layout_ = 0;
    return;
  }
  const double pairs_per_thread = double(list.pair_count()) / threads;
  for (int k = 1; k < threads; ++k) {
    const auto target = static_cast<std::int32_t>(pairs_per_thread * k);
    bounds_[static_cast<std::size_t>(k)] =
        static_cast<std::size_t>(std::lower_bound(start.begin(), start.end() - 1, target) - start.begin());
  }
  find_shared_rows(list, n, threads);
}

void PairForces::plan_bands(const NeighborList& list, std::size_t n) {
  if (band_layout_ != 0 && band_layout_ == list.layout_version() && band_n_ == n) return;
  band_layout_ = list.layout_version();
  band_n_ = n;
  const auto& start = list.start();
  const auto& partner = list.partner();
  const bool built = start.size() == n + 1;
  const auto& bands = list.bands();
  if (built && bands.size() >= 2 && bands.front() == 0 && bands.back() == n)
    band_ = bands;
  else
    band_ = {0, n};
  const std::size_t nb = band_count(), last = nb - 1;
  banded_ = nb >= 4;
  // Every band's partners in it or the next band, band 0's also in the last one (the rows are
  // sorted by cell row); the most partners of a particle, counted both ways.
  std::vector<std::int32_t>& count = neighbour_count_;
  count.assign(n, 0);
  for (std::size_t b = 0; b < nb && built; ++b) {
    const std::size_t hi = band_[std::min(b + 2, nb)];
    for (std::size_t i = band_[b]; i < band_[b + 1]; ++i)
      for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
        const auto j = static_cast<std::size_t>(partner[k]);
        if (!(j >= band_[b] && j < hi) && !(b == 0 && j >= band_[last])) banded_ = false;
        ++count[i];
        ++count[j];
      }
  }
  max_neighbours_ = 0;
  for (auto c : count) max_neighbours_ = std::max(max_neighbours_, static_cast<std::size_t>(c));
  if (!banded_) band_ = {0, n};
  halo_bands_ = banded_ ? std::min(kHaloBands, band_count() - 2) : 0;
  halo_low_.resize(kHaloBands);
  for (std::size_t b = 1; b <= kHaloBands; ++b) halo_low_[b - 1].assign(b <= halo_bands_ ? 3 * (band_[b + 1] - band_[b]) : 0, 0.0);
  halo_top_.assign(banded_ ? 3 * (n - band_[band_count() - 1]) : 0, 0.0);
  band_sums_.assign(kMaxSweepSteps * band_count(), {});
}

void PairForces::clear_band(std::size_t b, Particles& p) {
  const auto lo = static_cast<std::ptrdiff_t>(band_[b]), hi = static_cast<std::ptrdiff_t>(band_[b + 1]);
  std::fill(p.fx.begin() + lo, p.fx.begin() + hi, 0.0);
  std::fill(p.fy.begin() + lo, p.fy.begin() + hi, 0.0);
  std::fill(p.torque.begin() + lo, p.torque.begin() + hi, 0.0);
  if (!banded_) return;
  if (b >= 1 && b <= halo_bands_) std::fill(halo_low_[b - 1].begin(), halo_low_[b - 1].end(), 0.0);
  if (b == band_count() - 1) std::fill(halo_top_.begin(), halo_top_.end(), 0.0);
}

void PairForces::band_loop(std::size_t b, Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                           const ContactParams& law, const ForceRequest& req, int set) {
  Sink sink{p.fx.data(), p.fy.data(), p.torque.data(), p.size(), nullptr};
  if (b < halo_bands_) {  // the reactions on band b + 1 go to its halo (band 0's on the last band too)
    sink.direct_end = band_[b + 1];
    sink.next = halo_low_[b].data();
    sink.next_begin = band_[b + 1];
    sink.next_rows = band_[b + 2] - band_[b + 1];
    sink.top = halo_top_.data();
    sink.top_begin = b == 0 ? band_[band_count() - 1] : p.size();
    sink.top_rows = p.size() - band_[band_count() - 1];
  }
  dispatch(band_[b], band_[b + 1], p, list, box, law, req, sink, band_sums_[static_cast<std::size_t>(set) * band_count() + b],
           &thread_pairs_[0]);
}

void PairForces::fold_band(std::size_t b, Particles& p) {
  if (!banded_ || ((b < 1 || b > halo_bands_) && b != band_count() - 1)) return;
  const std::vector<double>& h = b == band_count() - 1 ? halo_top_ : halo_low_[b - 1];
  const std::size_t begin = band_[b], rows = band_[b + 1] - begin;
  for (std::size_t r = 0; r < rows; ++r) {
    p.fx[begin + r] += h[r];
    p.fy[begin + r] += h[rows + r];
    p.torque[begin + r] += h[2 * rows + r];
  }
}

ContactSums PairForces::close_bands(int set) {
  ContactSums total;
  const std::size_t nb = band_count(), first = static_cast<std::size_t>(set) * nb;
  for (std::size_t b = first; b < first + nb; ++b) {
    add_sums(total, band_sums_[b]);
  }
  thread_sums_[0] = total;
  return total;
}

// The partners beyond each thread's rows, marked, then gathered into ranges per thread. Rows
// are sorted by cell, so these are the first cell row or so of each thread, and for the last
// thread also the top cell row (partners of the bottom one across the periodic boundary);
// gaps of fewer than kGap rows are closed (a shared range may hold rows nobody else reads:
// they only wait a little longer). Found once per list layout and split.
void PairForces::find_shared_rows(const NeighborList& list, std::size_t n, int threads) {
  if (shared_layout_ == list.layout_version() && shared_.size() == static_cast<std::size_t>(threads)) return;
  constexpr std::size_t kGap = 64;
  shared_.assign(static_cast<std::size_t>(threads), {});
  shared_layout_ = list.layout_version();
  if (threads == 1) return;
  const auto& start = list.start();
  const auto& partner = list.partner();
  read_by_earlier_.assign(n, 0);
  for (int t = 0; t < threads; ++t) {
    const std::size_t b = bounds_[static_cast<std::size_t>(t)], e = bounds_[static_cast<std::size_t>(t) + 1];
    for (auto k = static_cast<std::size_t>(start[b]); k < static_cast<std::size_t>(start[e]); ++k) {
      const auto j = static_cast<std::size_t>(partner[k]);
      if (j >= e) read_by_earlier_[j] = 1;
    }
  }
  for (int t = 1; t < threads; ++t) {
    const std::size_t b = bounds_[static_cast<std::size_t>(t)], e = bounds_[static_cast<std::size_t>(t) + 1];
    RowRanges& ranges = shared_[static_cast<std::size_t>(t)];
    for (std::size_t i = b; i < e; ++i) {
      if (!read_by_earlier_[i]) continue;
      if (!ranges.empty() && i - ranges.back().second < kGap)
        ranges.back().second = i + 1;
      else
        ranges.emplace_back(i, i + 1);
    }
  }
}

// Partners are later in memory order (half list), so only partners beyond the range belong
// to another thread: a contact's reaction on such a partner is kept as a record and added by
// the partner's owner after the barrier, in thread order. The rows are sorted by cell, so
// these records are the contacts across the few cell rows at the ends of each range: no
// per-thread copy of all N forces, and the result is deterministic for a given thread count.
void PairForces::compute_rows(int thread, Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                              const ContactParams& law, const ForceRequest& req) {
  const auto t = static_cast<std::size_t>(thread);
  if (bounds_.size() == 2) {  // one thread: band by band
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
    for (auto& h : halo_low_) std::fill(h.begin(), h.end(), 0.0);
    std::fill(halo_top_.begin(), halo_top_.end(), 0.0);
    thread_pairs_[0].clear();
    for (std::size_t band = 0; band < band_count(); ++band) band_loop(band, p, list, box, law, req);
    for (std::size_t band = 1; band <= halo_bands_; ++band) fold_band(band, p);
    fold_band(band_count() - 1, p);
    close_bands();
    return;
  }
  const std::size_t b = bounds_[t], e = bounds_[t + 1];
  std::fill(p.fx.begin() + static_cast<std::ptrdiff_t>(b), p.fx.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  std::fill(p.fy.begin() + static_cast<std::ptrdiff_t>(b), p.fy.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  std::fill(p.torque.begin() + static_cast<std::ptrdiff_t>(b), p.torque.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  ContactSums& s = thread_sums_[t];
  s = {};
  auto& pr = thread_pairs_[t];
  pr.clear();
  auto& foreign = thread_foreign_[t];
  foreign.clear();
  dispatch(b, e, p, list, box, law, req, Sink{p.fx.data(), p.fy.data(), p.torque.data(), e, &foreign}, s, &pr);
}

void PairForces::merge_rows(int thread, Particles& p) {
  const auto t = static_cast<std::size_t>(thread);
  const std::size_t b = bounds_[t], e = bounds_[t + 1];
  // Only threads before t can hold reactions on rows of t (partners follow owners).
  for (std::size_t u = 0; u < t; ++u)
    for (const ForeignForce& f : thread_foreign_[u]) {
      const auto j = static_cast<std::size_t>(f.j);
      if (j < b || j >= e) continue;
      p.fx[j] -= f.fx;
      p.fy[j] -= f.fy;
      p.torque[j] -= f.tq;
    }
}

ContactSums PairForces::total() const {
  ContactSums total;
  for (const ContactSums& s : thread_sums_) add_sums(total, s);
  return total;
}

ContactSums PairForces::finish(const ForceRequest& req, std::size_t n) {
  const ContactSums total = this->total();
  if (req.observe) {
    contact_count_.assign(n, 0);
    contact_pairs_.clear();
    for (const auto& pr : thread_pairs_) contact_pairs_.insert(contact_pairs_.end(), pr.begin(), pr.end());
    for (auto v : contact_pairs_) ++contact_count_[static_cast<std::size_t>(v)];
  }
  return total;
}

ContactSums PairForces::compute(Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                                const ContactParams& law, const ForceRequest& req, int threads) {
  const std::size_t n = p.size();
  threads = std::max(1, threads);
  plan(list, n, threads);
  if (threads == 1) {  // no region at all: even an if(false) one costs microseconds a call
    compute_rows(0, p, list, box, law, req);
    return finish(req, n);
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    compute_rows(t, p, list, box, law, req);
#pragma omp barrier
    merge_rows(t, p);
  }
  return finish(req, n);
}

std::size_t PairForces::memory_bytes() const {
  std::size_t bytes = bounds_.capacity() * sizeof(std::size_t) + thread_sums_.capacity() * sizeof(ContactSums) +
                      (contact_count_.capacity() + contact_pairs_.capacity() + neighbour_count_.capacity()) * sizeof(std::int32_t) +
                      halo_top_.capacity() * sizeof(double) +
                      (band_.capacity()) * sizeof(std::size_t) + band_sums_.capacity() * sizeof(ContactSums);
  for (const auto& v : halo_low_) bytes += v.capacity() * sizeof(double);
  for (const auto& v : thread_pairs_) bytes += v.capacity() * sizeof(std::int32_t);
  for (const auto& v : thread_foreign_) bytes += v.capacity() * sizeof(ForeignForce);
  return bytes;
}

}  // namespace granular
