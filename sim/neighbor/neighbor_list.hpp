// Half Verlet list with a skin, built from a cell list that knows the Lees-Edwards offset.
// Each slot (i, j), i < j in memory order, carries the contact's tangential displacement
// u_t; on a rebuild the history follows the grains by row (by ids only after import_history).
//
// Every build also sorts particles by cell (ties by id), so the memory order, the list and
// hence the force summation order are a pure function of positions and ids: a run restarted
// from a checkpoint (where a build is forced) continues bit for bit.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"

namespace granular {

class NeighborList {
 public:
  NeighborList() = default;
  NeighborList(double skin, double max_diameter) : skin_(skin), max_diameter_(max_diameter) {}

  // Sorts the particles by cell, rebuilds the list and carries the contact history over.
  void build(Particles& p, const LeesEdwardsBox& box, double strain);
  // The largest squared non-affine displacement since the last build over rows [begin, end),
  // from the positions (the D of the criterion; the box after its shear to `strain`).
  double max_displacement2(const Particles& p, const LeesEdwardsBox& box, double strain, std::size_t begin,
                           std::size_t end) const;
  // The Verlet criterion extended to shear (see .cpp; due: a pair may have entered contact),
  // with what it reads copied: the threads of a parallel step decide from the copy, since the
  // thread that then rebuilds overwrites the list's own.
  struct RebuildCriterion {
    bool built = false;
    double strain_at_build = 0, max_diameter = 1, skin = 0.2;
    bool due(double max_disp2, double strain) const;
  };
  RebuildCriterion rebuild_criterion(std::size_t n) const {
    return {start_.size() == n + 1, strain_at_build_, max_diameter_, skin_};
  }
  // Bytes held by the list, its history and its scratch (capacity), for the benchmark.
  std::size_t memory_bytes() const;

  std::size_t pair_count() const { return partner_.size(); }
  const std::vector<std::int32_t>& start() const { return start_; }
  const std::vector<std::int32_t>& partner() const { return partner_; }
  // The owner row of each slot (the CSR row of start()), for loops over all slots at once.
  const std::vector<std::int32_t>& owner() const { return owner_; }
  std::vector<double>& tangential_displacement() { return tangential_displacement_; }
  const std::vector<double>& tangential_displacement() const { return tangential_displacement_; }
  std::int64_t builds() const { return builds_; }
  // Changes whenever the rows or partners change (build, restore, import): for caches of the layout.
  std::uint64_t layout_version() const { return layout_version_; }
  double skin() const { return skin_; }
  // Bands of rows for the one-thread force loop and its sweeps (PairForces,
  // Simulation): consecutive cell rows of the last build, at least kBandRows rows each but the
  // last, as row offsets (bands() .size() - 1 bands). The rows are sorted by cell row, so the
  // partners of a band lie in it and the next band; those of band 0 also in the last band
  // (across the periodic boundary in y). One band without cells.
  static constexpr std::size_t kBandRows = 256;
  const std::vector<std::size_t>& bands() const { return band_; }

  // Live contact history as (id_i, id_j, u_t) triples with id_i < id_j, sorted: for files.
  void export_history(const Particles& p, std::vector<std::int64_t>& ids,
                      std::vector<double>& ut) const;
  // The whole list for an exact restart: CSR offsets and partners (memory order), u_t per
  // slot, and the strain at the last build.
  struct Saved {
    std::vector<std::int64_t> start, partner;
    std::vector<double> ut;
    double strain_at_build = 0;
    std::int64_t builds = 0;
  };
  Saved save() const;
  // p and box: the particles and box of the restored state (the bands come from the
  // positions at the build, p.build_x and p.build_y).
  void restore(const Saved& s, const Particles& p, const LeesEdwardsBox& box);
  // Seeds the history carried into the next build (start from another file's contacts).
  void import_history(const std::vector<std::int64_t>& ids, const std::vector<double>& ut,
                      std::size_t n_particles);

 private:
  void index_owners();
  // band_ from cell_row_start_, the first row of each cell row (ncell + 1 offsets).
  void group_bands();
  // The cell grid of a build in a box of side L: cells per side (1: no cells) and their width.
  std::pair<int, double> cell_grid(double L) const;
  // The cell column or row of coordinate v in that grid (build and restore must agree).
  static int cell_of(double v, int ncell, double w) { return std::min(ncell - 1, static_cast<int>(v / w)); }
  static std::uint64_t next_layout_version();
  double skin_ = 0.2, max_diameter_ = 1.0;
  double strain_at_build_ = 0.0;
  std::int64_t builds_ = 0;
  std::uint64_t layout_version_ = 0;
  std::vector<std::int32_t> start_, partner_, owner_;
  std::vector<std::size_t> band_;
  std::vector<double> tangential_displacement_;
  // The list before a build, in the rows before its sort (the history is carried over by rows).
  std::vector<std::int32_t> prev_start_, prev_partner_;
  std::vector<double> prev_ut_;
  // History seeded by import_history, as CSR keyed by owner id, for the next build.
  std::vector<std::int32_t> old_start_, old_partner_id_;
  std::vector<double> old_ut_;
  // Scratch kept between builds (no allocation in steady state).
  std::vector<std::int32_t> cell_of_, cell_start_, order_, index_of_id_, candidates_;
  std::vector<std::size_t> cell_row_start_;
};

}  // namespace granular
