// The labels' type: DejaVu Sans Mono (Debian's fonts-dejavu-core) rasterised by FreeType,
// headless. The face is monospaced, so the layout keeps one cell per character: at text
// scale s a cell is 6 s x 8 s pixels and the glyphs are drawn at 10 s pixels to the em
// (DejaVu Sans Mono advances 0.602 em, caps are 0.73 em high).
#pragma once
#include <string>
#include <vector>

namespace granular::render {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kCellWidth = 6, kCellHeight = 8;

// The font file (set at build time); throws std::runtime_error when FreeType cannot load it.
const std::string& font_path();

// One pixel of the string's anti-aliased rendering: its place in pixels from the top-left
// corner of the string's first cell, and the glyph's coverage in (0, 1].
struct FontPixel {
  int column = 0, row = 0;
  float coverage = 1;
};
std::vector<FontPixel> text_pixels(const std::string& text, int scale);
inline int text_width_cells(const std::string& text) { return int(text.size()) * kCellWidth; }

}  // namespace granular::render
