// Square periodic box with Lees-Edwards boundaries (docs/MODEL.md section 3).
// Flow along x, gradient along y. The periodic image one box above is displaced by
// +offset along x and moves with velocity shear_rate * L relative to the primary cell.
#pragma once
#include <cmath>

namespace granular {

struct LeesEdwardsBox {
  double length = 1.0;  // L, side of the square box
  double offset = 0.0;  // Delta in [0, L)

  // Minimum-image separation r_i - r_j, in place. Crossing the y boundary shifts x by the
  // offset. With this dy, the lab velocity difference to the nearest image of j is
  // (u_i - u_j) + shear_rate * dy e_x for peculiar velocities u (section 3).
  // Branch-free (the hot pair loop calls it for every pair): valid for |dy| < 1.5 L and
  // |dx| < 2^50 L, which wrapped positions always satisfy.
  void minimum_image(double& dx, double& dy) const {
    const double inv = 1.0 / length;  // hoisted out of the pair loop by the compiler
    const double sy = round_to_int(dy * inv);
    dy -= sy * length;
    dx -= sy * offset;
    dx -= length * round_to_int(dx * inv);
  }

  // Round to the nearest integer by the 1.5 * 2^52 trick: exact for |v| < 2^51 in the default
  // rounding mode, with no call and no branch (std::nearbyint is a libm call on baseline x86-64);
  // IEEE arithmetic (no -ffast-math) keeps the compiler from folding it away.
  static double round_to_int(double v) {
    constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
    return (v + kMagic) - kMagic;
  }

  // Wrap after a small move (less than one box in each direction): the integrators' hot path.
  void wrap_small(double& x, double& y) const {
    if (y >= length) {
      y -= length;
      x -= offset;
    } else if (y < 0.0) {
      y += length;
      x += offset;
    }
    if (x >= length) x -= length;
    if (x < 0.0) x += length;
    if (x >= length) x -= length;  // x -= offset can need a second turn
    if (!(y >= 0.0 && y < length && x >= 0.0 && x < length)) wrap(x, y);
  }

  // Wrap a position into the primary cell [0, L)^2. Leaving through the top re-enters at the
  // bottom with x -= offset; the peculiar velocity is unchanged (it is frame-independent).
  void wrap(double& x, double& y) const {
    if (y >= length) {
      const double n = std::floor(y / length);
      y -= n * length;
      x -= n * offset;
    } else if (y < 0.0) {
      const double n = std::floor(y / length);  // negative
      y -= n * length;
      x -= n * offset;
    }
    // Round-off at the edge: y - n L can round to exactly L (y a hair below 0), which is
    // y = 0 one image further down, so that image's x shift applies too.
    if (y >= length) {
      y = 0.0;
      x -= offset;
    }
    x -= length * std::floor(x / length);
    if (x >= length) x = 0.0;
  }

  // Advance the offset by a strain increment (affine shear of the images).
  void shear_by(double strain_increment) {
    offset += strain_increment * length;
    offset -= length * std::floor(offset / length);
    if (offset >= length) offset = 0.0;
  }

  double area() const { return length * length; }

};

}  // namespace granular
