// Pixels of a rendered hand-made snapshot (snapshot_fixture.hpp), on both backends.
#include <gtest/gtest.h>

#include "render_helpers.hpp"

using namespace granular::render;
using namespace helpers;

namespace {

class RenderPixels : public ::testing::TestWithParam<Backend> {
 protected:
  static constexpr int kW = 320, kH = 380;
  void render(const RenderStyle& style = {}) {
    const std::string path = fixture::write(::testing::TempDir() + "/render_pixels.h5");
    granular::h5md::Reader r(path);
    panel = load_panel(r, 0);
    scene = build_scene({panel}, kW, kH, style);
    Renderer renderer(GetParam());
    ASSERT_EQ(renderer.backend(), GetParam());
    image = renderer.draw(scene);
  }
  std::array<int, 4> at(double x, double y) const { return rgba(image, scene, 0, x, y); }
  // Length of particle i's arrow in box units for the default style.
  double arrow_length(std::size_t i) const { return RenderStyle{}.arrow_scale * std::hypot(panel.q[2 * i], panel.q[2 * i + 1]); }
  Panel panel;
  Scene scene;
  Image image;
};

}  // namespace

TEST_P(RenderPixels, ImageHasTheRequestedSize) {
  render();
  EXPECT_EQ(image.width, kW);
  EXPECT_EQ(image.height, kH);
  EXPECT_EQ(image.rgba.size(), std::size_t(kW) * kH * 4);
}

TEST_P(RenderPixels, ArrowOfParticleMovingPlusXLiesToItsRight) {
  render();
  const double len = arrow_length(0);
  EXPECT_NEAR(len, 0.5 / std::sqrt(fixture::kTemperature), 1e-12);
  const auto red = bytes(direction_colour(1, 0));
  EXPECT_TRUE(near(at(3 + 0.6 * len, 5), red, 2));   // on the shaft, right of the centre
  EXPECT_TRUE(near(at(3 - 0.3, 5), kWhite, 0));      // left of the centre: open disk only
  EXPECT_TRUE(near(at(3 + len + 0.3, 5), kWhite, 0)); // beyond the tip
}

TEST_P(RenderPixels, ArrowPointsAlongThePeculiarMomentumNotTheLabVelocity) {
  // Particle 1 moves (0.5, 1) in the lab frame at y = 5 with rate 0.1: its peculiar
  // momentum is straight up, so its arrow is vertical.
  render();
  const double len = arrow_length(1);
  const auto up = bytes(direction_colour(0, 1));
  const auto fill = bytes(species_fill(1));
  EXPECT_TRUE(near(at(7, 5 + 0.6 * len), up, 2));
  EXPECT_TRUE(near(at(7 + 0.15, 5 + 0.6 * len), fill, 1));  // beside the shaft: disk fill
  EXPECT_TRUE(near(at(7 + 0.3, 5 - 0.3), fill, 1));
}

TEST_P(RenderPixels, BackgroundIsUntouchedWhereNoParticleIs) {
  render();
  // The empty patch x in [4, 6], y in [1, 3.5] of the box, and the image margin.
  const ImagePoint a = to_image(scene, 0, 4, 3.5), b = to_image(scene, 0, 6, 1);
  int touched = 0;
  for (int r = int(a.row); r < int(b.row); ++r)
    for (int c = int(a.column); c < int(b.column); ++c) touched += !near([&] {
                                                                      auto p = image.at(c, r);
                                                                      return std::array<int, 4>{p[0], p[1], p[2], p[3]};
                                                                    }(), kWhite, 0);
  EXPECT_EQ(touched, 0);
  const auto corner = image.at(0, kH - 1);
  EXPECT_EQ(corner[0] + corner[1] + corner[2], 3 * 255);
}

TEST_P(RenderPixels, DiskAcrossThePeriodicEdgeAppearsOnBothSides) {
  render();
  const auto fill = bytes(species_fill(1));
  EXPECT_TRUE(near(at(9.9, 2.5), fill, 1));  // particle 2 at x = 9.7 ...
  EXPECT_TRUE(near(at(0.1, 2.5), fill, 1));  // ... and its image at x = -0.3
}

TEST_P(RenderPixels, DiskAcrossTheShearedEdgeAppearsShiftedByTheOffset) {
  render();
  const auto fill = bytes(species_fill(1));
  EXPECT_TRUE(near(at(5, 9.9), fill, 1));                    // particle 3 at (5, 9.8)
  EXPECT_TRUE(near(at(5 - fixture::kOffset, 0.1), fill, 1)); // image one box down at x - offset
  EXPECT_TRUE(near(at(5, 0.1), kWhite, 0));                  // not straight below
}

TEST_P(RenderPixels, MagnitudeColouringFollowsTheColourBar) {
  RenderStyle style;
  style.colouring = ArrowColouring::magnitude;
  render(style);
  const double q0 = 1 / std::sqrt(fixture::kTemperature);
  EXPECT_TRUE(near(at(3 + 0.6 * arrow_length(0), 5), bytes(magnitude_colour(q0, style.max_magnitude)), 2));
  EXPECT_TRUE(near(at(7, 5 + 0.6 * arrow_length(1)), bytes(magnitude_colour(q0, style.max_magnitude)), 2));
}

TEST_P(RenderPixels, LabelsAreWrittenAboveTheBox) {
  render();
  const int box_top = scene.height - (scene.panels[0].box.y + scene.panels[0].box.h);
  int ink = 0;
  for (int r = 0; r < box_top - 2; ++r)
    for (int c = 0; c < kW; ++c) ink += image.at(c, r)[0] < 60;
  // The three caption lines of the fixture light several hundred font pixels.
  EXPECT_GT(ink, 300);
}

TEST_P(RenderPixels, TwoPanelsSideBySide) {
  const std::string a = fixture::write(::testing::TempDir() + "/render_panel_a.h5", 1);
  const std::string b = fixture::write(::testing::TempDir() + "/render_panel_b.h5", 2, 2.5);
  granular::h5md::Reader ra(a), rb(b);
  const Panel pa = load_panel(ra, 0), pb = load_panel(rb, 1);  // b: everything moved by +2.5 in x
  const Scene s = build_scene({pa, pb}, 640, 380, {});
  const Image img = Renderer(GetParam()).draw(s);
  ASSERT_EQ(s.panels.size(), 2u);
  EXPECT_LE(s.panels[0].box.x + s.panels[0].box.w, 320);
  EXPECT_GE(s.panels[1].box.x, 320);
  const auto fill = bytes(species_fill(1));
  // Particle 1 sits at x = 7 in (a) and at x = 9.5 in (b).
  EXPECT_TRUE(near(rgba(img, s, 0, 7 + 0.3, 5 - 0.3), fill, 1));
  EXPECT_TRUE(near(rgba(img, s, 1, 7 + 0.3, 5 - 0.3), kWhite, 0));
  EXPECT_TRUE(near(rgba(img, s, 1, 9.5 + 0.3, 5 - 0.3), fill, 1));
  EXPECT_TRUE(near(rgba(img, s, 0, 9.5 + 0.3, 5 - 0.3), kWhite, 0));
}

INSTANTIATE_TEST_SUITE_P(Backends, RenderPixels, ::testing::Values(Backend::osmesa, Backend::egl),
                         [](const auto& info) { return backend_name(info.param); });

TEST(RenderBackend, EnvironmentVariablePicksTheBackend) {
  ::setenv(kBackendEnv, "egl", 1);
  EXPECT_EQ(default_backend(), Backend::egl);
  {
    Renderer r(default_backend());
    EXPECT_EQ(r.backend(), Backend::egl);
    EXPECT_FALSE(r.gl_renderer().empty());
  }
  ::setenv(kBackendEnv, "osmesa", 1);
  EXPECT_EQ(default_backend(), Backend::osmesa);
  ::setenv(kBackendEnv, "vulkan", 1);
  EXPECT_THROW(default_backend(), std::invalid_argument);
  ::unsetenv(kBackendEnv);
  EXPECT_EQ(default_backend(), Backend::osmesa);
}

TEST(RenderBackend, BothBackendsDrawTheSameImage) {
  const std::string path = fixture::write(::testing::TempDir() + "/render_backends.h5");
  granular::h5md::Reader r(path);
  const Scene s = build_scene({load_panel(r, 0)}, 200, 240, {});
  const Image a = Renderer(Backend::osmesa).draw(s), b = Renderer(Backend::egl).draw(s);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  int worst = 0;
  for (std::size_t k = 0; k < a.rgba.size(); ++k) worst = std::max(worst, std::abs(int(a.rgba[k]) - int(b.rgba[k])));
  EXPECT_LE(worst, 2);
}
