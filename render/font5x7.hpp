// A built-in 5x7 bitmap font for the labels on the image (no font library needed).
// Each glyph sits in a 6x8 cell (one column and one row of spacing).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace granular::render {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kCellWidth = 6, kCellHeight = 8;

// Rows top to bottom; bit 4 is the leftmost column. Characters without a glyph draw as '?'.
const std::array<std::uint8_t, kGlyphHeight>& glyph(char c);

// One lit font pixel, in cell units from the top-left corner of the string.
struct FontPixel {
  int column = 0, row = 0;
};
std::vector<FontPixel> text_pixels(const std::string& text);
inline int text_width_cells(const std::string& text) { return int(text.size()) * kCellWidth; }

}  // namespace granular::render
