// Lees-Edwards boundaries (docs/MODEL.md section 3): peculiar velocity kept across the boundary,
// image-independent pair separations, a neighbour list that misses no contact at any offset,
// and contact history that survives rebuilds and boundary crossings.
#include <gtest/gtest.h>

#include <cmath>

#include "same_state.hpp"
#include "sim_fixtures.hpp"

using namespace granular;
using namespace granular::testing;

TEST(LeesEdwards, FreeParticleCrossesKeepingItsPeculiarVelocity) {
  // SLLOD for a free particle: u_x(t) = u_x0 - rate u_y t (the lab velocity u_x + rate y is
  // constant), u_y constant; through the top it re-enters at the bottom with x -= offset.
  const double L = 10.0, rate = 0.1, dt = 0.05;
  for (double uy : {0.6, -0.6}) {
    const double x0 = 3.0, y0 = uy > 0 ? 9.03 : 1.03, ux0 = 0.03;
    SimulationParams sp;
    sp.dt = dt;
    Simulation sim(make_disks({{x0, y0, ux0, uy}}), make_box(L), sp);
    int crossings = 0;
    double y_prev = y0;
    for (int s = 1; s <= 400; ++s) {
      sim.sllod_step(rate, false);
      const Particles& p = sim.particles();
      const double t = s * dt;
      EXPECT_NEAR(p.uy[0], uy, 1e-15);
      EXPECT_NEAR(p.ux[0], ux0 - rate * uy * t, 1e-13) << "step " << s;
      // Unwrapped free flight, then the Lees-Edwards map into the primary cell.
      const double yu = y0 + uy * t, xu = x0 + (ux0 + rate * y0) * t;
      const double k = std::floor(yu / L);
      const double offset = std::fmod(rate * t * L, L);
      double x = xu - k * offset;
      x -= L * std::floor(x / L);
      EXPECT_NEAR(p.y[0], yu - k * L, 1e-10) << "step " << s;
      EXPECT_NEAR(std::remainder(p.x[0] - x, L), 0.0, 1e-10) << "step " << s;
      EXPECT_NEAR(sim.box().offset, offset, 1e-10);
      if (std::abs(p.y[0] - y_prev) > L / 2) ++crossings;
      y_prev = p.y[0];
    }
    EXPECT_EQ(crossings, 2) << "u_y = " << uy;  // 12 in y over a box of 10: two crossings
  }
}

TEST(LeesEdwards, PairSeparationIsTheSameWhicheverImageIsUsed) {
  const double L = 7.3;
  SplitMix64 rng{5};
  for (double strain : {0.0, 0.3, 0.5, 17.25, 0.999}) {
    LeesEdwardsBox box = make_box(L);
    box.shear_by(strain);
    EXPECT_NEAR(box.offset, std::fmod(strain, 1.0) * L, 1e-12);
    for (int trial = 0; trial < 2000; ++trial) {
      const double xa = rng.uniform() * L, ya = rng.uniform() * L, xb = rng.uniform() * L, yb = rng.uniform() * L;
      double dx0 = xa - xb, dy0 = ya - yb;
      box.minimum_image(dx0, dy0);
      double rdx = 0, rdy = 0;
      int ky = 0;
      reference_nearest_image(xa, ya, xb, yb, L, box.offset, rdx, rdy, ky);
      // The box's convention (choose the y image, then the x image) is the nearest image for
      // every pair closer than L/2, which includes every pair within contact or skin range.
      if (std::hypot(rdx, rdy) < 0.5 * L) {
        EXPECT_NEAR(dx0, rdx, 1e-12);
        EXPECT_NEAR(dy0, rdy, 1e-12);
      }
      for (int kyi = -1; kyi <= 1; ++kyi)
        for (int kxi = -2; kxi <= 2; ++kxi) {
          // Image of b: (x_b + ky offset + kx L, y_b + ky L). The box takes separations of
          // positions up to one box apart in y (a position just past the edge, before its wrap).
          if (std::abs(ya - (yb + kyi * L)) >= L) continue;
          double dx = xa - (xb + kyi * box.offset + kxi * L), dy = ya - (yb + kyi * L);
          box.minimum_image(dx, dy);
          EXPECT_NEAR(dx, dx0, 1e-12);
          EXPECT_NEAR(dy, dy0, 1e-12);
          // Wrapping the image position gives back b.
          double xw = xb + kyi * box.offset + kxi * L, yw = yb + kyi * L;
          box.wrap(xw, yw);
          EXPECT_NEAR(std::remainder(xw - xb, L), 0.0, 1e-12);
          EXPECT_NEAR(yw, yb, 1e-12);
        }
    }
  }
}

TEST(LeesEdwards, WrapAtTheEdgesKeepsThePhysicalPosition) {
  // Positions a hair outside the cell (as a drift leaves them) wrap to an equivalent point:
  // the minimum-image distance to the intended point is zero. y = -1e-17 wraps to y = L - 1e-17,
  // which rounds to L, i.e. to y = 0 of the cell and x unchanged.
  const double L = 10.0;
  for (double offset : {0.0, 3.0, 7.5}) {
    LeesEdwardsBox box = make_box(L, offset);
    struct Case { double x, y, x_eq, y_eq; };  // (x, y) and a point it is physically at
    for (const Case c : {Case{5.0, -1e-17, 5.0, 0.0}, Case{5.0, -1e-300, 5.0, 0.0}, Case{5.0, L, 5.0 - offset, 0.0},
                         Case{5.0, -0.25, 5.0 + offset, L - 0.25}, Case{5.0, L + 0.25, 5.0 - offset, 0.25},
                         Case{5.0, 2 * L - 1e-15, 5.0 - offset, L - 1e-15}, Case{-1e-17, 4.0, 0.0, 4.0}}) {
      double x = c.x, y = c.y;
      box.wrap(x, y);
      EXPECT_GE(y, 0.0);
      EXPECT_LT(y, L);
      EXPECT_GE(x, 0.0);
      EXPECT_LT(x, L);
      double dx = x - c.x_eq, dy = y - c.y_eq;
      box.minimum_image(dx, dy);
      EXPECT_NEAR(std::hypot(dx, dy), 0.0, 1e-12) << "offset " << offset << " at (" << c.x << ", " << c.y << ")";
    }
  }
}

class NeighborListCompleteness : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(NeighborListCompleteness, FindsEveryPairTheBruteForceSearchFinds) {
  const auto [n, strain] = GetParam();
  LeesEdwardsBox box;
  Particles p = random_particles(n, 0.85, 4242 + n, 0.125, box);
  box.shear_by(strain);  // offset = strain L mod L
  NeighborList list(0.2, 1.0);
  list.build(p, box, strain);
  const auto listed = list_pairs(p, list);
  const auto within_skin = brute_pairs(p, box, 0.2);
  const auto contacts = brute_pairs(p, box, 0.0);
  ASSERT_GT(contacts.size(), static_cast<std::size_t>(n) / 2);
  EXPECT_EQ(listed.size(), list.pair_count());  // no pair listed twice
  EXPECT_EQ(listed, within_skin);
  for (const auto& c : contacts) EXPECT_TRUE(listed.count(c)) << c.first << "-" << c.second;
}

// N = 24: brute-force path (L < 4 cells); N = 48: exactly 4 cells a side (the image rows
// span every column); N = 100: 6 cells; N = 600: 15 cells.
INSTANTIATE_TEST_SUITE_P(Strains, NeighborListCompleteness,
                         ::testing::Combine(::testing::Values(24, 48, 100, 600), ::testing::Values(0.0, 0.3, 0.5, 17.25)));

namespace {
// Contacts (delta > 0) at the current positions, by the box's minimum image.
std::set<IdPair> contacts_now(const Particles& p, const LeesEdwardsBox& box) {
  std::set<IdPair> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      box.minimum_image(dx, dy);
      const double sigma = p.radius[i] + p.radius[j];
      if (dx * dx + dy * dy < sigma * sigma) s.insert(ordered(p.id[i], p.id[j]));
    }
  return s;
}
}  // namespace

TEST(NeighborListUnderShear, SkinCriterionKeepsEveryContactListed) {
  // Fast shear (rate 0.05, offset moving 0.05 L per unit time) of a relaxed dense state,
  // then quasi-static affine steps: between rebuilds no contact may be missing from the list.
  LeesEdwardsBox box;
  Particles p = random_moving_state(400, 0.85, 31, 0.05, box);
  SimulationParams sp;
  sp.contact.mu = 0.5;
  Simulation sim(p, box, sp);
  relax_overlaps(sim, 1e-3, 3000);
  const std::int64_t builds0 = sim.neighbors().builds();
  for (int s = 0; s < 300; ++s) {
    sim.sllod_step(0.05, false);
    const auto listed = list_pairs(sim.particles(), sim.neighbors());
    for (const auto& c : contacts_now(sim.particles(), sim.box()))
      ASSERT_TRUE(listed.count(c)) << "step " << s << ": contact " << c.first << "-" << c.second << " not listed";
  }
  EXPECT_GT(sim.neighbors().builds() - builds0, 3);
  EXPECT_LT(sim.neighbors().builds() - builds0, 300);  // and the list is reused between builds
  for (int s = 0; s < 40; ++s) {
    sim.affine_strain(0.01);
    sim.refresh_forces(0.0, false);
    const auto listed = list_pairs(sim.particles(), sim.neighbors());
    for (const auto& c : contacts_now(sim.particles(), sim.box()))
      ASSERT_TRUE(listed.count(c)) << "affine step " << s << ": contact " << c.first << "-" << c.second;
  }
}

TEST(NeighborListUnderShear, DisplacementFromPositionsSeesThroughEveryBoundary) {
  // D = r - r(build) - (strain - strain(build)) y(build) e_x must come out exactly whatever
  // boundary the grain crossed: place each grain at build position + affine part + a known D,
  // wrap it the Lees-Edwards way at the new offset, and read D back.
  LeesEdwardsBox box;
  Particles p = random_moving_state(300, 0.8, 5, 0.0, box);
  box.shear_by(0.3);
  SimulationParams sp;
  Simulation sim(p, box, sp);
  const double L = sim.box().length, strain0 = sim.strain, d_strain = 0.07;
  Particles& q = sim.particles();
  const std::size_t n = q.size();
  // Grains at the edges: through the top, the bottom and both sides.
  q.y[0] = L - 1e-3, q.y[1] = 1e-3, q.x[2] = L - 1e-3, q.x[3] = 1e-3, q.y[3] = L - 2e-3;
  q.build_x = q.x;
  q.build_y = q.y;
  sim.box().shear_by(d_strain);
  sim.strain = strain0 + d_strain;
  SplitMix64 rng{3};
  std::vector<double> dx(n), dy(n);
  for (std::size_t i = 0; i < n; ++i) {
    dx[i] = 0.08 * (2 * rng.uniform() - 1);
    dy[i] = 0.08 * (2 * rng.uniform() - 1);
  }
  dy[0] = 0.05, dy[1] = -0.05, dx[2] = 0.05, dx[3] = -0.05, dy[3] = 0.04;
  for (std::size_t i = 0; i < n; ++i) {
    q.x[i] = q.build_x[i] + d_strain * q.build_y[i] + dx[i];
    q.y[i] = q.build_y[i] + dy[i];
    sim.box().wrap(q.x[i], q.y[i]);
  }
  ASSERT_LT(q.y[0], 0.1);  // crossed the top
  ASSERT_GT(q.y[1], L - 0.1);
  for (std::size_t i = 0; i < n; ++i)
    ASSERT_NEAR(sim.neighbors().max_displacement2(q, sim.box(), sim.strain, i, i + 1), dx[i] * dx[i] + dy[i] * dy[i],
                1e-12)
        << "grain " << i;
}

TEST(NeighborListUnderShear, DisplacementBoundHoldsAtEveryStep) {
  // sllod_step measures D only when its running bound says a rebuild may be due: the bound
  // must never fall below the D measured from the positions, at any thread count and rate.
  for (int threads : {1, 2}) {
    for (double rate : {0.0, 0.05}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, rate " + std::to_string(rate));
      LeesEdwardsBox box;
      Particles p = random_moving_state(600, 0.84, 17, 0.3, box);
      SimulationParams sp;
      sp.contact.mu = 0.5;
      sp.threads = threads;
      Simulation sim(p, box, sp);
      int measured_free = 0;
      for (int s = 0; s < 600; ++s) {
        sim.sllod_step(rate, false);
        const Particles& q = sim.particles();
        const double exact = std::sqrt(sim.neighbors().max_displacement2(q, sim.box(), sim.strain, 0, q.size()));
        const double bound = sim.displacement_bound();
        ASSERT_TRUE(std::isfinite(bound)) << "step " << s;
        ASSERT_GE(bound, exact) << "step " << s;
        if (bound < 0.5 * sim.neighbors().skin()) ++measured_free;
      }
      EXPECT_GT(sim.neighbors().builds(), 2);
      EXPECT_GT(measured_free, 300);  // the bound leaves most steps without a measurement
      // An affine strain step carries the bound along (grown by the step), still above D.
      sim.affine_strain(0.001);
      const Particles& q = sim.particles();
      ASSERT_TRUE(std::isfinite(sim.displacement_bound()));
      EXPECT_GE(sim.displacement_bound(),
                std::sqrt(sim.neighbors().max_displacement2(q, sim.box(), sim.strain, 0, q.size())));
      sim.positions_moved();  // moved some other way: no bound until measured again
      EXPECT_TRUE(std::isinf(sim.displacement_bound()));
    }
  }
}

TEST(NeighborListUnderShear, AffineStepsCarryTheBoundAndRebuildWhenAMeasurementWould) {
  // Quasi-static shear: affine strain steps, each followed by new forces and a few steps at
  // rate 0. The bound carried through the affine steps must stay above D measured from the
  // positions, across the periodic boundary and rebuilds; and trusting it must rebuild at the
  // same steps as measuring D every time (reference: positions_moved() before each refresh),
  // which gives the same bits.
  for (double d_gamma : {2e-3, -3e-3}) {
    SCOPED_TRACE("d_gamma " + std::to_string(d_gamma));
    LeesEdwardsBox box;
    const Particles p = random_moving_state(500, 0.84, 23, 0.05, box);
    SimulationParams sp;
    sp.contact.mu = 0.5;
    Simulation carried(p, box, sp), measured(p, box, sp);
    for (int k = 0; k < 150; ++k) {
      carried.affine_strain(d_gamma);
      measured.affine_strain(d_gamma);
      const Particles& q = carried.particles();
      const double exact = std::sqrt(carried.neighbors().max_displacement2(q, carried.box(), carried.strain, 0, q.size()));
      ASSERT_GE(carried.displacement_bound(), exact) << "strain step " << k;
      carried.refresh_forces(0.0, false);
      measured.positions_moved();
      measured.refresh_forces(0.0, false);
      ASSERT_EQ(carried.neighbors().builds(), measured.neighbors().builds()) << "strain step " << k;
      carried.sllod_steps(0.0, 3, false);
      measured.sllod_steps(0.0, 3, false);
    }
    EXPECT_GT(carried.neighbors().builds(), 3);  // the affine steps alone outgrow the skin
    granular::testing::expect_same_state(carried, measured, false);  // (their bounds differ)
  }
}

TEST(ContactHistory, SurvivesAForcedRebuild) {
  LeesEdwardsBox box;
  Particles p = random_particles(600, 0.85, 8, 0.125, box);
  box.shear_by(0.4);
  NeighborList list(0.2, 1.0);
  list.build(p, box, 0.4);
  auto& ut = list.tangential_displacement();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k)
      ut[static_cast<std::size_t>(k)] = planted_ut(p.id[i], p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])]);
  // Move everything up by a third of the box (many pairs now straddle the boundary, others
  // stop straddling it), wrap, rebuild: every slot keeps its pair's u_t.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.y[i] += box.length / 3;
    box.wrap(p.x[i], p.y[i]);
  }
  list.build(p, box, 0.4);
  ASSERT_EQ(list.pair_count(), list_pairs(p, list).size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])];
      EXPECT_EQ(list.tangential_displacement()[static_cast<std::size_t>(k)], planted_ut(a, b)) << a << "-" << b;
      ++checked;
    }
  EXPECT_GT(checked, 1000u);
}

// A run started from another file's state seeds the list with that file's contacts by ids
// (NeighborList::import_history, as state_io does) and rebuilds: every listed pair must come
// out with the u_t it had, not with a fresh spring.
TEST(ContactHistory, ImportedHistoryIsCarriedIntoTheFirstBuild) {
  LeesEdwardsBox box;
  Particles p = random_particles(600, 0.85, 9, 0.125, box);
  box.shear_by(0.4);
  NeighborList source(0.2, 1.0);
  source.build(p, box, 0.4);
  auto& ut = source.tangential_displacement();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = source.start()[i]; k < source.start()[i + 1]; ++k)
      ut[static_cast<std::size_t>(k)] = planted_ut(p.id[i], p.id[static_cast<std::size_t>(source.partner()[static_cast<std::size_t>(k)])]);
  std::vector<std::int64_t> ids;
  std::vector<double> saved;
  source.export_history(p, ids, saved);
  ASSERT_GT(saved.size(), 1000u);
  NeighborList list(0.2, 1.0);
  list.import_history(ids, saved, p.size());
  list.build(p, box, 0.4);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto k = list.start()[i]; k < list.start()[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[static_cast<std::size_t>(list.partner()[static_cast<std::size_t>(k)])];
      EXPECT_EQ(list.tangential_displacement()[static_cast<std::size_t>(k)], planted_ut(a, b)) << a << "-" << b;
      ++checked;
    }
  EXPECT_EQ(checked, saved.size());
}

namespace {
// Two disks brought into a sticking contact by the shear flow itself (relative lab velocity
// rate * dy), with a common drift u_y so that the pair moves in y; placed at height y_c.
Simulation sheared_pair(double y_c) {
  const double L = 12.0;
  SimulationParams sp;
  sp.contact.mu = 10.0;
  sp.dt = 0.02;
  // i above j by 0.8, behind in x: the flow carries i onto j.
  std::vector<Disk> d = {{6.0 - 0.75, y_c + 0.4, 0.0, 0.1}, {6.0, y_c - 0.4, 0.0, 0.1}};
  for (auto& k : d) {
    if (k.y >= L) k.y -= L;  // straddling: the upper disk enters at the bottom, x -= offset (0)
    if (k.y < 0) k.y += L;
  }
  return Simulation(make_disks(d), make_box(L), sp);
}
}  // namespace

TEST(ContactHistory, StickingPairAcrossTheBoundaryEvolvesLikeInTheBulk) {
  // Peculiar SLLOD dynamics is invariant under translations in y: the same pair in the bulk
  // and straddling the sheared boundary (and crossing it while in contact) must have the same
  // u_t, relative separation and peculiar velocities, through forced rebuilds.
  Simulation bulk = sheared_pair(6.0), edge = sheared_pair(11.9);
  const double rate = 0.05;
  int contact_steps = 0, crossings_in_contact = 0;
  double max_ut = 0;
  for (int s = 0; s < 6000; ++s) {
    const double y0_before = edge.particles().y[row_of(edge.particles(), 0)];
    const double y1_before = edge.particles().y[row_of(edge.particles(), 1)];
    bulk.sllod_step(rate, true);
    edge.sllod_step(rate, true);
    if (s % 7 == 0) {
      bulk.rebuild();
      edge.rebuild();
    }
    ASSERT_EQ(bulk.last_sums().contacts, edge.last_sums().contacts) << "step " << s;
    const Particles &pb = bulk.particles(), &pe = edge.particles();
    const std::size_t b0 = row_of(pb, 0), b1 = row_of(pb, 1), e0 = row_of(pe, 0), e1 = row_of(pe, 1);
    if (edge.last_sums().contacts > 0) {
      ++contact_steps;
      if (std::abs(pe.y[e0] - y0_before) > 6.0 || std::abs(pe.y[e1] - y1_before) > 6.0) ++crossings_in_contact;
    }
    double dxb = pb.x[b0] - pb.x[b1], dyb = pb.y[b0] - pb.y[b1];
    bulk.box().minimum_image(dxb, dyb);
    double dxe = pe.x[e0] - pe.x[e1], dye = pe.y[e0] - pe.y[e1];
    edge.box().minimum_image(dxe, dye);
    EXPECT_NEAR(dxb, dxe, 1e-9) << "step " << s;
    EXPECT_NEAR(dyb, dye, 1e-9) << "step " << s;
    for (auto [b, e] : {std::pair{b0, e0}, std::pair{b1, e1}}) {
      EXPECT_NEAR(pb.ux[b], pe.ux[e], 1e-9) << "step " << s;
      EXPECT_NEAR(pb.uy[b], pe.uy[e], 1e-9) << "step " << s;
      EXPECT_NEAR(pb.omega[b], pe.omega[e], 1e-9) << "step " << s;
    }
    const auto& utb = bulk.neighbors().tangential_displacement();
    const auto& ute = edge.neighbors().tangential_displacement();
    if (utb.size() == 1 && ute.size() == 1) {
      EXPECT_NEAR(utb[0], ute[0], 1e-9) << "step " << s;
      max_ut = std::max(max_ut, std::abs(ute[0]));
    }
    if (contact_steps > 0 && edge.last_sums().contacts == 0) break;
  }
  std::printf("contact steps %d, crossings in contact %d, max u_t %g\n", contact_steps, crossings_in_contact, max_ut);
  EXPECT_GT(contact_steps, 50);
  EXPECT_GE(crossings_in_contact, 1);  // a disk crossed the boundary while in contact
  EXPECT_GT(max_ut, 1e-3);             // and the contact carried a real history
}
