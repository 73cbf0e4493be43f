#include "figures/canvas.hpp"

#include <plstream.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace granular::figures {

std::string device_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return "pngcairo";
  if (ext == ".pdf") return "pdfcairo";
  if (ext == ".svg") return "svgcairo";
  throw std::invalid_argument("figure file '" + path + "': the extension must be .png, .pdf or .svg");
}

namespace {
// cmap0: 0 background (white), 1 foreground (black), then well separated colours.
constexpr int kPalette[][3] = {{255, 255, 255}, {0, 0, 0},     {31, 119, 180}, {214, 39, 40},  {44, 160, 44},
                               {148, 103, 189}, {255, 127, 14}, {140, 86, 75},  {227, 119, 194}, {23, 190, 207},
                               {127, 127, 127}, {188, 189, 34}, {0, 0, 128},    {128, 0, 0},    {0, 100, 0},
                               {200, 200, 200}};
}  // namespace

Canvas::Canvas(const std::string& path, FigureSize size, int panels_x, int panels_y) : pls_(std::make_unique<plstream>()) {
  if (size.width < 16 || size.height < 16) throw std::invalid_argument("figure size must be at least 16 x 16");
  pls_->sdev(device_for(path).c_str());
  pls_->sfnam(path.c_str());
  // The cairo devices take the page size in pixels (PNG) or points (PDF, SVG); 0 dpi keeps the default.
  pls_->spage(0, 0, size.width, size.height, 0, 0);
  pls_->scmap0n(16);
  for (int i = 0; i < 16; ++i) pls_->scol0(i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
  pls_->ssub(panels_x, panels_y);
  pls_->init();
  // Characters scale with the page's smaller side, so small previews stay legible.
  const double scale = std::clamp(std::min(size.width / double(panels_x), size.height / double(panels_y)) / 500.0, 0.6, 1.2);
  pls_->schr(0, scale);
  pls_->ssym(0, scale);
}

Canvas::~Canvas() = default;  // plstream's destructor ends the page and closes the file

int Canvas::colour(std::size_t k) { return 2 + int(k % 12); }
int Canvas::symbol(std::size_t k) { return int(k % 8); }

const char* Canvas::glyph(int symbol) {
  // Unicode markers, drawn by plstring so the plot and its legend use the same glyph.
  static constexpr const char* kGlyphs[] = {"●", "■", "▲", "◆", "○", "□", "△", "◇"};
  return kGlyphs[std::clamp(symbol, 0, 7)];
}

double Canvas::tx(double x) const { return x_.log ? std::log10(x) : x; }
double Canvas::ty(double y) const { return y_.log ? std::log10(y) : y; }

void Canvas::panel(const Axis& x, const Axis& y, const std::string& title) {
  x_ = x;
  y_ = y;
  pls_->col0(1);
  pls_->width(1);
  pls_->lsty(1);
  pls_->adv(0);
  pls_->vsta();
  pls_->wind(tx(x.min), tx(x.max), ty(y.min), ty(y.max));
  redraw_box();
  pls_->lab(x.label.c_str(), y.label.c_str(), title.c_str());
}

void Canvas::redraw_box() {
  pls_->col0(1);
  pls_->lsty(1);
  pls_->width(1);
  const std::string xo = x_.log ? "bcnstl" : "bcnst", yo = y_.log ? "bcnstvl" : "bcnstv";
  pls_->box(xo.c_str(), 0, 0, yo.c_str(), 0, 0);
  // PLplot numbers a log axis at decades only; an axis spanning less than about two decades
  // also gets 2 x and 5 x the decade, so that it can be read.
  auto minor_labels = [&](const Axis& a, bool vertical) {
    if (!a.log) return;
    const double l0 = std::log10(a.min), l1 = std::log10(a.max);
    if (!(l1 > l0) || l1 - l0 > 2.0) return;
    for (int d = static_cast<int>(std::floor(l0)); d <= static_cast<int>(std::ceil(l1)); ++d)
      for (double m : {2.0, 5.0}) {
        const double v = m * std::pow(10.0, d), pos = (std::log10(v) - l0) / (l1 - l0);
        if (pos < 0.02 || pos > 0.98) continue;
        const std::string text = fmt::format("{:g}", v);
        if (vertical)
          pls_->mtex("lv", 0.5, pos, 1.0, text.c_str());
        else
          pls_->mtex("b", 1.5, pos, 0.5, text.c_str());
      }
  };
  minor_labels(x_, false);
  minor_labels(y_, true);
}

void Canvas::points(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err,
                    int colour, int symbol) {
  std::vector<double> px, py, bx, lo, hi;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if ((x_.log && x[i] <= 0) || (y_.log && y[i] <= 0)) continue;
    px.push_back(tx(x[i]));
    py.push_back(ty(y[i]));
    const double e = i < y_err.size() && std::isfinite(y_err[i]) ? y_err[i] : 0.0;
    if (e > 0) {
      // On a log axis a bar reaching zero or below is clipped at a tenth of the value.
      const double low = y_.log ? std::max(y[i] - e, 0.1 * y[i]) : y[i] - e;
      bx.push_back(px.back());
      lo.push_back(ty(low));
      hi.push_back(ty(y[i] + e));
    }
  }
  pls_->col0(colour);
  pls_->width(1);
  pls_->lsty(1);
  if (!bx.empty()) pls_->erry(int(bx.size()), bx.data(), lo.data(), hi.data());
  if (!px.empty()) pls_->string(int(px.size()), px.data(), py.data(), glyph(symbol));
}

void Canvas::line(const std::vector<double>& x, const std::vector<double>& y, int colour, int style, double width) {
  std::vector<double> px, py;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || (x_.log && x[i] <= 0) || (y_.log && y[i] <= 0)) continue;
    px.push_back(tx(x[i]));
    py.push_back(ty(y[i]));
  }
  if (px.size() < 2) return;
  pls_->col0(colour);
  pls_->lsty(std::clamp(style, 1, 8));
  pls_->width(width);
  pls_->line(int(px.size()), px.data(), py.data());
  pls_->lsty(1);
  pls_->width(1);
}

void Canvas::text(double x, double y, const std::string& s, int colour, double justify) {
  pls_->col0(colour);
  pls_->ptex(tx(x), ty(y), 1, 0, justify, s.c_str());
}

void Canvas::legend(const std::vector<LegendEntry>& entries, bool right, bool top) {
  if (entries.empty()) return;
  const int n = int(entries.size());
  std::vector<PLINT> opt(n), text_colours(n), line_colours(n), line_styles(n), symbol_colours(n), symbol_numbers(n, 1);
  std::vector<PLINT> box_colours(n, 0), box_patterns(n, 0);
  std::vector<PLFLT> line_widths(n, 2), symbol_scales(n, 1), box_scales(n, 0), box_widths(n, 0);
  std::vector<const char*> texts(n), symbols(n);
  for (int i = 0; i < n; ++i) {
    const auto& e = entries[i];
    opt[i] = (e.line_style > 0 ? PL_LEGEND_LINE : 0) | (e.symbol >= 0 ? PL_LEGEND_SYMBOL : 0);
    if (!opt[i]) opt[i] = PL_LEGEND_NONE;
    text_colours[i] = 1;
    line_colours[i] = symbol_colours[i] = e.colour;
    line_styles[i] = std::max(1, e.line_style);
    symbols[i] = e.symbol >= 0 ? glyph(e.symbol) : "";
    texts[i] = e.text.c_str();
  }
  PLFLT w = 0, h = 0;
  const PLINT pos = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT | (right ? PL_POSITION_RIGHT : PL_POSITION_LEFT) |
                    (top ? PL_POSITION_TOP : PL_POSITION_BOTTOM);
  pls_->legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, 0.02, 0.08, 0, 1, 1, 0, 0, n,
               opt.data(), 0.8, 0.7, 1.7, 0.0, text_colours.data(), texts.data(), box_colours.data(),
               box_patterns.data(), box_scales.data(), box_widths.data(), line_colours.data(), line_styles.data(),
               line_widths.data(), symbol_colours.data(), symbol_scales.data(), symbol_numbers.data(),
               symbols.data());
}

void Canvas::grey_cell(double x0, double x1, double y0, double y1, double g) {
  g = std::clamp(g, 0.0, 1.0);
  const int level = int(std::lround(255 * (1 - g)));
  pls_->scol0(15, level, level, level);  // cmap0 slot 15 is the scratch grey
  pls_->col0(15);
  PLFLT xs[4] = {tx(x0), tx(x1), tx(x1), tx(x0)}, ys[4] = {ty(y0), ty(y0), ty(y1), ty(y1)};
  pls_->fill(4, xs, ys);
}

void Canvas::contour(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<std::vector<double>>& z, double level, int colour) {
  const int nx = int(x.size()), ny = int(y.size());
  if (nx < 2 || ny < 2) return;
  std::vector<double> gx(nx), gy(ny);
  for (int i = 0; i < nx; ++i) gx[i] = tx(x[i]);
  for (int j = 0; j < ny; ++j) gy[j] = ty(y[j]);
  std::vector<const PLFLT*> rows(nx);
  for (int i = 0; i < nx; ++i) rows[i] = z[i].data();
  PLcGrid grid;
  grid.xg = gx.data();
  grid.yg = gy.data();
  grid.nx = nx;
  grid.ny = ny;
  PLFLT clevel[1] = {level};
  pls_->col0(colour);
  pls_->width(3);
  pls_->cont(rows.data(), nx, ny, 1, nx, 1, ny, clevel, 1, plcallback::tr1, &grid);
  pls_->width(1);
}

namespace {
std::pair<double, double> finite_range(const std::vector<double>& v, bool positive) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x) && (!positive || x > 0)) lo = std::min(lo, x), hi = std::max(hi, x);
  return {lo, hi};
}
}  // namespace

Axis log_axis(const std::vector<double>& v, const std::string& label, double pad) {
  auto [lo, hi] = finite_range(v, true);
  if (!std::isfinite(lo)) lo = 0.1, hi = 10;
  if (hi <= lo * 1.0001) lo /= 2, hi *= 2;
  lo *= std::pow(10.0, -pad);
  hi *= std::pow(10.0, pad);
  // PLplot labels a log axis at decades only: a range inside one decade would show no number,
  // so it is extended down to the decade below.
  const double decade = std::pow(10.0, std::floor(std::log10(hi)));
  if (lo > decade) lo = decade;
  return {lo, hi, true, label};
}

Axis linear_axis(const std::vector<double>& v, const std::string& label, double pad) {
  auto [lo, hi] = finite_range(v, false);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double span = hi > lo ? hi - lo : std::max(std::abs(lo), 1.0) * 0.1;
  if (hi <= lo) lo -= span / 2, hi += span / 2;
  return {lo - pad * span, hi + pad * span, false, label};
}

}  // namespace granular::figures
