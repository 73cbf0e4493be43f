// A PLplot page for one figure file: the output device follows the file's extension
// (.png -> pngcairo, .pdf -> pdfcairo, .svg -> svgcairo), white background, colour-blind-safe
// colours (Okabe-Ito for unordered series, viridis samples for ordered parameters such as
// phi or mu), text sized to the page so that it stays legible at a journal column's width,
// and every legend outside the data (right of the plot box). Log axes follow PLplot's
// convention: a log axis is drawn in log10 of the data, so every primitive takes data
// coordinates and converts them itself.
//
// Everything drawn with a series name is also kept in a table, written by write_table() as
// CSV beside the figure (same stem, .csv): exactly the points, error bars, curves, map cells
// and contour lines of the figure, with the quantities and units of its axes (docs/FIGURES.md).
#pragma once
#include <memory>
#include <string>
#include <vector>

class plstream;

namespace granular::figures {

struct FigureSize {
  int width = 800, height = 600;  // pixels for PNG; points (1/72 in) for PDF and SVG
};

// The device for a file name; throws std::invalid_argument for another extension.
std::string device_for(const std::string& path);
// The table written beside a figure: PATH with its extension replaced by .csv.
std::string table_path(const std::string& figure_path);

// Units of the model (docs/MODEL.md section 1), as the CSV writes them.
namespace units {
inline const std::string none = "1";
inline const std::string stress = "k_n/sigma_0";
inline const std::string rate = "sqrt(k_n/m)";
}  // namespace units

struct Axis {
  double min = 0, max = 1;
  bool log = false;
  std::string label;               // PLplot text (UTF-8): φ, μ, α, γ̇
  std::string unit = units::none;  // for the CSV
};

struct LegendEntry {
  std::string text;
  int colour = 1;
  int symbol = -1;     // marker index (Canvas::symbol); -1: none
  int line_style = 0;  // 0: no line; 1 solid, 2.. dashed (lsty)
  bool box = false;    // a filled colour box (a colour scale's step) instead of a marker
};

// A grey scale bar in the key (the phase diagram's alpha map): white at 0, black at max.
struct GreyScale {
  std::string label;
  double max = 1;
};
// An ordered parameter's colours in the key: one box per value, lowest at the bottom.
struct ColourScale {
  std::string label;
  std::vector<std::string> texts;
  std::vector<int> colours;
};

// One row of the figure's table; kind is point, line, cell or contour.
struct TableRow {
  std::string panel, series, kind;
  std::string x_quantity, x_unit;
  double x = 0;
  std::string y_quantity, y_unit;
  double y = 0, y_error = 0;
  std::string z_quantity;
  double z = 0, z_error = 0;
  int line = -1;  // the polyline a line or contour vertex belongs to
};

struct Polyline {
  std::vector<double> x, y;
};
// PLplot's contour (plcont) at `level` of z[i][j] = z(x_i, y_j) on a rectangular grid, x and y
// increasing (linear axes): the lines PLplot draws, joined end to end, in data coordinates.
// Call it before a Canvas opens: it runs PLplot on a stream of its own (two streams at once
// crash PLplot 5.15's plend).
std::vector<Polyline> contour_lines(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<std::vector<double>>& z, double level);

class Canvas {
 public:
  // Opens the file; `panels_x` x `panels_y` cells, filled in order by panel(). When fewer
  // than all cells hold a panel (`panels`), the key goes into the last cell.
  Canvas(const std::string& path, FigureSize size, int panels_x = 1, int panels_y = 1, int panels = 0);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // The figure's key, in a strip on the page's right, outside every panel: the legend, then
  // a colour scale and/or a grey scale. Call it once, before the first panel.
  void key(const std::vector<LegendEntry>& legend, const ColourScale* scale = nullptr, const GreyScale* grey = nullptr);
  // Starts the next panel (left to right, top to bottom) with these axes, labels and title.
  void panel(const Axis& x, const Axis& y, const std::string& title = "");
  void points(const std::string& series, const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& y_err, int colour, int symbol);
  void line(const std::string& series, const std::vector<double>& x, const std::vector<double>& y, int colour,
            int style = 1, double width = 2);
  // A filled rectangle in grey level value / grey.max (0 white), data coordinates; the table
  // row holds the cell's centre (x, y) and its value and error.
  void grey_cell(const std::string& series, double x0, double x1, double y0, double y1, double x, double y, double value,
                 double error, double max);
  // Draws contour_lines() at `level` (the table's kind "contour", z = level).
  void contour(const std::string& series, const std::vector<Polyline>& lines, double level, int colour);
  // Redraws the current panel's box (after fills that covered it).
  void redraw_box();
  // Writes the table beside the figure (table_path); throws std::runtime_error on failure.
  void write_table(const std::string& caption) const;
  const std::vector<TableRow>& table() const { return table_; }

  // Unordered series k: Okabe-Ito colours (cmap0 2..8).
  static int colour(std::size_t k);
  // Ordered parameter, step k of n: viridis sampled from dark to light green (cmap0 16..).
  int sequential(std::size_t k, std::size_t n);
  static std::vector<int> sequential_rgb(std::size_t k, std::size_t n);
  static int symbol(std::size_t k);
  static const char* glyph(int symbol);

 private:
  double tx(double x) const;
  double ty(double y) const;
  double key_width_mm(const std::vector<LegendEntry>& legend, const ColourScale* scale, const GreyScale* grey) const;
  double draw_legend(const std::vector<LegendEntry>& legend, double left_mm, double top_mm);
  double draw_colour_scale(const ColourScale& scale, double left_mm, double top_mm);
  void draw_grey_scale(const GreyScale& grey, double left_mm, double top_mm);
  void record(const std::string& series, const char* kind, double x, double y, double y_err, int line = -1);
  std::unique_ptr<plstream> pls_;
  std::string path_;
  Axis x_, y_;
  std::string panel_;
  double char_mm_ = 3;
  double page_w_ = 0, page_h_ = 0, key_w_ = 0, plot_w_mm_ = 0, plot_h_mm_ = 0;  // mm
  int cols_ = 1, rows_ = 1, panels_ = 1, next_panel_ = 0;
  int next_sequential_ = 16;
  std::vector<TableRow> table_;
};

// Finite, positive values only (for log axes): the range [min, max] widened by `pad` decades.
Axis log_axis(const std::vector<double>& v, const std::string& label, const std::string& unit = units::none,
              double pad = 0.1);
Axis linear_axis(const std::vector<double>& v, const std::string& label, const std::string& unit = units::none,
                 double pad = 0.05);

// A label's quantity in ASCII for the CSV: φ -> phi, μ -> mu, α -> alpha, γ̇ -> gamma_dot.
std::string ascii(std::string label);

}  // namespace granular::figures
