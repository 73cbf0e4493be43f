#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "font.hpp"
#include "periodic_images.hpp"

namespace granular::render {

namespace {

constexpr int kCaptionLines = 3, kLegendLines = 3;

// Text is laid out from the top of the image (rows grow downwards) and converted to
// OpenGL's bottom-left origin here.
// The text sits on the white margin: each pixel is the ink blended into white by coverage.
void add_text(Scene& s, const std::string& text, int left, int top, int scale, Rgba colour) {
  for (const auto& px : text_pixels(text, scale)) {
    Rgba c = colour;
    for (int k = 0; k < 3; ++k) c[k] = kBackground[k] + (colour[k] - kBackground[k]) * px.coverage;
    s.rects.push_back({float(left + px.column), float(s.height - top - px.row - 1), 1.0f, 1.0f, c});
  }
}

void add_frame(Scene& s, const PixelRect& b, int t) {
  s.rects.push_back({float(b.x - t), float(b.y - t), float(t), float(b.h + 2 * t), kInk});
  s.rects.push_back({float(b.x + b.w), float(b.y - t), float(t), float(b.h + 2 * t), kInk});
  s.rects.push_back({float(b.x), float(b.y - t), float(b.w), float(t), kInk});
  s.rects.push_back({float(b.x), float(b.y + b.h), float(b.w), float(t), kInk});
}

Rgba arrow_colour(double qx, double qy, const RenderStyle& style) {
  return style.colouring == ArrowColouring::direction ? direction_colour(qx, qy)
                                                      : magnitude_colour(std::hypot(qx, qy), style.max_magnitude);
}

// The two lines of legend text, right of the colour key.
std::vector<std::string> legend_text(const RenderStyle& style) {
  char ref[96];
  std::snprintf(ref, sizeof ref, "arrow for |p|/sqrt(mT) = 1 (%g sigma_0):", style.arrow_scale);
  return {style.colouring == ArrowColouring::direction ? "colour: direction of p/sqrt(mT)" : "colour: |p|/sqrt(mT)", ref};
}

// The legend under a box: colour key (rosette of directions or colour bar) and the
// reference arrow of |p|/sqrt(mT) = 1, so the arrow scale can be read off the image.
void add_legend(Scene& s, const PixelRect& box, double px_per_unit, int top, int scale,
                const RenderStyle& style) {
  const int line = (kCellHeight + 1) * scale;
  const int height = kLegendLines * line;
  int text_left = box.x;
  if (style.colouring == ArrowColouring::direction) {
    const float r = 0.5f * float(height);
    const float cx = float(box.x) + r, cy = float(s.height - top) - r;
    for (int k = 0; k < 12; ++k) {
      const double a = 2 * std::numbers::pi * k / 12.0;
      const float dx = 0.9f * r * float(std::cos(a)), dy = 0.9f * r * float(std::sin(a));
      s.legend_arrows.push_back({cx, cy, dx, dy, direction_colour(std::cos(a), std::sin(a))});
    }
    text_left = box.x + height + 2 * kCellWidth * scale;
    add_text(s, legend_text(style)[0], text_left, top, scale, kInk);
  } else {
    const int bar_w = 10 * kCellWidth * scale, bar_h = kCellHeight * scale;
    for (int i = 0; i < bar_w; ++i)
      s.rects.push_back({float(box.x + i), float(s.height - top - bar_h), 1.0f, float(bar_h),
                         magnitude_colour((i + 0.5) / bar_w * style.max_magnitude, style.max_magnitude)});
    for (int v = 0; v <= int(std::floor(style.max_magnitude)); ++v) {
      const int x = box.x + int(std::lround(v / style.max_magnitude * bar_w));
      s.rects.push_back({float(x), float(s.height - top - bar_h - scale), float(std::max(1, scale / 2)),
                         float(scale), kInk});
      add_text(s, std::to_string(v), x - kGlyphWidth * scale / 2, top + bar_h + 2 * scale, scale, kInk);
    }
    text_left = box.x + bar_w + 2 * kCellWidth * scale;
    add_text(s, legend_text(style)[0], text_left, top, scale, kInk);
  }
  add_text(s, legend_text(style)[1], text_left, top + line, scale, kInk);
  const float len = float(style.arrow_scale * px_per_unit);
  s.legend_arrows.push_back({float(text_left), float(s.height - top - 2 * line - line / 2), len, 0.0f, kInk});
}

}  // namespace

Scene build_scene(const std::vector<Panel>& panels, int width, int height, const RenderStyle& style) {
  if (panels.empty()) throw std::invalid_argument("render: nothing to draw (no panel)");
  if (width < 16 || height < 16) throw std::invalid_argument("render: image must be at least 16 x 16 pixels");
  if (!(style.arrow_scale > 0)) throw std::invalid_argument("render: arrow scale must be positive");
  if (!(style.max_magnitude > 0)) throw std::invalid_argument("render: max magnitude must be positive");
  Scene s;
  s.width = width;
  s.height = height;
  const int np = int(panels.size());
  const int pw = width / np;
  const int margin = std::max(4, int(std::lround(0.02 * std::min(pw, height))));
  std::size_t longest = 0;
  std::vector<std::vector<std::string>> captions;
  for (const auto& p : panels) {
    captions.push_back(panel_caption(p));
    for (const auto& l : captions.back()) longest = std::max(longest, l.size());
  }
  // The legend text starts right of its colour key: 7 characters for the rosette, 12 for
  // the colour bar (10 characters wide) and the gap.
  const std::size_t key = style.colouring == ArrowColouring::direction ? 7 : 12;
  for (const auto& l : legend_text(style)) longest = std::max(longest, l.size() + key);
  // Text starts at the box's left edge and must end inside the panel; the box side
  // depends on the text height, so shrink the text until both fit.
  int scale = std::max(1, std::min(pw, height) / 300), side = 0;
  for (;; --scale) {
    const int line = (kCellHeight + 1) * scale;
    side = std::min(pw - 2 * margin, height - 3 * margin - (kCaptionLines + kLegendLines) * line);
    const int left = (pw - side) / 2;
    if (scale == 1 || left + int(longest) * kCellWidth * scale <= pw - margin / 2) break;
  }
  const int line = (kCellHeight + 1) * scale;
  const int caption_h = kCaptionLines * line;
  if (side < 8) throw std::invalid_argument("render: image too small for the box and its labels");
  const int frame_t = std::max(1, scale / 2);

  const double ppu0 = side / panels.front().box_length;  // pixels per box unit
  s.shaft_half_width_px = float(std::max(0.6, 0.035 * ppu0));
  s.head_half_width_px = 2.6f * s.shaft_half_width_px;
  s.head_length_px = 2.2f * s.head_half_width_px;

  for (int k = 0; k < np; ++k) {
    const Panel& p = panels[std::size_t(k)];
    if (!(p.box_length > 0)) throw std::invalid_argument("render: box length must be positive");
    PanelScene ps;
    ps.box_length = p.box_length;
    const int box_top = margin + caption_h + margin / 2;
    ps.box = {k * pw + (pw - side) / 2, height - box_top - side, side, side};
    const double L = p.box_length, ppu = side / L;
    const double pad = 2.0 / ppu, head = s.head_half_width_px / ppu;
    const std::size_t n = p.diameter.size();
    ps.disks.reserve(n + n / 8);
    ps.arrows.reserve(n + n / 8);
    for (std::size_t i = 0; i < n; ++i) {
      const double x = p.position[2 * i], y = p.position[2 * i + 1], r = 0.5 * p.diameter[i];
      const double qx = p.q[2 * i], qy = p.q[2 * i + 1];
      const float dx = float(style.arrow_scale * qx), dy = float(style.arrow_scale * qy);
      const Rgba fill = species_fill(p.species[i]);
      const Rgba colour = arrow_colour(qx, qy, style);
      ps.disks.push_back({float(x), float(y), float(r), fill});
      ps.arrows.push_back({float(x), float(y), dx, dy, colour});
      // Disk and arrow are one picture: copy both wherever either crosses an edge.
      const double extent = std::max(r, std::hypot(dx, dy) + head) + pad;
      for (const Point& im : boundary_images(x, y, extent, L, p.lees_edwards_offset)) {
        ps.disks.push_back({float(im.x), float(im.y), float(r), fill});
        ps.arrows.push_back({float(im.x), float(im.y), dx, dy, colour});
      }
    }
    add_frame(s, ps.box, frame_t);
    for (int l = 0; l < kCaptionLines; ++l)
      add_text(s, captions[std::size_t(k)][std::size_t(l)], ps.box.x, margin + l * line, scale, kInk);
    add_legend(s, ps.box, ppu, box_top + side + margin / 2 + frame_t, scale, style);
    s.panels.push_back(std::move(ps));
  }
  return s;
}

ImagePoint to_image(const Scene& s, std::size_t panel, double x, double y) {
  const PanelScene& p = s.panels.at(panel);
  const double ppu = p.box.w / p.box_length;
  return {p.box.x + x * ppu, s.height - (p.box.y + y * ppu)};
}

}  // namespace granular::render
