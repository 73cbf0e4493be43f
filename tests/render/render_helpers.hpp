// Shared by the pixel tests: render the fixture through the library and look at pixels.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "panel.hpp"
#include "renderer.hpp"
#include "snapshot_fixture.hpp"

namespace helpers {

using namespace granular::render;

inline std::array<int, 4> rgba(const Image& img, const Scene& s, std::size_t panel, double x, double y) {
  const ImagePoint p = to_image(s, panel, x, y);
  const auto c = img.at(int(std::floor(p.column)), int(std::floor(p.row)));
  return {c[0], c[1], c[2], c[3]};
}

inline std::array<int, 4> bytes(const Rgba& c) {
  return {int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)), int(std::lround(c[2] * 255)), 255};
}

// Every channel within `tol` of the expected colour.
inline ::testing::AssertionResult near(const std::array<int, 4>& got, const std::array<int, 4>& want, int tol) {
  for (int k = 0; k < 4; ++k)
    if (std::abs(got[k] - want[k]) > tol)
      return ::testing::AssertionFailure() << "got (" << got[0] << "," << got[1] << "," << got[2] << ","
                                           << got[3] << ") want (" << want[0] << "," << want[1] << ","
                                           << want[2] << "," << want[3] << ") +- " << tol;
  return ::testing::AssertionSuccess();
}

inline const std::array<int, 4> kWhite{255, 255, 255, 255};

}  // namespace helpers
