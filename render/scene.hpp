// The picture as lists of instances, built on the CPU and drawn by the renderer:
// disks and arrows in box units (one list per panel), labels, frames and the legend in
// pixels. Pixel rectangles use OpenGL's origin (bottom-left).
#pragma once
#include <vector>

#include "colour.hpp"
#include "panel.hpp"

namespace granular::render {

struct RenderStyle {
  ArrowColouring colouring = ArrowColouring::direction;
  // Arrow length in box units (sigma_0) per unit of |p_i| / sqrt(m_i T).
  double arrow_scale = 0.5;
  // |q| at the top of the colour bar (magnitude colouring); larger values saturate.
  double max_magnitude = 3.0;
};

struct PixelRect {
  int x = 0, y = 0, w = 0, h = 0;  // bottom-left origin
};

struct Disk {
  float x, y, radius;
  Rgba fill;
};
struct Arrow {
  float x, y, dx, dy;  // tail and vector
  Rgba colour;
};
struct Rect {
  float x, y, w, h;
  Rgba colour;
};

struct PanelScene {
  PixelRect box;          // where the box [0, L)^2 lands in the image
  double box_length = 0;
  std::vector<Disk> disks;    // box units, periodic images included
  std::vector<Arrow> arrows;  // box units, periodic images included
};

struct Scene {
  int width = 0, height = 0;
  std::vector<PanelScene> panels;
  std::vector<Rect> rects;          // pixels: text, box frames, colour bar
  std::vector<Arrow> legend_arrows; // pixels
  // Arrow proportions in pixels (same for every panel, so arrows compare across panels).
  float shaft_half_width_px = 1, head_half_width_px = 2.5f, head_length_px = 6;
};

// Lays out the panels side by side (width / panels each) and fills the instance lists.
// Throws std::invalid_argument if the image is too small for a box.
Scene build_scene(const std::vector<Panel>& panels, int width, int height, const RenderStyle& style);

// Where a point of panel `k` in box units lands in the final image (column, row from the
// top), pixel centres at half-integers. For tests and for anyone annotating the PNG.
struct ImagePoint {
  double column = 0, row = 0;
};
ImagePoint to_image(const Scene& s, std::size_t panel, double x, double y);

}  // namespace granular::render
