// Square periodic box with Lees-Edwards boundaries (MODEL.md section 3).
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
  void minimum_image(double& dx, double& dy) const {
    const double half = 0.5 * length;
    if (dy > half) {
      dy -= length;
      dx -= offset;
    } else if (dy < -half) {
      dy += length;
      dx += offset;
    }
    dx -= length * std::nearbyint(dx / length);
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
