#include "sim/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

namespace granular {

// Skin criterion under shear. Let D_i = r_i - r_i(0) - (strain - strain(0)) y_i(0) e_x be the
// non-affine displacement since the build (Lees-Edwards minimum image; r_i(0) = build_x/y).
// Then r_ij(t) - r_ij(0) = D_i - D_j + e_x (strain - strain(0)) dy_ij(0), and the box images
// shift the same way. A pair outside the list had |r_ij(0)| > sigma_ij + skin; it can only
// reach contact with |dy_ij(t)| < sigma_max, so |dy_ij(0)| < sigma_max + 2 max|D|, and the
// affine part moves it by at most |delta strain| (sigma_max + 2 skin). So the list stays valid
// while 2 max|D| + |delta strain| (sigma_max + 2 skin) < skin. D is taken from the positions,
// so no per-grain sum has to be carried through every step (sllod_step bounds it instead).
double NeighborList::max_displacement2(const Particles& p, const LeesEdwardsBox& box, double strain,
                                       std::size_t begin, std::size_t end) const {
  const double d_strain = strain - strain_at_build_;
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict x0 = p.build_x.data();
  const double* __restrict y0 = p.build_y.data();
  double max2 = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    double dx = x[i] - x0[i] - d_strain * y0[i], dy = y[i] - y0[i];  // affine part out before the wrap
    box.minimum_image(dx, dy);
    const double d2 = dx * dx + dy * dy;
    max2 = d2 > max2 ? d2 : max2;
  }
  return max2;
}

bool NeighborList::RebuildCriterion::due(double max_disp2, double strain) const {
  if (!built) return true;
  const double affine = std::fabs(strain - strain_at_build) * (max_diameter + 2.0 * skin);
  return 2.0 * std::sqrt(max_disp2) + affine >= skin;
}

std::size_t NeighborList::memory_bytes() const {
  const std::size_t ints = start_.capacity() + partner_.capacity() + owner_.capacity() + old_start_.capacity() +
                           prev_start_.capacity() + prev_partner_.capacity() +
                           old_partner_id_.capacity() + cell_of_.capacity() + cell_start_.capacity() +
                           order_.capacity() + index_of_id_.capacity() + candidates_.capacity();
  return ints * sizeof(std::int32_t) + (band_.capacity() + cell_row_start_.capacity()) * sizeof(std::size_t) +
         (tangential_displacement_.capacity() + old_ut_.capacity() + prev_ut_.capacity()) * sizeof(double);
}

NeighborList::Saved NeighborList::save() const {
  Saved s;
  s.start.assign(start_.begin(), start_.end());
  s.partner.assign(partner_.begin(), partner_.end());
  s.ut = tangential_displacement_;
  s.strain_at_build = strain_at_build_;
  s.builds = builds_;
  return s;
}

std::pair<int, double> NeighborList::cell_grid(double L) const {
  const double reach = max_diameter_ + skin_;
  const int nc = static_cast<int>(std::floor(L / reach));
  const int ncell = nc >= 4 ? nc : 1;
  return {ncell, L / ncell};
}

void NeighborList::group_bands() {
  const std::vector<std::size_t>& row = cell_row_start_;
  const std::size_t n = row.back();
  band_.assign(1, 0);
  for (std::size_t r = 1; r + 1 < row.size(); ++r)
    if (row[r] - band_.back() >= kBandRows && n - row[r] >= kBandRows) band_.push_back(row[r]);
  band_.push_back(n);
}

void NeighborList::restore(const Saved& s, const Particles& p, const LeesEdwardsBox& box) {
  // The bands of the build that made this list: its rows are sorted by the cell of the
  // position at that build (build_x, build_y), with the same cell grid as build().
  const auto [ncell, w] = cell_grid(box.length);
  cell_row_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t i = 0; i < p.size(); ++i) ++cell_row_start_[static_cast<std::size_t>(cell_of(p.build_y[i], ncell, w)) + 1];
  std::partial_sum(cell_row_start_.begin(), cell_row_start_.end(), cell_row_start_.begin());
  group_bands();
  start_.assign(s.start.begin(), s.start.end());
  partner_.assign(s.partner.begin(), s.partner.end());
  tangential_displacement_ = s.ut;
  strain_at_build_ = s.strain_at_build;
  builds_ = s.builds;
  old_partner_id_.clear();
  old_ut_.clear();
  index_owners();
}

// Unique across all lists, so that a cache keyed by it never mistakes one list for another.
std::uint64_t NeighborList::next_layout_version() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

void NeighborList::index_owners() {
  layout_version_ = next_layout_version();
  owner_.resize(partner_.size());
  for (std::size_t i = 0; i + 1 < start_.size(); ++i)
    std::fill(owner_.begin() + start_[i], owner_.begin() + start_[i + 1], static_cast<std::int32_t>(i));
}

void NeighborList::import_history(const std::vector<std::int64_t>& ids, const std::vector<double>& ut,
                                  std::size_t n_particles) {
  old_start_.assign(n_particles + 1, 0);
  for (std::size_t c = 0; c < ut.size(); ++c) ++old_start_[static_cast<std::size_t>(ids[2 * c]) + 1];
  std::partial_sum(old_start_.begin(), old_start_.end(), old_start_.begin());
  old_partner_id_.assign(ut.size(), 0);
  old_ut_.assign(ut.size(), 0.0);
  std::vector<std::int32_t> fill(old_start_.begin(), old_start_.end() - 1);
  for (std::size_t c = 0; c < ut.size(); ++c) {
    const auto slot = static_cast<std::size_t>(fill[static_cast<std::size_t>(ids[2 * c])]++);
    old_partner_id_[slot] = static_cast<std::int32_t>(ids[2 * c + 1]);
    old_ut_[slot] = ut[c];
  }
  start_.clear();  // force a build, which consumes the imported history
  band_.clear();
  layout_version_ = next_layout_version();
  partner_.clear();
  owner_.clear();
  tangential_displacement_.clear();
}

void NeighborList::export_history(const Particles& p, std::vector<std::int64_t>& ids,
                                  std::vector<double>& ut) const {
  struct Entry { std::int64_t a, b; double u; };
  std::vector<Entry> e;
  const std::size_t n = p.size();
  if (start_.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i)
      for (auto k = start_[i]; k < start_[i + 1]; ++k) {
        const double u = tangential_displacement_[static_cast<std::size_t>(k)];
        if (u == 0.0) continue;
        std::int64_t a = p.id[i], b = p.id[static_cast<std::size_t>(partner_[static_cast<std::size_t>(k)])];
        if (a > b) std::swap(a, b);
        e.push_back({a, b, u});
      }
  } else {  // not built yet: export what was imported
    for (std::size_t a = 0; a + 1 < old_start_.size(); ++a)
      for (auto k = old_start_[a]; k < old_start_[a + 1]; ++k) {
        std::int64_t x = static_cast<std::int64_t>(a), y = old_partner_id_[static_cast<std::size_t>(k)];
        if (x > y) std::swap(x, y);
        e.push_back({x, y, old_ut_[static_cast<std::size_t>(k)]});
      }
  }
  std::sort(e.begin(), e.end(), [](const Entry& l, const Entry& r) { return l.a != r.a ? l.a < r.a : l.b < r.b; });
  ids.clear();
  ut.clear();
  for (const auto& x : e) {
    ids.push_back(x.a);
    ids.push_back(x.b);
    ut.push_back(x.u);
  }
}

void NeighborList::build(Particles& p, const LeesEdwardsBox& box, double strain) {
  const std::size_t n = p.size();
  // With a list in the current rows the history is carried over by rows (below); without one
  // (first build, or after import_history, which drops the list) by the ids it seeded.
  const bool carry_by_rows = start_.size() == n + 1;
  if (carry_by_rows) {
    prev_start_.swap(start_);
    prev_partner_.swap(partner_);
    prev_ut_.swap(tangential_displacement_);
  }
  const double L = box.length;
  const auto [ncell, w] = cell_grid(L);
  const bool use_cells = ncell > 1;

  // Counting sort by cell, ties broken by id: the order depends only on positions and ids.
  index_of_id_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) index_of_id_[static_cast<std::size_t>(p.id[i])] = static_cast<std::int32_t>(i);
  cell_of_.assign(n, 0);
  cell_start_.assign(static_cast<std::size_t>(ncell * ncell) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = cell_of(p.y[i], ncell, w) * ncell + cell_of(p.x[i], ncell, w);
    ++cell_start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  order_.assign(n, 0);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t idv = 0; idv < n; ++idv) {
      const auto i = static_cast<std::size_t>(index_of_id_[idv]);
      order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] = static_cast<std::int32_t>(i);
    }
  }
  p.permute(order_);
  cell_row_start_.assign(static_cast<std::size_t>(ncell) + 1, n);
  for (int r = 0; r < ncell; ++r)
    cell_row_start_[static_cast<std::size_t>(r)] = static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(r * ncell)]);
  group_bands();
  // After the permutation particles of cell c occupy [cell_start_[c], cell_start_[c+1]).

  start_.assign(n + 1, 0);
  partner_.clear();

  // Partners j > i only (half list), by memory index. Particles of cell c occupy
  // [cell_start_[c], cell_start_[c+1]) in memory order, so a cell's stencil is a set of row
  // ranges: they are gathered once per cell into one ascending list of candidates, and each
  // particle of the cell scans the candidates after itself in one loop with a branch-free
  // append. The partners come out sorted, and no test is spent on the cells wholly before i
  // (the row below, the image above).
  auto partners_from = [&](std::size_t i, const std::int32_t* cand, std::size_t count) {
    const std::size_t first = partner_.size();
    partner_.resize(first + count);
    std::int32_t* out = partner_.data() + first;
    std::size_t kept = 0;
    const double xi = p.x[i], yi = p.y[i], ri = p.radius[i];
    for (std::size_t k = 0; k < count; ++k) {
      const auto j = static_cast<std::size_t>(cand[k]);
      double dx = xi - p.x[j], dy = yi - p.y[j];
      box.minimum_image(dx, dy);
      const double rc = ri + p.radius[j] + skin_;
      out[kept] = cand[k];
      kept += (dx * dx + dy * dy < rc * rc) ? 1 : 0;
    }
    partner_.resize(first + kept);
    start_[i + 1] = static_cast<std::int32_t>(partner_.size());
  };
  if (!use_cells) {
    candidates_.resize(n);
    for (std::size_t j = 0; j < n; ++j) candidates_[j] = static_cast<std::int32_t>(j);
    for (std::size_t i = 0; i < n; ++i) partners_from(i, candidates_.data() + i + 1, n - i - 1);
  } else {
    for (int cell = 0; cell < ncell * ncell; ++cell) {
      const auto cb = static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(cell)]);
      const auto ce = static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(cell) + 1]);
      if (cb == ce) continue;
      const int cy = cell / ncell, cx = cell % ncell;
      candidates_.clear();
      for (int dyc = -1; dyc <= 1; ++dyc) {
        int row = cy + dyc;
        int c0 = cx - 1, count = 3;
        if (row == ncell) {  // image above: shifted by +offset
          row = 0;
          c0 = static_cast<int>(std::floor(((cx - 1) * w - box.offset) / w));
          count = 4;
        } else if (row == -1) {  // image below: shifted by -offset
          row = ncell - 1;
          c0 = static_cast<int>(std::floor(((cx - 1) * w + box.offset) / w));
          count = 4;
        }
        int col = ((c0 % ncell) + ncell) % ncell;
        for (int k = 0; k < count; ++k, col = col + 1 == ncell ? 0 : col + 1) {
          const auto c = static_cast<std::size_t>(row * ncell + col);
          for (auto j = std::max(cell_start_[c], static_cast<std::int32_t>(cb)); j < cell_start_[c + 1]; ++j)
            candidates_.push_back(j);
        }
      }
      // Nearly sorted already (rows in order, columns in order but for the wrap).
      std::int32_t* const v = candidates_.data();
      for (std::size_t k = 1; k < candidates_.size(); ++k) {
        const std::int32_t x = v[k];
        std::size_t m = k;
        for (; m > 0 && v[m - 1] > x; --m) v[m] = v[m - 1];
        v[m] = x;
      }
      // Candidates are >= cb; particle i of the cell takes those > i.
      std::size_t k0 = 0;
      for (std::size_t i = cb; i < ce; ++i) {
        while (k0 < candidates_.size() && static_cast<std::size_t>(v[k0]) <= i) ++k0;
        partners_from(i, v + k0, candidates_.size() - k0);
      }
    }
  }
  // Carry the tangential displacement over. By rows: new row k was row order_[k] of the old
  // list, which held the pair under the lower of the two old rows.
  tangential_displacement_.assign(partner_.size(), 0.0);
  if (carry_by_rows) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t oi = order_[i];
      for (auto k = start_[i]; k < start_[i + 1]; ++k) {
        const std::int32_t oj = order_[static_cast<std::size_t>(partner_[static_cast<std::size_t>(k)])];
        const auto lo = static_cast<std::size_t>(std::min(oi, oj));
        const std::int32_t hi = std::max(oi, oj);
        for (auto q = prev_start_[lo]; q < prev_start_[lo + 1]; ++q)
          if (prev_partner_[static_cast<std::size_t>(q)] == hi) {
            tangential_displacement_[static_cast<std::size_t>(k)] = prev_ut_[static_cast<std::size_t>(q)];
            break;
          }
      }
    }
  } else if (!old_partner_id_.empty()) {  // by ids (either owner of the old pair)
    auto find = [&](std::int32_t a, std::int32_t b, double& out) {
      for (auto k = old_start_[static_cast<std::size_t>(a)]; k < old_start_[static_cast<std::size_t>(a) + 1]; ++k)
        if (old_partner_id_[static_cast<std::size_t>(k)] == b) {
          out = old_ut_[static_cast<std::size_t>(k)];
          return true;
        }
      return false;
    };
    for (std::size_t i = 0; i < n; ++i)
      for (auto k = start_[i]; k < start_[i + 1]; ++k) {
        const std::int32_t a = p.id[i], b = p.id[static_cast<std::size_t>(partner_[static_cast<std::size_t>(k)])];
        double u = 0.0;
        if (find(a, b, u) || find(b, a, u)) tangential_displacement_[static_cast<std::size_t>(k)] = u;
      }
  }
  old_partner_id_.clear();
  old_ut_.clear();
  p.build_x = p.x;  // assign keeps the capacity: no allocation in steady state
  p.build_y = p.y;
  strain_at_build_ = strain;
  ++builds_;
  index_owners();
}

}  // namespace granular
