// What one panel of the picture shows: one frame of one snapshot file, with the scaled
// peculiar momenta already computed and the numbers written on the image.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "h5md.hpp"

namespace granular::render {

struct Panel {
  double box_length = 0;
  double lees_edwards_offset = 0;
  std::vector<double> position;  // N x 2 in [0, L)
  std::vector<double> diameter;  // N
  std::vector<std::int64_t> species;
  std::vector<double> q;         // N x 2, p_i / sqrt(m_i T) (peculiar_momentum.hpp)
  double temperature = 0;

  // Written on the image.
  std::size_t n = 0;
  std::optional<double> phi, mu;
  double shear_rate = 0, strain = 0;
  std::optional<double> coordination;  // Z at the frame's step (observables/coordination_number)
  std::string branch;                  // "decreasing" / "increasing" for a sweep frame, else ""
  std::string protocol;
  long frame_index = 0;
  std::string tag;                     // "(a)", "(b)" when several panels are drawn
};

// Reads frame k (negative counts from the end) of an opened snapshot. Throws h5::Error
// (file and dataset named) for a frame out of range or a file without velocities.
Panel load_panel(const h5md::Reader& reader, long k);

// The lines of text of a panel, top to bottom.
std::vector<std::string> panel_caption(const Panel& p);

}  // namespace granular::render
