// A PLplot page for one figure file: the output device follows the file's extension
// (.png -> pngcairo, .pdf -> pdfcairo, .svg -> svgcairo), white background, a fixed palette,
// and the few drawing primitives every figure kind shares (log-aware panels, points with
// error bars, lines, legends). Log axes follow PLplot's convention: a log axis is drawn in
// log10 of the data, so every primitive takes data coordinates and converts them itself.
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

struct Axis {
  double min = 0, max = 1;
  bool log = false;
  std::string label;  // PLplot text: #gf phi, #gm mu, #ga alpha, #u..#d superscript
};

struct LegendEntry {
  std::string text;
  int colour = 1;
  int symbol = -1;    // marker index (Canvas::symbol); -1: none
  int line_style = 0;  // 0: no line; 1 solid, 2.. dashed (lsty)
};

class Canvas {
 public:
  // Opens the file; `panels_x` x `panels_y` sub-pages, filled in order by panel().
  Canvas(const std::string& path, FigureSize size, int panels_x = 1, int panels_y = 1);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // Starts the next sub-page with these axes, the box, the labels and the title.
  void panel(const Axis& x, const Axis& y, const std::string& title = "");
  void points(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err,
              int colour, int symbol);
  void line(const std::vector<double>& x, const std::vector<double>& y, int colour, int style = 1, double width = 2);
  void text(double x, double y, const std::string& s, int colour = 1, double justify = 0);
  void legend(const std::vector<LegendEntry>& entries, bool right = true, bool top = true);
  // A filled rectangle in grey level g in [0, 1] (0 white, 1 black), data coordinates.
  void grey_cell(double x0, double x1, double y0, double y1, double g);
  // Contour at `level` of z(x_i, y_j) on a rectangular grid (z[i][j], x and y increasing).
  void contour(const std::vector<double>& x, const std::vector<double>& y, const std::vector<std::vector<double>>& z,
               double level, int colour);
  // Redraws the current panel's box (after fills that covered it).
  void redraw_box();

  // Distinct colours for series k (cmap0 indices chosen for a white background).
  static int colour(std::size_t k);
  static int symbol(std::size_t k);
  static const char* glyph(int symbol);

 private:
  double tx(double x) const;
  double ty(double y) const;
  std::unique_ptr<plstream> pls_;
  Axis x_, y_;
};

// Finite, positive values only (for log axes): the range [min, max] widened by `pad` decades.
Axis log_axis(const std::vector<double>& v, const std::string& label, double pad = 0.1);
Axis linear_axis(const std::vector<double>& v, const std::string& label, double pad = 0.05);

}  // namespace granular::figures
