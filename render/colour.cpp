#include "colour.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace granular::render {

ArrowColouring parse_colouring(const std::string& name) {
  if (name == "direction") return ArrowColouring::direction;
  if (name == "magnitude") return ArrowColouring::magnitude;
  throw std::invalid_argument("unknown arrow colouring '" + name + "' (choose direction or magnitude)");
}

Rgba direction_colour(double qx, double qy) {
  double h = std::atan2(qy, qx) / (2 * std::numbers::pi);  // turns in (-1/2, 1/2]
  h = (h - std::floor(h)) * 6.0;                           // sextant in [0, 6)
  const double v = 0.9;
  const int k = int(h) % 6;
  const double f = h - std::floor(h);
  const float up = float(v * f), down = float(v * (1 - f)), full = float(v);
  switch (k) {
    case 0: return {full, up, 0, 1};
    case 1: return {down, full, 0, 1};
    case 2: return {0, full, up, 1};
    case 3: return {0, down, full, 1};
    case 4: return {up, 0, full, 1};
    default: return {full, 0, down, 1};
  }
}

Rgba magnitude_colour(double magnitude, double max_magnitude) {
  static constexpr std::array<std::array<float, 3>, 5> stops{{{0.12f, 0.10f, 0.45f},
                                                              {0.05f, 0.45f, 0.70f},
                                                              {0.20f, 0.70f, 0.45f},
                                                              {0.95f, 0.80f, 0.15f},
                                                              {0.80f, 0.12f, 0.10f}}};
  const double t = std::clamp(max_magnitude > 0 ? magnitude / max_magnitude : 0.0, 0.0, 1.0);
  const double s = t * double(stops.size() - 1);
  const std::size_t i = std::min(std::size_t(s), stops.size() - 2);
  const float f = float(s - double(i));
  Rgba c{0, 0, 0, 1};
  for (int j = 0; j < 3; ++j) c[j] = stops[i][j] + f * (stops[i + 1][j] - stops[i][j]);
  return c;
}

Rgba species_fill(std::int64_t species) {
  static constexpr std::array<Rgba, 4> fills{{{0.0f, 0.0f, 0.0f, 0.0f},
                                              {0.84f, 0.84f, 0.84f, 1.0f},
                                              {0.80f, 0.87f, 0.96f, 1.0f},
                                              {0.96f, 0.89f, 0.78f, 1.0f}}};
  return fills[std::size_t(species < 0 ? 0 : species) % fills.size()];
}

}  // namespace granular::render
