#include "sim/contact/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace granular {
namespace {

// The loop over owners [begin, end): forces go to (fx, fy, tq), which are the particle
// arrays for one thread or that thread's private buffer.
template <bool kObserve, bool kEnergy>
void pair_loop(std::size_t begin, std::size_t end, Particles& p, NeighborList& list,
               const LeesEdwardsBox& box, const ContactParams& law, const ForceRequest& req,
               double* fx, double* fy, double* tq, ContactSums& sums, std::vector<std::int32_t>* pairs) {
  const auto& start = list.start();
  const auto& partner = list.partner();
  double* ut_slot = list.tangential_displacement().data();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* ux = p.ux.data();
  const double* uy = p.uy.data();
  const double* om = p.omega.data();
  const double* rad = p.radius.data();
  for (std::size_t i = begin; i < end; ++i) {
    const double xi = x[i], yi = y[i], uxi = ux[i], uyi = uy[i], wi = om[i], ri = rad[i];
    double fxi = 0, fyi = 0, tqi = 0;
    for (auto k = static_cast<std::size_t>(start[i]); k < static_cast<std::size_t>(start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(partner[k]);
      double dx = xi - x[j], dy = yi - y[j];
      box.minimum_image(dx, dy);
      const double sigma = ri + rad[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= sigma * sigma) {
        if constexpr (kEnergy) sums.dissipated += 0.5 * law.kt * ut_slot[k] * ut_slot[k];
        ut_slot[k] = 0.0;  // contact ended: the history (and its spring energy) is discarded
        continue;
      }
      const double r = std::sqrt(r2);
      const double inv_r = 1.0 / r;
      const double nx = dx * inv_r, ny = dy * inv_r;
      const double tx = -ny, ty = nx;
      const double dvx = uxi - ux[j] + req.shear_rate * dy;
      const double dvy = uyi - uy[j];
      const double vn = dvx * nx + dvy * ny;
      const double vt = dvx * tx + dvy * ty - (ri * wi + rad[j] * om[j]);
      const double delta = sigma - r;
      const double ut = ut_slot[k];
      const ContactForce c = evaluate_contact(law, delta, vn, vt, ut, req.dt);
      if (req.update_history) ut_slot[k] = c.ut_next;
      if constexpr (kEnergy) {
        // Energy leaving the grains, -(F . v_contact) dt, minus what the springs store:
        // d(k_n delta^2/2) = -k_n delta v_n dt, d(k_t u_t^2/2) = k_t u_t du_t (MODEL.md section 2).
        const double du = req.update_history ? c.ut_next - ut : 0.0;
        sums.dissipated += -(c.fn * vn + c.ft * vt) * req.dt + law.kn * delta * vn * req.dt - law.kt * ut * du;
      }
      const double Fx = c.fn * nx + c.ft * tx;
      const double Fy = c.fn * ny + c.ft * ty;
      if constexpr (kEnergy) sums.virial_xy += dx * Fy;
      fxi += Fx;
      fyi += Fy;
      tqi -= ri * c.ft;
      fx[j] -= Fx;
      fy[j] -= Fy;
      tq[j] -= rad[j] * c.ft;
      if constexpr (kObserve) {
        sums.virial_yx += dy * Fx;
        sums.virial_xx += dx * Fx;
        sums.virial_yy += dy * Fy;
        sums.elastic_energy += 0.5 * law.kn * delta * delta + 0.5 * law.kt * ut_slot[k] * ut_slot[k];
        ++sums.contacts;
        pairs->push_back(static_cast<std::int32_t>(i));
        pairs->push_back(static_cast<std::int32_t>(j));
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    tq[i] += tqi;
  }
}

void dispatch(std::size_t begin, std::size_t end, Particles& p, NeighborList& list, const LeesEdwardsBox& box,
              const ContactParams& law, const ForceRequest& req, double* fx, double* fy, double* tq,
              ContactSums& sums, std::vector<std::int32_t>* pairs) {
  if (req.observe)
    pair_loop<true, true>(begin, end, p, list, box, law, req, fx, fy, tq, sums, pairs);
  else if (req.energy)
    pair_loop<false, true>(begin, end, p, list, box, law, req, fx, fy, tq, sums, pairs);
  else
    pair_loop<false, false>(begin, end, p, list, box, law, req, fx, fy, tq, sums, pairs);
}

}  // namespace

ContactSums PairForces::compute(Particles& p, NeighborList& list, const LeesEdwardsBox& box,
                                const ContactParams& law, const ForceRequest& req, int threads) {
  const std::size_t n = p.size();
  threads = std::max(1, threads);
  ContactSums total;
  if (static_cast<int>(thread_sums_.size()) != threads) {
    thread_sums_.assign(static_cast<std::size_t>(threads), {});
    thread_pairs_.assign(static_cast<std::size_t>(threads), {});
    thread_force_.assign(static_cast<std::size_t>(threads), {});
  }
  if (threads == 1) {
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
    thread_pairs_[0].clear();
    dispatch(0, n, p, list, box, law, req, p.fx.data(), p.fy.data(), p.torque.data(), total, &thread_pairs_[0]);
  } else {
    // Each thread owns a contiguous range of owners (balanced by pair count) and a private
    // force buffer; buffers are summed in thread order, so results are deterministic for a
    // given thread count.
    const auto& start = list.start();
    const double pairs_per_thread = double(list.pair_count()) / threads;
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      auto lower = [&](int k) -> std::size_t {
        if (k == 0) return 0;
        if (k == threads) return n;
        const auto target = static_cast<std::int32_t>(pairs_per_thread * k);
        return static_cast<std::size_t>(std::lower_bound(start.begin(), start.end() - 1, target) - start.begin());
      };
      auto& buf = thread_force_[static_cast<std::size_t>(t)];
      buf.assign(3 * n, 0.0);
      ContactSums& s = thread_sums_[static_cast<std::size_t>(t)];
      s = {};
      auto& pr = thread_pairs_[static_cast<std::size_t>(t)];
      pr.clear();
      dispatch(lower(t), lower(t + 1), p, list, box, law, req, buf.data(), buf.data() + n, buf.data() + 2 * n, s, &pr);
#pragma omp barrier
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        double fx = 0, fy = 0, tq = 0;
        for (int u = 0; u < threads; ++u) {
          const auto& b = thread_force_[static_cast<std::size_t>(u)];
          fx += b[i];
          fy += b[n + i];
          tq += b[2 * n + i];
        }
        p.fx[i] = fx;
        p.fy[i] = fy;
        p.torque[i] = tq;
      }
    }
    for (int u = 0; u < threads; ++u) {
      const ContactSums& s = thread_sums_[static_cast<std::size_t>(u)];
      total.virial_xy += s.virial_xy;
      total.virial_yx += s.virial_yx;
      total.virial_xx += s.virial_xx;
      total.virial_yy += s.virial_yy;
      total.elastic_energy += s.elastic_energy;
      total.dissipated += s.dissipated;
      total.contacts += s.contacts;
    }
  }
  if (req.observe) {
    contact_count_.assign(n, 0);
    contact_pairs_.clear();
    for (const auto& pr : thread_pairs_) contact_pairs_.insert(contact_pairs_.end(), pr.begin(), pr.end());
    for (auto v : contact_pairs_) ++contact_count_[static_cast<std::size_t>(v)];
  }
  return total;
}

}  // namespace granular
