// The fixture drawn at 200 x 240 against a stored golden image, with a small per-pixel
// tolerance (llvmpipe versions may round a few edge pixels differently).
// Regenerate after an intended change of the picture with GRANULAR_UPDATE_GOLDEN=1.
#include <gtest/gtest.h>

#include <cstdlib>

#include "render_helpers.hpp"

using namespace granular::render;

namespace {
const std::string kGolden = std::string(GRANULAR_RENDER_TEST_DATA) + "/fixture_200x240.png";

Image draw_fixture(Backend b) {
  const std::string path = fixture::write(::testing::TempDir() + "/render_golden.h5");
  granular::h5md::Reader r(path);
  return Renderer(b).draw(build_scene({load_panel(r, 0)}, 200, 240, {}));
}
}  // namespace

class RenderGolden : public ::testing::TestWithParam<Backend> {};

TEST_P(RenderGolden, MatchesStoredImage) {
  const Image got = draw_fixture(GetParam());
  if (const char* u = std::getenv("GRANULAR_UPDATE_GOLDEN"); u && std::string(u) == "1" && GetParam() == Backend::osmesa)
    write_png(kGolden, got);
  const Image want = read_png(kGolden);
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  // A pixel differs when some channel is off by more than 8 levels; allow 0.05% of them
  // (24 pixels: one missing arrow is ~40) and half a level on average.
  std::size_t differ = 0;
  double total = 0;
  for (std::size_t p = 0; p < got.rgba.size(); p += 4) {
    int worst = 0;
    for (int k = 0; k < 4; ++k) {
      const int d = std::abs(int(got.rgba[p + k]) - int(want.rgba[p + k]));
      worst = std::max(worst, d);
      total += d;
    }
    differ += worst > 8;
  }
  const std::size_t pixels = got.rgba.size() / 4;
  EXPECT_LE(differ, pixels / 2000) << differ << " of " << pixels << " pixels differ";
  EXPECT_LT(total / double(got.rgba.size()), 0.5);
}

INSTANTIATE_TEST_SUITE_P(Backends, RenderGolden, ::testing::Values(Backend::osmesa, Backend::egl),
                         [](const auto& info) { return backend_name(info.param); });
