// A hand-made snapshot with a few disks of known momenta, written with h5md::Writer.
// Box L = 10, shear rate 0.1 (large, so that forgetting to subtract rate * y shows),
// Lees-Edwards offset 2, unit masses:
//   0: (3, 5)    d 1.0 species 0, peculiar p = (+1, 0)      -> arrow to the right
//   1: (7, 5)    d 1.4 species 1, peculiar p = (0, +1)      -> arrow up
//   2: (9.7,2.5) d 1.0 species 1, peculiar p = (-0.5, 0)    crosses the right edge
//   3: (5, 9.8)  d 1.0 species 1, at rest in the shear frame; crosses the top edge, so it
//      reappears one box down at (5 - 2, -0.2), near the bottom at x = 3.
// T = (1 + 1 + 0.25) / (2 * 4) = 0.28125.
#pragma once
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "h5md.hpp"

namespace fixture {

inline constexpr double kL = 10, kRate = 0.1, kOffset = 2, kTemperature = 0.28125;
inline const std::vector<double> kPosition{3, 5, 7, 5, 9.7, 2.5, 5, 9.8};
inline const std::vector<double> kPeculiar{1, 0, 0, 1, -0.5, 0, 0, 0};
inline const std::vector<double> kDiameter{1.0, 1.4, 1.0, 1.0};
inline const std::vector<std::int64_t> kSpecies{0, 1, 1, 1};

inline granular::h5md::FileHeader header() {
  granular::h5md::FileHeader h;
  h.config_toml = "[system]\nN = 4\n";
  h.provenance = {{"version", "test"}};
  h.run_numbers = {{"N", 4.0}, {"phi", 0.1}, {"mu", 0.5}};
  h.run_strings = {{"protocol", "sweep"}};
  h.box_length = kL;
  h.particles.diameter = kDiameter;
  h.particles.mass = {1, 1, 1, 1};
  h.particles.species = kSpecies;
  h.particles.id = {0, 1, 2, 3};
  h.series = {{"coordination_number", "1"}};
  return h;
}

// Frame `k` moves every particle by k * shift along x (wrapped) so frames differ.
inline granular::h5md::Frame frame(int k, double shift = 0) {
  granular::h5md::Frame f;
  f.step = 100 * k;
  f.time = k;
  f.strain = 0.1 * k;
  f.shear_rate = kRate;
  f.lees_edwards_offset = kOffset;
  for (std::size_t i = 0; i < 4; ++i) {
    double x = kPosition[2 * i] + k * shift;
    x -= kL * std::floor(x / kL);
    const double y = kPosition[2 * i + 1];
    f.position.push_back(x);
    f.position.push_back(y);
    f.velocity.push_back(kPeculiar[2 * i] + kRate * y);
    f.velocity.push_back(kPeculiar[2 * i + 1]);
    f.angular_velocity.push_back(0);
  }
  return f;
}

// Writes `frames` frames, a coordination-number series and a two-row sweep table
// (frame 0 on the decreasing branch, frame 1 on the increasing one).
inline std::string write(std::string path, int frames = 1, double shift = 0) {
  // ctest -j runs tests in parallel processes: make the file name unique to the test.
  if (const auto* t = ::testing::UnitTest::GetInstance()->current_test_info()) {
    std::string tag = std::string(t->test_suite_name()) + "_" + t->name();
    for (char& c : tag)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    path.insert(path.rfind('.'), "_" + tag);
  }
  std::remove(path.c_str());
  granular::h5md::Writer w(path, header());
  for (int k = 0; k < frames; ++k) {
    w.add_series(100 * k, k, {3.25 + k});
    w.add_frame(frame(k, shift));
  }
  granular::h5md::Table sweep;
  sweep.columns["branch"] = {0, 1};
  sweep.columns["frame"] = {0, 1};
  sweep.columns["shear_rate"] = {kRate, kRate};
  w.set_table("sweep", sweep);
  w.commit();
  return path;
}

}  // namespace fixture
