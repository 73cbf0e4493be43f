// CPU side of the renderer: scaled peculiar momenta, boundary images, what a panel reads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "frame_list.hpp"
#include "panel.hpp"
#include "peculiar_momentum.hpp"
#include "periodic_images.hpp"
#include "render_job.hpp"
#include "snapshot_fixture.hpp"

using namespace granular::render;

TEST(RenderMomentum, SubtractsShearProfileAndScalesByTemperature) {
  // Planted peculiar momenta on top of rate * y e_x, unequal masses.
  const double rate = 0.3;
  const std::vector<double> pos{1, 0.5, 2, 4.0, 3, 7.5};
  const std::vector<double> mass{1, 2, 0.5};
  const std::vector<double> p{0.2, -0.1, -0.4, 0.3, 0.0, 0.25};
  std::vector<double> v;
  for (std::size_t i = 0; i < 3; ++i) {
    v.push_back(p[2 * i] / mass[i] + rate * pos[2 * i + 1]);
    v.push_back(p[2 * i + 1] / mass[i]);
  }
  double sum = 0;
  for (std::size_t i = 0; i < 3; ++i) sum += (p[2 * i] * p[2 * i] + p[2 * i + 1] * p[2 * i + 1]) / mass[i];
  const double T = sum / (2 * 3);
  const auto m = scaled_peculiar_momenta(pos, v, mass, rate);
  EXPECT_NEAR(m.temperature, T, 1e-14);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.q[2 * i], p[2 * i] / std::sqrt(mass[i] * T), 1e-12);
    EXPECT_NEAR(m.q[2 * i + 1], p[2 * i + 1] / std::sqrt(mass[i] * T), 1e-12);
  }
}

TEST(RenderMomentum, SquaredScaledMomentaSumToTwoN) {
  // sum_i |p_i|^2 / (m_i T) = 2 N by the definition of T, whatever the velocities.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  const std::size_t n = 500;
  std::vector<double> pos, v, mass;
  for (std::size_t i = 0; i < n; ++i) {
    pos.push_back(5 * std::abs(g(rng)));
    pos.push_back(5 * std::abs(g(rng)));
    v.push_back(g(rng));
    v.push_back(g(rng));
    mass.push_back(1 + 0.5 * (i % 3));
  }
  const auto m = scaled_peculiar_momenta(pos, v, mass, 0.05);
  double s = 0;
  for (double x : m.q) s += x * x;
  EXPECT_NEAR(s, 2.0 * n, 1e-9 * n);
}

TEST(RenderMomentum, PureShearFlowHasNoArrows) {
  const std::vector<double> pos{1, 2, 3, 4};
  const std::vector<double> v{0.1 * 2, 0, 0.1 * 4, 0};  // exactly v = rate * y e_x
  const auto m = scaled_peculiar_momenta(pos, v, {1, 1}, 0.1);
  EXPECT_EQ(m.temperature, 0.0);
  for (double x : m.q) EXPECT_EQ(x, 0.0);
}

TEST(RenderImages, InteriorDiskHasNoImages) {
  EXPECT_TRUE(boundary_images(5, 5, 0.5, 10, 3).empty());
}

TEST(RenderImages, SideEdgesArePlainPeriodic) {
  auto im = boundary_images(9.8, 5, 0.5, 10, 3);
  ASSERT_EQ(im.size(), 1u);
  EXPECT_NEAR(im[0].x, -0.2, 1e-12);
  EXPECT_NEAR(im[0].y, 5, 1e-12);
}

TEST(RenderImages, TopAndBottomEdgesShiftByTheOffset) {
  // One box down: (x - offset, y - L); one box up: (x + offset, y + L), x wrapped.
  auto down = boundary_images(5, 9.8, 0.5, 10, 3);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_NEAR(down[0].x, 2, 1e-12);
  EXPECT_NEAR(down[0].y, -0.2, 1e-12);
  auto up = boundary_images(8, 0.3, 0.5, 10, 3);  // 8 + 3 = 11 -> 1
  ASSERT_EQ(up.size(), 1u);
  EXPECT_NEAR(up[0].x, 1, 1e-12);
  EXPECT_NEAR(up[0].y, 10.3, 1e-12);
}

TEST(RenderImages, CornerDiskAppearsInAllFourCorners) {
  // Offset 0: the ordinary periodic square; a disk at the corner has 3 more images.
  auto im = boundary_images(0.1, 0.1, 0.5, 10, 0);
  ASSERT_EQ(im.size(), 3u);
  int corners = 0;
  for (const auto& p : im) corners += (std::abs(p.x - 10.1) < 1e-12 || std::abs(p.x - 0.1) < 1e-12) &&
                                      (std::abs(p.y - 10.1) < 1e-12 || std::abs(p.y - 0.1) < 1e-12);
  EXPECT_EQ(corners, 3);
  // With an offset the copy above sits at x + offset: near the top only if within reach.
  auto sheared = boundary_images(0.1, 0.1, 0.5, 10, 5);
  ASSERT_EQ(sheared.size(), 2u);  // the right-edge copy and the copy above at x = 5.1
  bool above = false;
  for (const auto& p : sheared) above |= std::abs(p.x - 5.1) < 1e-12 && std::abs(p.y - 10.1) < 1e-12;
  EXPECT_TRUE(above);
}

TEST(RenderPanel, ReadsFrameMomentaCoordinationAndBranch) {
  const std::string path = fixture::write(::testing::TempDir() + "/render_panel.h5", 2);
  granular::h5md::Reader r(path);
  const Panel p = load_panel(r, 1);
  EXPECT_EQ(p.n, 4u);
  EXPECT_NEAR(p.temperature, fixture::kTemperature, 1e-12);
  const double s = 1 / std::sqrt(fixture::kTemperature);
  EXPECT_NEAR(p.q[0], 1 * s, 1e-12);
  EXPECT_NEAR(p.q[1], 0, 1e-12);
  EXPECT_NEAR(p.q[3], 1 * s, 1e-12);
  EXPECT_NEAR(p.q[4], -0.5 * s, 1e-12);
  EXPECT_NEAR(*p.coordination, 4.25, 1e-12);  // series row at the frame's step 100
  EXPECT_EQ(p.branch, "increasing");
  EXPECT_EQ(load_panel(r, 0).branch, "decreasing");
  EXPECT_DOUBLE_EQ(*p.phi, 0.1);
  EXPECT_DOUBLE_EQ(*p.mu, 0.5);
  const auto lines = panel_caption(p);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find("N = 4"), std::string::npos);
  EXPECT_NE(lines[0].find("phi = 0.1000"), std::string::npos);
  EXPECT_NE(lines[0].find("mu = 0.5"), std::string::npos);
  EXPECT_NE(lines[1].find("rate = 1.000e-01"), std::string::npos);
  EXPECT_NE(lines[1].find("Z = 4.250"), std::string::npos);
  EXPECT_NE(lines[1].find("branch: increasing"), std::string::npos);
}

TEST(RenderPanel, PanelSpecSplitsAtTheLastColon) {
  auto a = parse_panel_spec("runs/a:b.h5:12");
  EXPECT_EQ(a.path, "runs/a:b.h5");
  EXPECT_EQ(a.frame, 12);
  auto b = parse_panel_spec("run.h5");
  EXPECT_EQ(b.path, "run.h5");
  EXPECT_EQ(b.frame, -1);
  EXPECT_EQ(parse_panel_spec("run.h5:-2").frame, -2);
  EXPECT_THROW(parse_panel_spec(":3"), std::invalid_argument);
}

TEST(RenderPanel, ListsFramesWithStrainRateAndBranch) {
  const std::string path = fixture::write(::testing::TempDir() + "/render_list.h5", 3);
  const auto frames = list_frames(granular::h5md::Reader(path));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].step, 200);
  EXPECT_DOUBLE_EQ(frames[1].strain, 0.1);
  EXPECT_DOUBLE_EQ(frames[1].shear_rate, fixture::kRate);
  EXPECT_EQ(frames[0].branch, "decreasing");
  EXPECT_EQ(frames[1].branch, "increasing");
  EXPECT_EQ(frames[2].branch, "");  // not in the sweep table
}
