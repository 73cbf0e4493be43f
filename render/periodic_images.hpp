// The copies of a disk (or of its arrow) that are visible in the box [0, L)^2 under the
// Lees-Edwards boundary: the image one box up is shifted by +offset in x,
//   (x, y) -> (x + a L + b offset, y + b L),  a, b in {-1, 0, 1},
// with x wrapped periodically. A shape of extent R around (x, y) that crosses an edge
// is drawn again where it re-enters the box.
#pragma once
#include <vector>

namespace granular::render {

struct Point {
  double x = 0, y = 0;
};

// The images other than (x, y) itself whose disk of radius `extent` overlaps the box.
std::vector<Point> boundary_images(double x, double y, double extent, double box_length,
                                   double lees_edwards_offset);

}  // namespace granular::render
