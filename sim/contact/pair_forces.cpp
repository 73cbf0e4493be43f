#include "sim/contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "sim/contact/contact_block.hpp"

namespace granular {
namespace {

// Sums of one row block, kept in registers by the loop (members of a struct passed by
// reference would be reloaded after every store through the force pointers, which may alias).
struct LocalSums {
  double virial_xy = 0, virial_xx = 0, virial_yy = 0, virial_yx = 0, elastic = 0, dissipated = 0;
  std::int64_t contacts = 0;
};

// Where the forces of the rows [begin, end) go. The rows [lo, hi) of that range receive forces
// only from this thread's rows (no row before begin lists them): those are added to the arrays
// at once, in the serial order. Any other force is held back (HeldForce): reactions on later
// threads' rows, and every force on the other rows of this range, which must follow the
// reactions that earlier threads hold for them.
struct Sink {
  double* fx;
  double* fy;
  double* tq;
  std::size_t begin, end, lo, hi;
  std::vector<HeldForce>* held;
  ContactSums* block_sums;  // indexed by row block
};

// Out of line and cold: the loop's registers stay with the common path.
[[gnu::noinline, gnu::cold]] void hold(std::vector<HeldForce>* held, std::size_t j, double fx, double fy, double tq) {
  held->push_back({static_cast<std::int32_t>(j), fx, fy, tq});
}

// The loop over owners [begin, end). The contact law is evaluated a block of slots at a time
// by contact_block (vectorised, no branch); this loop then adds the slots' forces, in slot
// order, to the owner's sums and to the partners' arrays: the same additions in the same
// order as a loop that evaluates each slot in turn and skips non-contacts (their forces are
// zero, and subtracting +0 changes nothing: held reactions of non-contacts are dropped).
template <bool kObserve, bool kEnergy>
void pair_loop(const Particles& p, NeighborList& list, const LeesEdwardsBox& box, const ContactParams& law,
               const ForceRequest& req, Sink sink, std::vector<std::int32_t>* pairs) {
  const std::size_t begin = sink.begin, end = sink.end;
  const std::int32_t* __restrict start = list.start().data();
  const std::int32_t* __restrict partner = list.partner().data();
  const std::size_t lo = sink.lo, direct_span = sink.hi - sink.lo;  // direct: i - lo < direct_span
  double* ut_slot = list.tangential_displacement().data();  // also read by contact_block: no restrict
  double* __restrict fx = sink.fx;
  double* __restrict fy = sink.fy;
  double* __restrict tq = sink.tq;
  const SlotInputs in{list.owner().data(), partner, p.x.data(), p.y.data(), p.ux.data(), p.uy.data(),
                      p.omega.data(), p.radius.data(), list.tangential_displacement().data(), box,
                      law.kn, law.kt, law.eta_n, law.eta_t, law.mu, req.shear_rate, req.dt,
                      law.normal_force == NormalForce::clipped, req.update_history};
  SlotBlock blk;
  const auto k_last = static_cast<std::size_t>(start[end]);
  std::size_t kb = static_cast<std::size_t>(start[begin]), kb_end = kb;
  for (std::size_t r = begin; r < end; r += kRowBlock) {
    const std::size_t r_end = std::min(end, r + kRowBlock);
    LocalSums s;
    for (std::size_t i = r; i < r_end; ++i) {
      double fxi = 0, fyi = 0, tqi = 0;
      const auto k_end = static_cast<std::size_t>(start[i + 1]);
      for (auto k = static_cast<std::size_t>(start[i]); k < k_end; ++k) {
        if (k == kb_end) {
          kb = k;
          kb_end = std::min(k_last, k + kSlotBlock);
          contact_block(kb, kb_end - kb, in, &blk.v[0][0]);
        }
        const std::size_t m = k - kb;
        const auto j = static_cast<std::size_t>(partner[k]);
        ut_slot[k] = blk.v[kUtNext][m];  // (an in-place update keeps the block loop scalar)
        const double Fx = blk.v[kFx][m], Fy = blk.v[kFy][m];
        if constexpr (kEnergy) {
          s.dissipated += blk.v[kDissipated][m];
          s.virial_xy += blk.v[kVxy][m];
        }
        fxi += Fx;
        fyi += Fy;
        tqi -= blk.v[kTi][m];
        if (j - lo < direct_span) [[likely]] {  // unsigned: j < lo wraps around
          fx[j] -= Fx;
          fy[j] -= Fy;
          tq[j] -= blk.v[kTj][m];
        } else if (blk.v[kContact][m] != 0.0) {
          hold(sink.held, j, Fx, Fy, blk.v[kTj][m]);
        }
        if constexpr (kObserve) {
          if (blk.v[kContact][m] != 0.0) {
            s.virial_yx += blk.v[kVyx][m];
            s.virial_xx += blk.v[kVxx][m];
            s.virial_yy += blk.v[kVyy][m];
            s.elastic += blk.v[kElastic][m];
            ++s.contacts;
            pairs->push_back(static_cast<std::int32_t>(i));
            pairs->push_back(static_cast<std::int32_t>(j));
          }
        }
      }
      if (i - lo < direct_span) [[likely]] {
        fx[i] += fxi;
        fy[i] += fyi;
        tq[i] += tqi;
      } else {  // after the reactions held for row i: the serial order
        hold(sink.held, i, -fxi, -fyi, -tqi);
      }
    }
    ContactSums& out = sink.block_sums[r / kRowBlock];
    out.virial_xy = s.virial_xy;
    out.virial_xx = s.virial_xx;
    out.virial_yy = s.virial_yy;
    out.virial_yx = s.virial_yx;
    out.elastic_energy = s.elastic;
    out.dissipated = s.dissipated;
    out.contacts = s.contacts;
  }
}

void dispatch(const Particles& p, NeighborList& list, const LeesEdwardsBox& box, const ContactParams& law,
              const ForceRequest& req, Sink sink, std::vector<std::int32_t>* pairs) {
  if (req.observe)
    pair_loop<true, true>(p, list, box, law, req, sink, pairs);
  else if (req.energy)
    pair_loop<false, true>(p, list, box, law, req, sink, pairs);
  else
    pair_loop<false, false>(p, list, box, law, req, sink, pairs);
}

}  // namespace

void PairForces::plan(const NeighborList& list, std::size_t n, int threads, const std::vector<double>* pair_share) {
  threads = std::max(1, threads);
  const auto nt = static_cast<std::size_t>(threads);
  if (thread_held_.size() != nt) {
    thread_pairs_.assign(nt, {});
    thread_held_.assign(nt, {});
    direct_.assign(nt, {});
  }
  block_sums_.resize(row_blocks(n));
  bounds_.assign(nt + 1, n);
  bounds_[0] = 0;
  const auto& start = list.start();
  const bool listed = start.size() == n + 1;
  double cumulative = 0.0;
  for (std::size_t k = 1; k < nt; ++k) {
    cumulative += pair_share ? (*pair_share)[k - 1] : 1.0 / threads;
    // Rows balanced by pair count (the block kernel's cost is per slot), or equal rows
    // without a list (yet); rounded to the nearest block boundary, in order.
    std::size_t row = n;
    if (listed) {
      const auto target = static_cast<std::int32_t>(cumulative * double(list.pair_count()));
      row = static_cast<std::size_t>(std::lower_bound(start.begin(), start.end() - 1, target) - start.begin());
    } else {
      row = static_cast<std::size_t>(cumulative * double(n));
    }
    row = (row + kRowBlock / 2) / kRowBlock * kRowBlock;
    bounds_[k] = std::clamp(row, bounds_[k - 1], n);
  }
}

// Partners are later in memory order (half list), so reactions reach only rows after the
// owner. The rows are sorted by cell, so the held forces are those of the contacts across the
// few cell rows at the ends of each range (and across the periodic boundary in y): no
// per-thread copy of all N forces.
void PairForces::compute_rows(int thread, Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                              const ContactParams& law, const ForceRequest& req) {
  const auto t = static_cast<std::size_t>(thread);
  const std::size_t b = bounds_[t], e = bounds_[t + 1];
  std::fill(p.fx.begin() + static_cast<std::ptrdiff_t>(b), p.fx.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  std::fill(p.fy.begin() + static_cast<std::ptrdiff_t>(b), p.fy.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  std::fill(p.torque.begin() + static_cast<std::ptrdiff_t>(b), p.torque.begin() + static_cast<std::ptrdiff_t>(e), 0.0);
  auto& pr = thread_pairs_[t];
  pr.clear();
  auto& held = thread_held_[t];
  held.clear();
  if (b == e) return;
  DirectRows& d = direct_[t];
  if (d.version != list.version() || d.begin != b || d.end != e) {  // a new list or a new split
    const std::int32_t* first_owner = list.first_owner().data();
    d = {list.version(), b, e, b, b};
    std::size_t run = b;  // the start of the current run of rows that no earlier thread reaches
    for (std::size_t j = b; j <= e; ++j) {
      if (j < e && static_cast<std::size_t>(first_owner[j]) >= b) continue;
      if (j - run > d.hi - d.lo) d.lo = run, d.hi = j;
      run = j + 1;
    }
  }
  dispatch(p, list, box, law, req,
           Sink{p.fx.data(), p.fy.data(), p.torque.data(), b, e, d.lo, d.hi, &held, block_sums_.data()}, &pr);
}

// The serial order of the forces on a row j: the reactions of the rows before j, in row
// order, then j's own sum. Threads before t hold the reactions of the rows before t's range,
// in row order; t itself holds, in row order, every force on its rows that those reach.
void PairForces::merge_rows(int thread, Particles& p) {
  const auto t = static_cast<std::size_t>(thread);
  const std::size_t b = bounds_[t], e = bounds_[t + 1];
  for (std::size_t u = 0; u <= t; ++u)
    for (const HeldForce& f : thread_held_[u]) {
      const auto j = static_cast<std::size_t>(f.j);
      if (j < b || j >= e) continue;
      p.fx[j] -= f.fx;
      p.fy[j] -= f.fy;
      p.torque[j] -= f.tq;
    }
}

ContactSums PairForces::finish(const ForceRequest& req, std::size_t n) {
  ContactSums total;
  for (std::size_t k = 0; k < row_blocks(n); ++k) {  // in block order: the same for any split
    const ContactSums& s = block_sums_[k];
    total.virial_xy += s.virial_xy;
    total.virial_yx += s.virial_yx;
    total.virial_xx += s.virial_xx;
    total.virial_yy += s.virial_yy;
    total.elastic_energy += s.elastic_energy;
    total.dissipated += s.dissipated;
    total.contacts += s.contacts;
  }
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
  std::size_t bytes = bounds_.capacity() * sizeof(std::size_t) + block_sums_.capacity() * sizeof(ContactSums) +
                      (contact_count_.capacity() + contact_pairs_.capacity()) * sizeof(std::int32_t);
  for (const auto& v : thread_pairs_) bytes += v.capacity() * sizeof(std::int32_t);
  for (const auto& v : thread_held_) bytes += v.capacity() * sizeof(HeldForce);
  return bytes;
}

}  // namespace granular
