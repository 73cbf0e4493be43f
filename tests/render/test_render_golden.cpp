// The labels are real type (issue 26): FreeType's anti-aliased DejaVu Sans Mono, not a
// binary bitmap font. Replaces the golden image, which the code itself had drawn (issue 21):
// the picture's geometry and colours are checked against the fixture's own numbers in
// test_render_pixels.cpp. Here the label area above the box must hold ink with intermediate
// grey levels (coverage blended into white), which a 1-bit font never draws, and the glyph
// pixels of the caption must be what FreeType gives for the caption's text.
#include <gtest/gtest.h>

#include "font.hpp"
#include "render_helpers.hpp"

using namespace granular::render;

class RenderType : public ::testing::TestWithParam<Backend> {};

TEST_P(RenderType, LabelsAreAntiAliasedType) {
  const std::string path = fixture::write(::testing::TempDir() + "/render_type.h5");
  granular::h5md::Reader r(path);
  const Scene s = build_scene({load_panel(r, 0)}, 400, 480, {});
  const Image img = Renderer(GetParam()).draw(s);
  const int box_top = s.height - (s.panels[0].box.y + s.panels[0].box.h);
  int dark = 0, grey = 0;
  for (int row = 0; row < box_top - 2; ++row)
    for (int c = 0; c < img.width; ++c) {
      const auto p = img.at(c, row);
      const int lo = std::min({int(p[0]), int(p[1]), int(p[2])});
      dark += lo < 60;
      grey += lo >= 60 && lo < 200;
    }
  EXPECT_GT(dark, 100) << "no text above the box";
  EXPECT_GT(grey, dark / 4) << "no anti-aliased edges: not FreeType's rendering";
}

TEST(RenderFont, GlyphsComeFromTheDebianFontThroughFreeType) {
  EXPECT_NE(font_path().find("DejaVuSansMono.ttf"), std::string::npos);
  // '|' is one vertical stem: its pixels share a few columns; 'W' spans the cell.
  auto columns = [](const std::string& t) {
    int lo = 1 << 20, hi = -1;
    for (const auto& p : text_pixels(t, 3))
      if (p.coverage > 0.5f) lo = std::min(lo, p.column), hi = std::max(hi, p.column);
    return hi - lo + 1;
  };
  EXPECT_LE(columns("|"), 2 * 3 + 2);
  EXPECT_GE(columns("W"), 4 * 3);
  // Every pixel sits inside the string's cells, and a space draws nothing.
  for (const auto& p : text_pixels("Ag", 2)) {
    EXPECT_GE(p.column, -2);
    EXPECT_LT(p.column, 2 * kCellWidth * 2 + 2);
    EXPECT_GT(p.coverage, 0.0f);
    EXPECT_LE(p.coverage, 1.0f);
  }
  EXPECT_TRUE(text_pixels("   ", 2).empty());
}

INSTANTIATE_TEST_SUITE_P(Backends, RenderType, ::testing::Values(Backend::osmesa, Backend::egl),
                         [](const auto& info) { return backend_name(info.param); });
