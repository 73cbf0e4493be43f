#include "sim/contact/contact_block.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace granular {

// The contact law of contact_law.hpp (docs/MODEL.md section 2) for slots [k0, k0 + count), same
// operations in the same order as evaluate_contact, so every value is bit for bit that of a
// scalar evaluation. This file is compiled with -fno-math-errno (the argument of sqrt is a sum
// of squares; errno would keep sqrt scalar), -ffp-contract=off (fused multiply-adds would
// round differently on machines that have them) and -fno-trapping-math (both sides of a
// select may be computed; no value changes): the clones for AVX-512 and AVX2 only change
// how many slots one instruction handles, not a bit of the result.
// update_history is a template parameter: a loop-invariant select on it keeps GCC 12 from
// vectorising the loop.
// kRows (SlotRowSet) says which rows beyond the forces are written: each row left out is a
// store and its products per slot fewer (the steps between observations need only the energy
// books' kDissipated and kVyx, stress control also kVxy, relaxations none).
// Returns the largest |F|^2 of a contact in the block: a maximum over the bit patterns as
// integers, which order non-negative doubles as their values do and which GCC 12
// vectorises (a maximum of doubles it does not, without -ffinite-math-only).
template <bool kUpdateHistory, int kRows>
[[gnu::always_inline]] inline double evaluate_slots(std::size_t k0, std::size_t count, const SlotInputs& in,
                                                   double* __restrict out) {
  const std::int32_t* __restrict owner = in.owner + k0;
  const std::int32_t* __restrict partner = in.partner + k0;
  const double* __restrict x = in.x;
  const double* __restrict y = in.y;
  const double* __restrict ux = in.ux;
  const double* __restrict uy = in.uy;
  const double* __restrict om = in.om;
  const double* __restrict rad = in.rad;
  const double* __restrict ut_slot = in.ut_slot + k0;
  double* __restrict o_fx = out + kFx * kSlotBlock;
  double* __restrict o_fy = out + kFy * kSlotBlock;
  double* __restrict o_ti = out + kTi * kSlotBlock;
  double* __restrict o_tj = out + kTj * kSlotBlock;
  double* __restrict o_diss = out + kDissipated * kSlotBlock;
  double* __restrict o_vxy = out + kVxy * kSlotBlock;
  double* __restrict o_vyx = out + kVyx * kSlotBlock;
  double* __restrict o_vxx = out + kVxx * kSlotBlock;
  double* __restrict o_vyy = out + kVyy * kSlotBlock;
  double* __restrict o_el = out + kElastic * kSlotBlock;
  double* __restrict o_elt = out + kElasticT * kSlotBlock;
  double* __restrict o_contact = out + kContact * kSlotBlock;
  double* __restrict o_ut = out + kUtNext * kSlotBlock;
  const double L = in.box.length, off = in.box.offset, inv_L = 1.0 / in.box.length;
  const double kn = in.kn, kt = in.kt, eta_n = in.eta_n, eta_t = in.eta_t, mu = in.mu, rate = in.rate, dt = in.dt;
  const bool clipped = in.clipped;
  constexpr bool update_history = kUpdateHistory;
  std::int64_t max_force2 = 0;
  for (std::size_t m = 0; m < count; ++m) {
    const std::int32_t i = owner[m];  // 32-bit indices: the form the gathers take
    const std::int32_t j = partner[m];
    double dx = x[i] - x[j], dy = y[i] - y[j];
    // LeesEdwardsBox::minimum_image, written out on locals.
    const double sy = LeesEdwardsBox::round_to_int(dy * inv_L);
    dy -= sy * L;
    dx -= sy * off;
    dx -= L * LeesEdwardsBox::round_to_int(dx * inv_L);
    const double ri = rad[i], rj = rad[j];
    const double sigma = ri + rj;
    const double r2 = dx * dx + dy * dy;
    const bool contact = !(r2 >= sigma * sigma);
    const double ut = ut_slot[m];
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double tx = -ny, ty = nx;
    const double dvx = ux[i] - ux[j] + rate * dy;
    const double dvy = uy[i] - uy[j];
    const double vn = dvx * nx + dvy * ny;
    const double vt = dvx * tx + dvy * ty - (ri * om[i] + rj * om[j]);
    const double delta = sigma - r;
    const double hn = kn * delta - eta_n * vn;
    const double fn = (clipped & (hn < 0.0)) ? 0.0 : hn;  // & not &&: no branch
    // Passive order (docs/MODEL.md section 2): the spring of a step sees the displacement that
    // includes this step's motion; a refresh (no update) sees the stored one.
    const double ut_trial = ut + vt * dt;
    const double ut_spring = update_history ? ut_trial : ut;
    const double ht = -kt * ut_spring - eta_t * vt;
    const double cap = mu * std::fabs(fn);
    const bool sticks = std::fabs(ht) < cap;
    const double ft = sticks ? ht : std::copysign(cap, ht);
    // Stick rule (Hatano 2009): integrate u_t while sticking, or while the spring unloads.
    const double ut_next = (sticks | (ut * vt < 0.0)) ? ut_trial : ut;
    const double ut_new = update_history ? ut_next : ut;
    // A contact that ended loses its history (and the spring energy with it).
    o_ut[m] = contact ? ut_new : 0.0;
    // Energy leaving the grains, -(F . v_contact) dt, minus what the springs store:
    // d(k_n delta^2/2) = -k_n delta v_n dt, d(k_t u_t^2/2) = k_t u_t' du_t with the new u_t'
    // (docs/MODEL.md section 2): a sticking contact then loses exactly eta_t v_t^2 dt.
    const double du = update_history ? ut_next - ut : 0.0;
    const double lost = -(fn * vn + ft * vt) * dt + kn * delta * vn * dt - kt * ut_new * du;
    if constexpr (kRows >= kRowsWork) o_diss[m] = contact ? lost : 0.5 * kt * ut * ut;
    const double Fx = fn * nx + ft * tx;
    const double Fy = fn * ny + ft * ty;
    o_fx[m] = contact ? Fx : 0.0;
    o_fy[m] = contact ? Fy : 0.0;
    o_ti[m] = contact ? ri * ft : 0.0;
    o_tj[m] = contact ? rj * ft : 0.0;
    if constexpr (kRows >= kRowsWork) o_vyx[m] = contact ? dy * Fx : 0.0;  // shear work -rate sum r_y F_x
    if constexpr (kRows >= kRowsStress) o_vxy[m] = contact ? dx * Fy : 0.0;  // S, paper Eq. (1)
    if constexpr (kRows == kRowsAll) {
      o_vxx[m] = contact ? dx * Fx : 0.0;
      o_vyy[m] = contact ? dy * Fy : 0.0;
      o_el[m] = contact ? 0.5 * kn * delta * delta : 0.0;
      o_elt[m] = contact ? 0.5 * kt * ut_new * ut_new : 0.0;
    }
    o_contact[m] = contact ? 1.0 : 0.0;
    const double force2 = contact ? Fx * Fx + Fy * Fy : 0.0;
    max_force2 = std::max(max_force2, std::bit_cast<std::int64_t>(force2));
  }
  return std::bit_cast<double>(max_force2);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GRANULAR_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define GRANULAR_VECTOR_CLONES
#endif

GRANULAR_VECTOR_CLONES
double contact_block(std::size_t k0, std::size_t count, const SlotInputs& in, double* __restrict out) {
  if (in.update_history) {
    switch (in.rows) {
      case kRowsForces: return evaluate_slots<true, kRowsForces>(k0, count, in, out);
      case kRowsWork: return evaluate_slots<true, kRowsWork>(k0, count, in, out);
      case kRowsStress: return evaluate_slots<true, kRowsStress>(k0, count, in, out);
      default: return evaluate_slots<true, kRowsAll>(k0, count, in, out);
    }
  }
  switch (in.rows) {
    case kRowsForces: return evaluate_slots<false, kRowsForces>(k0, count, in, out);
    case kRowsWork: return evaluate_slots<false, kRowsWork>(k0, count, in, out);
    case kRowsStress: return evaluate_slots<false, kRowsStress>(k0, count, in, out);
    default: return evaluate_slots<false, kRowsAll>(k0, count, in, out);
  }
}

}  // namespace granular
