#include "sim/integrate/sllod.hpp"

#include <algorithm>

// The per-grain loops have no branch (the wrap is written with selects), so they vectorise;
// the clones for wider vector units give the same bits: this file is compiled without
// fused multiply-adds (-ffp-contract=off) and with -fno-trapping-math (both sides of a
// select may be computed; no value changes), see sim/CMakeLists.txt.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GRANULAR_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define GRANULAR_VECTOR_CLONES
#endif

namespace granular {
namespace {

struct KickDriftArrays {
  double *x, *y, *ux, *uy, *om;
  const double *fx, *fy, *tq, *inv_i;
};

// Kick, drift and LeesEdwardsBox::wrap_small for rows [begin, end), as selects. The arrays
// written are restrict parameters: GCC 12 does not vectorise stores through restrict
// pointers copied out of a struct.
// With kSecondKick, the last step's second half kick (half_dt_before, rate_before) comes
// first, as kick_second_rows would do it: the same operations, with the velocities kept in
// registers between the two kicks.
// (always inlined: each vector clone below must get its own copy of the loop)
template <bool kSecondKick>
[[gnu::always_inline]] inline void kick_drift_body(std::size_t begin, std::size_t end, double* __restrict x, double* __restrict y,
                     double* __restrict ux, double* __restrict uy, double* __restrict om, const KickDriftArrays& a,
                     double dt, double shear_rate, double inv_m, double length, double offset, double half_dt_before,
                     double rate_before) {
  const double* __restrict fx = a.fx;
  const double* __restrict fy = a.fy;
  const double* __restrict tq = a.tq;
  const double* __restrict inv_i = a.inv_i;
  const double half_dt = 0.5 * dt;
  for (std::size_t i = begin; i < end; ++i) {
    double uxi = ux[i], uyi = uy[i], omi = om[i];
    if constexpr (kSecondKick) {
      uyi += half_dt_before * fy[i] * inv_m;
      uxi += half_dt_before * (fx[i] * inv_m - rate_before * uyi);
      omi += half_dt_before * tq[i] * inv_i[i];
    }
    uxi += half_dt * (fx[i] * inv_m - shear_rate * uyi);
    uyi += half_dt * fy[i] * inv_m;
    omi += half_dt * tq[i] * inv_i[i];
    om[i] = omi;
    ux[i] = uxi;
    uy[i] = uyi;
    const double dxp = dt * uxi, dyp = dt * uyi;
    const double xi = x[i] + (dxp + dt * shear_rate * (y[i] + 0.5 * dyp));
    const double yi = y[i] + dyp;
    // wrap_small: through the top or bottom (x shifted by the offset), then x at most twice.
    const bool up = yi >= length, down = yi < 0.0;
    const double y1 = up ? yi - length : (down ? yi + length : yi);
    const double x1 = up ? xi - offset : (down ? xi + offset : xi);
    const double x2 = x1 >= length ? x1 - length : x1;
    const double x3 = x2 < 0.0 ? x2 + length : x2;
    x[i] = x3 >= length ? x3 - length : x3;
    y[i] = y1;
  }
}

GRANULAR_VECTOR_CLONES
void kick_drift_rows(std::size_t begin, std::size_t end, double* __restrict x, double* __restrict y,
                     double* __restrict ux, double* __restrict uy, double* __restrict om, const KickDriftArrays& a,
                     double dt, double shear_rate, double inv_m, double length, double offset) {
  kick_drift_body<false>(begin, end, x, y, ux, uy, om, a, dt, shear_rate, inv_m, length, offset, 0.0, 0.0);
}

GRANULAR_VECTOR_CLONES
void kick_kick_drift_rows(std::size_t begin, std::size_t end, double* __restrict x, double* __restrict y,
                          double* __restrict ux, double* __restrict uy, double* __restrict om,
                          const KickDriftArrays& a, double dt, double shear_rate, double inv_m, double length,
                          double offset, double half_dt_before, double rate_before) {
  kick_drift_body<true>(begin, end, x, y, ux, uy, om, a, dt, shear_rate, inv_m, length, offset, half_dt_before,
                        rate_before);
}

// Second half kick for rows [begin, end).
GRANULAR_VECTOR_CLONES
void kick_second_rows(std::size_t begin, std::size_t end, double* __restrict ux, double* __restrict uy,
                      double* __restrict om, const KickDriftArrays& a, double half_dt, double shear_rate,
                      double inv_m) {
  const double* __restrict fx = a.fx;
  const double* __restrict fy = a.fy;
  const double* __restrict tq = a.tq;
  const double* __restrict inv_i = a.inv_i;
  for (std::size_t i = begin; i < end; ++i) {
    uy[i] += half_dt * fy[i] * inv_m;
    ux[i] += half_dt * (fx[i] * inv_m - shear_rate * uy[i]);
    om[i] += half_dt * tq[i] * inv_i[i];
  }
}

KickDriftArrays arrays(Particles& p) {
  return {p.x.data(),  p.y.data(),  p.ux.data(),     p.uy.data(),         p.omega.data(),
          p.fx.data(), p.fy.data(), p.torque.data(), p.inv_inertia.data()};
}

}  // namespace

void sllod_kick_second_rows(Particles& p, double half_dt, double shear_rate, std::size_t begin, std::size_t end) {
  const KickDriftArrays a = arrays(p);
  kick_second_rows(begin, end, a.ux, a.uy, a.om, a, half_dt, shear_rate, 1.0 / p.mass);
}

// Rows [begin, end) in chunks: the vector pass, then the ordered sums (one order on every
// machine) and the rare grain that moved more than wrap_small handles, from L1.
void sllod_kick_drift_rows(Particles& p, const LeesEdwardsBox& b, double dt, double shear_rate, std::size_t begin,
                           std::size_t end, DriftSums& sums, const SecondKick* before) {
  const KickDriftArrays a = arrays(p);
  const double inv_m = 1.0 / p.mass;
  constexpr std::size_t kChunk = 1024;
  DriftSums s = sums;  // in registers (through the reference, every row would store and reload them)
  for (std::size_t c = begin; c < end; c += kChunk) {
    const std::size_t c_end = std::min(end, c + kChunk);
    if (before)
      kick_kick_drift_rows(c, c_end, a.x, a.y, a.ux, a.uy, a.om, a, dt, shear_rate, inv_m, b.length, b.offset,
                           before->half_dt, before->shear_rate);
    else
      kick_drift_rows(c, c_end, a.x, a.y, a.ux, a.uy, a.om, a, dt, shear_rate, inv_m, b.length, b.offset);
    for (std::size_t i = c; i < c_end; ++i) {
      s.sum_uxuy += a.ux[i] * a.uy[i];
      s.max_speed2 = std::max(s.max_speed2, a.ux[i] * a.ux[i] + a.uy[i] * a.uy[i]);
      if (!(a.y[i] >= 0.0 && a.y[i] < b.length && a.x[i] >= 0.0 && a.x[i] < b.length)) b.wrap(a.x[i], a.y[i]);
    }
  }
  sums = s;
}

}  // namespace granular
