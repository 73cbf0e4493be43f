#include "figures/canvas.hpp"

#include <plstream.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <deque>
#include <sstream>
#include <cmath>
#include <filesystem>
#include <fstream>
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

std::string table_path(const std::string& figure_path) {
  return std::filesystem::path(figure_path).replace_extension(".csv").string();
}

namespace {
constexpr int kSlots = 64, kFirstSequential = 16;
// cmap0: 0 background (white), 1 foreground (black), 2-8 Okabe & Ito's colour-blind-safe
// set (yellow left out: too pale on white), 10 mid grey, 15 the scratch grey of grey_cell.
constexpr int kPalette[16][3] = {{255, 255, 255}, {0, 0, 0},     {0, 114, 178},   {213, 94, 0},
                                 {0, 158, 115},   {204, 121, 167}, {230, 159, 0},  {86, 180, 233},
                                 {0, 0, 0},       {0, 0, 0},     {127, 127, 127}, {0, 0, 0},
                                 {0, 0, 0},       {0, 0, 0},     {0, 0, 0},       {200, 200, 200}};
// viridis (matplotlib's perceptually uniform map) at t = 0, 1/8, ..., 1.
constexpr double kViridis[9][3] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
                                   {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};

// The number of characters of UTF-8 text (for the legend's width).
std::size_t glyph_count(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}
}  // namespace

std::vector<int> Canvas::sequential_rgb(std::size_t k, std::size_t n) {
  // Up to 0.85 of the map: its last yellows are too pale to read on white.
  const double t = n > 1 ? 0.85 * double(k) / double(n - 1) : 0.0;
  const double u = t * 8;
  const int i = std::min(7, int(u));
  const double w = u - i;
  std::vector<int> rgb(3);
  for (int c = 0; c < 3; ++c) rgb[c] = int(std::lround(kViridis[i][c] * (1 - w) + kViridis[i + 1][c] * w));
  return rgb;
}

Canvas::Canvas(const std::string& path, FigureSize size, int panels_x, int panels_y, int panels)
    : pls_(std::make_unique<plstream>()), path_(path) {
  if (size.width < 16 || size.height < 16) throw std::invalid_argument("figure size must be at least 16 x 16");
  pls_->sdev(device_for(path).c_str());
  pls_->sfnam(path.c_str());
  // The cairo devices take the page size in pixels (PNG) or points (PDF, SVG); 0 dpi keeps the default.
  pls_->spage(0, 0, size.width, size.height, 0, 0);
  pls_->scmap0n(kSlots);
  for (int i = 0; i < 16; ++i) pls_->scol0(i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
  // One PLplot sub-page; the panels and the key are laid out in it here (panel(), key()).
  cols_ = std::max(1, panels_x), rows_ = std::max(1, panels_y);
  panels_ = panels > 0 ? std::min(panels, cols_ * rows_) : cols_ * rows_;
  pls_->init();
  // Text about 3.2 % of the figure's width (7 pt when the figure is a journal column of
  // 8.5 cm), less when the page is flat, so that it reads at the size the figure is shown.
  PLFLT xp = 0, yp = 0;
  PLINT xl = 0, yl = 0, xo = 0, yo = 0;
  pls_->gpage(xp, yp, xl, yl, xo, yo);
  const double dpmm = xp > 0 ? xp / 25.4 : 90 / 25.4;
  const double w_mm = xl / dpmm, h_mm = yl / dpmm;
  char_mm_ = std::min(0.042 * w_mm, 0.056 * h_mm) / std::pow(double(std::max(panels_x, panels_y)), 0.7);
  // PLplot's character size is the height of a capital; the font's em is about 1.4 of it.
  pls_->schr(char_mm_ / 1.4, 1.0);
  pls_->ssym(char_mm_ / 1.4, 1.0);
  pls_->adv(0);
  PLFLT x0, x1, y0, y1;
  pls_->gspa(x0, x1, y0, y1);
  page_w_ = x1 - x0, page_h_ = y1 - y0;
}

Canvas::~Canvas() = default;  // plstream's destructor ends the page and closes the file

int Canvas::colour(std::size_t k) { return 2 + int(k % 7); }
int Canvas::symbol(std::size_t k) { return int(k % 8); }

int Canvas::sequential(std::size_t k, std::size_t n) {
  const int slot = kFirstSequential + int(k % (kSlots - kFirstSequential));
  const auto rgb = sequential_rgb(k, n);
  pls_->scol0(slot, rgb[0], rgb[1], rgb[2]);
  return slot;
}

const char* Canvas::glyph(int symbol) {
  // Unicode markers, drawn by plstring so the plot and its legend use the same glyph.
  static constexpr const char* kGlyphs[] = {"●", "■", "▲", "◆", "○", "□", "△", "◇"};
  return kGlyphs[std::clamp(symbol, 0, 7)];
}

double Canvas::tx(double x) const { return x_.log ? std::log10(x) : x; }
double Canvas::ty(double y) const { return y_.log ? std::log10(y) : y; }

double Canvas::key_width_mm(const std::vector<LegendEntry>& legend, const ColourScale* scale,
                            const GreyScale* grey) const {
  std::size_t chars = 0;
  for (const auto& e : legend) chars = std::max(chars, glyph_count(e.text));
  double w = legend.empty() ? 0 : (chars * 0.5 + 4.5) * char_mm_ * 0.85;
  if (scale) {
    std::size_t n = glyph_count(scale->label);
    for (const auto& t : scale->texts) n = std::max(n, glyph_count(t) + 3);
    w = std::max(w, (n * 0.6 + 1.0) * char_mm_ * 0.85);
  }
  if (grey) w = std::max(w, 6.0 * char_mm_ * 0.85);
  return w;
}

void Canvas::key(const std::vector<LegendEntry>& legend, const ColourScale* scale, const GreyScale* grey) {
  key_w_ = legend.empty() && !scale && !grey ? 0 : key_width_mm(legend, scale, grey) + 0.8 * char_mm_;
  if (key_w_ == 0) return;
  double left = page_w_ - key_w_, top = 1.5 * char_mm_;
  if (panels_ < cols_ * rows_) {  // an empty cell: the key goes there, the panels keep the page
    left = (cols_ - 1) * page_w_ / cols_ + 2.0 * char_mm_;
    top = (rows_ - 1) * page_h_ / rows_ + 1.5 * char_mm_;
    key_w_ = 0;
  }
  if (!legend.empty()) top += draw_legend(legend, left, top) + 0.8 * char_mm_;
  if (scale) top += draw_colour_scale(*scale, left + 0.4 * char_mm_, top) + 0.8 * char_mm_;
  if (grey) draw_grey_scale(*grey, left + 0.4 * char_mm_, top);
}

void Canvas::panel(const Axis& x, const Axis& y, const std::string& title) {
  x_ = x;
  y_ = y;
  panel_ = title;
  pls_->col0(1);
  pls_->width(1);
  pls_->lsty(1);
  const int col = next_panel_ % cols_, row = (next_panel_ / cols_) % rows_;
  ++next_panel_;
  const double cw = (page_w_ - key_w_) / cols_, ch = page_h_ / rows_, c = char_mm_;
  const double cx = col * cw, cy = page_h_ - (row + 1) * ch;  // the cell's bottom-left corner, mm
  const double left = std::min(6.0 * c, 0.3 * cw), right = std::min(1.2 * c, 0.1 * cw);
  const double bottom = std::min(4.0 * c, 0.3 * ch), top = std::min(title.empty() ? 1.5 * c : 2.4 * c, 0.2 * ch);
  pls_->svpa(cx + left, cx + cw - right, cy + bottom, cy + ch - top);
  plot_w_mm_ = cw - right - left, plot_h_mm_ = ch - top - bottom;
  pls_->wind(tx(x.min), tx(x.max), ty(y.min), ty(y.max));
  redraw_box();
  pls_->mtex("b", 3.2, 0.5, 0.5, x.label.c_str());
  pls_->mtex("l", 4.6, 0.5, 0.5, y.label.c_str());
  if (!title.empty()) pls_->mtex("t", 0.8, 0.5, 0.5, title.c_str());
}

void Canvas::redraw_box() {
  pls_->col0(1);
  pls_->lsty(1);
  pls_->width(1);
  const std::string xo = x_.log ? "bcnstl" : "bcnst", yo = y_.log ? "bcnstvl" : "bcnstv";
  // A linear x axis gets a step (1, 2 or 5 x 10^k) at which its numbers do not overlap:
  // PLplot's own choice does not look at their width.
  double xtick = 0;
  if (!x_.log && x_.max > x_.min && plot_w_mm_ > 0) {
    const std::size_t chars = std::max(fmt::format("{:g}", x_.min).size(), fmt::format("{:g}", x_.max).size()) + 2;
    const double fit = std::max(2.0, std::floor(plot_w_mm_ / (0.4 * char_mm_ * double(chars))));
    const double raw = (x_.max - x_.min) / fit, mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * mag >= raw) {
        xtick = m * mag;
        break;
      }
  }
  // A log y axis spanning more decades than its height holds numbers for: every 2nd, 3rd... decade.
  double ytick = 0;
  if (y_.log && plot_h_mm_ > 0) {
    const double decades = std::log10(y_.max / y_.min), fit = std::max(2.0, std::floor(plot_h_mm_ / (1.0 * char_mm_)));
    if (decades > fit) ytick = std::ceil(decades / fit);
  }
  pls_->box(xo.c_str(), xtick, 0, yo.c_str(), ytick, 0);
  // PLplot numbers a log axis at decades only; an axis spanning less than about two decades
  // also gets 2 x and 5 x the decade, so that it can be read.
  auto minor_labels = [&](const Axis& a, bool vertical) {
    if (!a.log) return;
    const double l0 = std::log10(a.min), l1 = std::log10(a.max);
    if (!(l1 > l0) || l1 - l0 > 2.0) return;
    // Room for about five numbers per decade, else the decades alone.
    if ((vertical ? plot_h_mm_ : plot_w_mm_) / (l1 - l0) < (vertical ? 4.0 : 9.0) * char_mm_) return;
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

void Canvas::record(const std::string& series, const char* kind, double x, double y, double y_err, int line) {
  TableRow r;
  r.panel = panel_, r.series = series, r.kind = kind;
  r.x_quantity = ascii(x_.label), r.x_unit = x_.unit, r.x = x;
  r.y_quantity = ascii(y_.label), r.y_unit = y_.unit, r.y = y, r.y_error = y_err;
  r.line = line;
  table_.push_back(std::move(r));
}

void Canvas::points(const std::string& series, const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& y_err, int colour, int symbol) {
  std::vector<double> px, py, bx, lo, hi;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if ((x_.log && x[i] <= 0) || (y_.log && y[i] <= 0)) continue;
    px.push_back(tx(x[i]));
    py.push_back(ty(y[i]));
    const double e = i < y_err.size() && std::isfinite(y_err[i]) ? y_err[i] : 0.0;
    record(series, "point", x[i], y[i], e);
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
  // Markers are glyphs: 0.7 of the text's size, so that neighbouring points stay apart.
  pls_->schr(0, 0.7);
  if (!px.empty()) pls_->string(int(px.size()), px.data(), py.data(), glyph(symbol));
  pls_->schr(0, 1.0);
}

void Canvas::line(const std::string& series, const std::vector<double>& x, const std::vector<double>& y, int colour,
                  int style, double width) {
  std::vector<double> px, py;
  int n_lines = 0;
  for (const auto& r : table_) n_lines = std::max(n_lines, r.line + 1);
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || (x_.log && x[i] <= 0) || (y_.log && y[i] <= 0)) continue;
    px.push_back(tx(x[i]));
    py.push_back(ty(y[i]));
  }
  if (px.size() < 2) return;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && !(x_.log && x[i] <= 0) && !(y_.log && y[i] <= 0))
      record(series, "line", x[i], y[i], 0, n_lines);
  pls_->col0(colour);
  pls_->lsty(std::clamp(style, 1, 8));
  pls_->width(width);
  pls_->line(int(px.size()), px.data(), py.data());
  pls_->lsty(1);
  pls_->width(1);
}

double Canvas::draw_legend(const std::vector<LegendEntry>& entries, double left_mm, double top_mm) {
  const int n = int(entries.size());
  std::vector<PLINT> opt(n), text_colours(n, 1), line_colours(n), line_styles(n), symbol_colours(n), symbol_numbers(n, 1);
  std::vector<PLINT> box_colours(n, 0), box_patterns(n, 0);
  std::vector<PLFLT> line_widths(n, 2), symbol_scales(n, 0.7), box_scales(n, 0.8), box_widths(n, 0);
  std::vector<const char*> texts(n), symbols(n);
  for (int i = 0; i < n; ++i) {
    const auto& e = entries[i];
    opt[i] = e.box ? PL_LEGEND_COLOR_BOX
                   : (e.line_style > 0 ? PL_LEGEND_LINE : 0) | (e.symbol >= 0 ? PL_LEGEND_SYMBOL : 0);
    if (!opt[i]) opt[i] = PL_LEGEND_NONE;
    line_colours[i] = symbol_colours[i] = box_colours[i] = e.colour;
    line_styles[i] = std::max(1, e.line_style);
    symbols[i] = e.symbol >= 0 ? glyph(e.symbol) : "";
    texts[i] = e.text.c_str();
  }
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, 1, 0, 1);  // pllegend restores the window it finds: it must be a valid one
  PLFLT w = 0, h = 0;
  // In the page's normalised units; the key's sample is 2 characters wide.
  const PLINT pos = PL_POSITION_INSIDE | PL_POSITION_SUBPAGE | PL_POSITION_LEFT | PL_POSITION_TOP;
  pls_->legend(&w, &h, 0, pos, left_mm / page_w_, top_mm / page_h_, 2.0 * char_mm_ / page_w_, 0, 1, 1, 0, 0, n,
               opt.data(), 0.8, 0.85, 1.9, 0.0, text_colours.data(), texts.data(), box_colours.data(),
               box_patterns.data(), box_scales.data(), box_widths.data(), line_colours.data(), line_styles.data(),
               line_widths.data(), symbol_colours.data(), symbol_scales.data(), symbol_numbers.data(), symbols.data());
  return h * page_h_;
}

namespace {
void box_mm(plstream& pls, double x0, double x1, double y0, double y1) {
  PLFLT xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
  pls.fill(4, xs, ys);
}
}  // namespace

double Canvas::draw_colour_scale(const ColourScale& scale, double left_mm, double top_mm) {
  // Drawn in page millimetres: a viewport over the whole page with a window in mm.
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, page_w_, 0, page_h_);
  const double c = char_mm_, step = std::min(1.05 * c, 0.5 * page_h_ / std::max<std::size_t>(1, scale.texts.size()));
  const double bar_w = 1.6 * c, y_top = page_h_ - top_mm - 1.3 * c;
  pls_->col0(1);
  pls_->ptex(left_mm, page_h_ - top_mm - 0.8 * c, 1, 0, 0, scale.label.c_str());
  const std::size_t n = scale.texts.size();
  const int every = n > 12 ? 2 : 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double y1 = y_top - double(n - 1 - k) * step;  // lowest value at the bottom
    pls_->col0(scale.colours[k]);
    box_mm(*pls_, left_mm, left_mm + bar_w, y1 - step, y1);
    if (k % every == 0 || k + 1 == n) {
      pls_->col0(1);
      pls_->ptex(left_mm + bar_w + 0.5 * c, y1 - 0.5 * step, 1, 0, 0, scale.texts[k].c_str());
    }
  }
  return 1.3 * c + n * step;
}

void Canvas::draw_grey_scale(const GreyScale& grey, double left_mm, double top_mm) {
  pls_->vpor(0, 1, 0, 1);
  pls_->wind(0, page_w_, 0, page_h_);
  const double c = char_mm_, bar_w = 1.6 * c, height = std::min(10.0 * c, 0.4 * page_h_);
  const double y_top = page_h_ - top_mm - 1.3 * c;
  pls_->col0(1);
  pls_->ptex(left_mm, page_h_ - top_mm - 0.8 * c, 1, 0, 0, grey.label.c_str());
  constexpr int kSteps = 64;
  for (int i = 0; i < kSteps; ++i) {
    const double g = (i + 0.5) / kSteps;
    const int level = int(std::lround(255 * (1 - g)));
    pls_->scol0(15, level, level, level);
    pls_->col0(15);
    box_mm(*pls_, left_mm, left_mm + bar_w, y_top - height + i * height / kSteps, y_top - height + (i + 1) * height / kSteps);
  }
  pls_->col0(1);
  PLFLT fx[5] = {left_mm, left_mm + bar_w, left_mm + bar_w, left_mm, left_mm};
  PLFLT fy[5] = {y_top - height, y_top - height, y_top, y_top, y_top - height};
  pls_->line(5, fx, fy);
  for (double t : {0.0, 0.5, 1.0}) {
    const double y = y_top - height + t * height;
    PLFLT tx2[2] = {left_mm + bar_w, left_mm + bar_w + 0.4 * c}, ty2[2] = {y, y};
    pls_->line(2, tx2, ty2);
    pls_->ptex(left_mm + bar_w + 0.6 * c, y, 1, 0, 0, fmt::format("{:.2g}", t * grey.max).c_str());
  }
}

void Canvas::grey_cell(const std::string& series, double x0, double x1, double y0, double y1, double x, double y,
                       double value, double error, double max) {
  const double g = max > 0 ? std::clamp(value / max, 0.0, 1.0) : 0.0;
  const int level = int(std::lround(255 * (1 - g)));
  pls_->scol0(15, level, level, level);  // cmap0 slot 15 is the scratch grey
  pls_->col0(15);
  PLFLT xs[4] = {tx(x0), tx(x1), tx(x1), tx(x0)}, ys[4] = {ty(y0), ty(y0), ty(y1), ty(y1)};
  pls_->fill(4, xs, ys);
  record(series, "cell", x, y, 0);
  table_.back().z_quantity = "alpha";
  table_.back().z = value;
  table_.back().z_error = error;
}

namespace {
// plcont draws a contour as one straight segment per grid cell. It runs here on a second
// stream into PLplot's own SVG device, whose page maps the grid's window linearly onto
// kTracePage units, and the segments are read back and joined end to end into lines.
constexpr double kTracePage = 100000;

std::vector<std::array<double, 4>> contour_segments(const std::vector<const PLFLT*>& rows, int nx, int ny, PLcGrid& grid,
                                                    double level, double x0, double x1, double y0, double y1) {
  static int counter = 0;
  const auto file = std::filesystem::temp_directory_path() /
                    fmt::format("granular_contour_{}_{}.svg", static_cast<long>(::getpid()), ++counter);
  {
    plstream trace;
    trace.sdev("svg");
    trace.sfnam(file.string().c_str());
    trace.spage(0, 0, PLINT(kTracePage), PLINT(kTracePage), 0, 0);
    trace.init();
    trace.adv(0);
    trace.vpor(0, 1, 0, 1);
    trace.wind(x0, x1, y0, y1);
    PLFLT clevel[1] = {level};
    trace.cont(rows.data(), nx, ny, 1, nx, 1, ny, clevel, 1, plcallback::tr1, &grid);
  }  // the stream's end writes the file
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::filesystem::remove(file);
  std::vector<std::array<double, 4>> segments;
  const std::string svg = text.str();
  for (std::size_t p = 0; (p = svg.find("points=\"", p)) != std::string::npos;) {
    p += 8;
    std::istringstream pts(svg.substr(p, svg.find('"', p) - p));
    std::vector<double> v;
    double a, b;
    char comma;
    while (pts >> a >> comma >> b) v.push_back(x0 + (x1 - x0) * a / kTracePage), v.push_back(y0 + (y1 - y0) * b / kTracePage);
    for (std::size_t k = 0; k + 3 < v.size(); k += 2) segments.push_back({v[k], v[k + 1], v[k + 2], v[k + 3]});
  }
  return segments;
}

// Joins segments that share an end (to the SVG's precision) into polylines.
std::vector<Polyline> join(std::vector<std::array<double, 4>> segs, double tol_x, double tol_y) {
  std::vector<Polyline> lines;
  std::vector<bool> used(segs.size(), false);
  auto same = [&](double ax, double ay, double bx, double by) { return std::abs(ax - bx) <= tol_x && std::abs(ay - by) <= tol_y; };
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (used[s]) continue;
    used[s] = true;
    std::deque<std::pair<double, double>> l = {{segs[s][0], segs[s][1]}, {segs[s][2], segs[s][3]}};
    for (bool grown = true; grown;) {
      grown = false;
      for (std::size_t t = 0; t < segs.size(); ++t) {
        if (used[t]) continue;
        const auto& g = segs[t];
        const auto b = l.back(), f = l.front();
        if (same(b.first, b.second, g[0], g[1])) l.push_back({g[2], g[3]});
        else if (same(b.first, b.second, g[2], g[3])) l.push_back({g[0], g[1]});
        else if (same(f.first, f.second, g[2], g[3])) l.push_front({g[0], g[1]});
        else if (same(f.first, f.second, g[0], g[1])) l.push_front({g[2], g[3]});
        else continue;
        used[t] = grown = true;
      }
    }
    Polyline out;
    for (const auto& [x, y] : l) out.x.push_back(x), out.y.push_back(y);
    lines.push_back(std::move(out));
  }
  return lines;
}
}  // namespace

std::vector<Polyline> contour_lines(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<std::vector<double>>& z, double level) {
  const int nx = int(x.size()), ny = int(y.size());
  if (nx < 2 || ny < 2) return {};
  std::vector<double> gx = x, gy = y;
  std::vector<const PLFLT*> rows(nx);
  for (int i = 0; i < nx; ++i) rows[i] = z[i].data();
  PLcGrid grid;
  grid.xg = gx.data();
  grid.yg = gy.data();
  grid.nx = nx;
  grid.ny = ny;
  const double x0 = gx.front(), x1 = gx.back(), y0 = gy.front(), y1 = gy.back();
  return join(contour_segments(rows, nx, ny, grid, level, x0, x1, y0, y1), 2e-5 * (x1 - x0), 2e-5 * (y1 - y0));
}

void Canvas::contour(const std::string& series, const std::vector<Polyline>& lines, double level, int colour) {
  for (const auto& l : lines) {
    line(series, l.x, l.y, colour, 1, 2);
    for (auto it = table_.rbegin(); it != table_.rend() && it->series == series && it->kind == "line"; ++it)
      it->kind = "contour", it->z_quantity = "alpha", it->z = level;
  }
}

void Canvas::write_table(const std::string& caption) const {
  const std::string path = table_path(path_);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "# " << caption << "\n";
  out << "# The points, curves, map cells and contour lines drawn in "
      << std::filesystem::path(path_).stem().string()
      << " (.png, .pdf, .svg); units of docs/MODEL.md section 1 (1: dimensionless). Error bars are one standard error.\n";
  out << "panel,series,kind,line,x_quantity,x_unit,x,y_quantity,y_unit,y,y_error,z_quantity,z,z_error\n";
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto& r : table_) {
    out << quoted(ascii(r.panel)) << ',' << r.series << ',' << r.kind << ',';
    if (r.line >= 0) out << r.line;
    out << ',' << quoted(r.x_quantity) << ',' << r.x_unit << ',' << fmt::format("{:.17g}", r.x) << ','
        << quoted(r.y_quantity) << ',' << r.y_unit << ',' << fmt::format("{:.17g},{:.17g}", r.y, r.y_error) << ',';
    if (!r.z_quantity.empty()) out << r.z_quantity << ',' << fmt::format("{:.17g},{:.17g}", r.z, r.z_error);
    else out << ",,";
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string ascii(std::string s) {
  static const std::pair<const char*, const char*> kMap[] = {
      {"γ̇", "gamma_dot"}, {"φ", "phi"}, {"μ", "mu"}, {"α", "alpha"}, {"²", "^2"}, {"–", "-"}, {"λ", "lambda"}};
  for (const auto& [from, to] : kMap)
    for (std::size_t p; (p = s.find(from)) != std::string::npos;) s.replace(p, std::string(from).size(), to);
  return s;
}

namespace {
std::pair<double, double> finite_range(const std::vector<double>& v, bool positive) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x) && (!positive || x > 0)) lo = std::min(lo, x), hi = std::max(hi, x);
  return {lo, hi};
}
}  // namespace

Axis log_axis(const std::vector<double>& v, const std::string& label, const std::string& unit, double pad) {
  auto [lo, hi] = finite_range(v, true);
  if (!std::isfinite(lo)) lo = 0.1, hi = 10;
  if (hi <= lo * 1.0001) lo /= 2, hi *= 2;
  lo *= std::pow(10.0, -pad);
  hi *= std::pow(10.0, pad);
  // PLplot labels a log axis at decades only: a range inside one decade would show no number,
  // so it is extended down to the decade below.
  const double decade = std::pow(10.0, std::floor(std::log10(hi)));
  if (lo > decade) lo = decade;
  return {lo, hi, true, label, unit};
}

Axis linear_axis(const std::vector<double>& v, const std::string& label, const std::string& unit, double pad) {
  auto [lo, hi] = finite_range(v, false);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double span = hi > lo ? hi - lo : std::max(std::abs(lo), 1.0) * 0.1;
  if (hi <= lo) lo -= span / 2, hi += span / 2;
  return {lo - pad * span, hi + pad * span, false, label, unit};
}

}  // namespace granular::figures
