#include "font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace granular::render {

const std::string& font_path() {
  static const std::string path = GRANULAR_FONT_FILE;
  return path;
}

namespace {
struct Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  Face() {
    if (FT_Init_FreeType(&library)) throw std::runtime_error("FreeType: cannot initialise");
    if (FT_New_Face(library, font_path().c_str(), 0, &face))
      throw std::runtime_error("FreeType: cannot load the font " + font_path() + " (Debian package fonts-dejavu-core)");
  }
  ~Face() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};
Face& face() {
  static Face f;  // loaded once; FreeType faces are not shared between threads, hence the lock
  return f;
}
std::mutex g_lock;
}  // namespace

std::vector<FontPixel> text_pixels(const std::string& text, int scale) {
  std::lock_guard<std::mutex> hold(g_lock);
  FT_Face f = face().face;
  const int em = 10 * scale;
  if (FT_Set_Pixel_Sizes(f, 0, FT_UInt(em))) throw std::runtime_error("FreeType: cannot set the size");
  // The baseline sits one pixel per scale above the cell's bottom: descenders use that row.
  const int baseline = kCellHeight * scale - scale;
  std::vector<FontPixel> out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    // The labels are ASCII (captions, numbers); another byte draws as '?'.
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const FT_ULong code = c >= 32 && c < 127 ? c : '?';
    if (FT_Load_Char(f, code, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot g = f->glyph;
    const int x0 = int(i) * kCellWidth * scale + g->bitmap_left, y0 = baseline - g->bitmap_top;
    for (unsigned r = 0; r < g->bitmap.rows; ++r)
      for (unsigned col = 0; col < g->bitmap.width; ++col) {
        const unsigned char v = g->bitmap.buffer[r * g->bitmap.pitch + col];
        if (v) out.push_back({x0 + int(col), y0 + int(r), v / 255.0f});
      }
  }
  return out;
}

}  // namespace granular::render
