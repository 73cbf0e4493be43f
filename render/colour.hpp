// Colours of the picture: arrows by direction (hue wheel) or by magnitude (colour bar),
// light disk fills by species. Colours are linear RGBA in [0, 1].
#pragma once
#include <array>
#include <cstdint>
#include <string>

namespace granular::render {

using Rgba = std::array<float, 4>;

enum class ArrowColouring { direction, magnitude };
ArrowColouring parse_colouring(const std::string& name);  // "direction" | "magnitude"

inline constexpr Rgba kBackground{1.0f, 1.0f, 1.0f, 1.0f};
inline constexpr Rgba kInk{0.10f, 0.10f, 0.10f, 1.0f};      // text, box frame
inline constexpr Rgba kOutline{0.30f, 0.30f, 0.30f, 1.0f};  // disk rims

// Hue of the direction angle atan2(qy, qx): +x red, +y yellow-green, -x cyan, -y violet
// (HSV with S = 1, V = 0.9, hue = angle).
Rgba direction_colour(double qx, double qy);
// A dark-blue -> teal -> yellow -> red ramp over t = |q| / max, clamped to [0, 1].
Rgba magnitude_colour(double magnitude, double max_magnitude);
// Species 0 is outlined only (transparent fill); species 1, 2, ... get light fills.
Rgba species_fill(std::int64_t species);

}  // namespace granular::render
