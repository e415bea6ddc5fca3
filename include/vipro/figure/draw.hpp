#pragma once
// Drawing a Figure with cairo: one layout and one drawing code path for PNG, SVG and PDF. The
// layout measures every text with the font it is drawn in, then places the tick labels, axis
// labels, titles, legends and mark labels so that none overlaps another; what it placed is
// returned (Layout) so tests can check that.

#include <filesystem>
#include <string>
#include <vector>

#include "vipro/figure/figure.hpp"

namespace vipro::figure {

enum class Format { png, svg, pdf };
const char* extension(Format f);  // "png", "svg", "pdf"

struct Page {
  double width_in = 6.0, height_in = 3.5;  // inches
  double dpi = 200.0;                      // the PNG's pixels per inch
  double font_pt = 9.0;                    // the text's size; titles a little larger
  std::string font_file;                   // a TrueType file; "": DejaVu Sans through fontconfig
};

// a text the layout placed, in points from the page's top left corner
struct TextBox {
  std::string text;
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

struct Layout {
  std::vector<TextBox> texts;
  // each panel's plotting box, points, and the data ranges it shows
  struct Box {
    double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;
    double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
    bool log_y = false;
  };
  std::vector<Box> boxes;
};

// the figure's file: PNG, SVG or PDF bytes. The same figure and page give the same bytes on every
// run (no dates, ids numbered per file). Throws std::runtime_error if cairo fails or the font
// cannot be read.
std::string draw(const Figure& f, Format format, const Page& page, Layout* layout = nullptr);

// `stem` + ".png" / ".svg" / ".pdf" for each format, each written atomically
void write(const Figure& f, const std::filesystem::path& stem, const std::vector<Format>& formats, const Page& page);
// several figures: all drawn before any file is touched (a drawing that fails writes nothing), then
// each written atomically; the stop check (vipro/core/stop.hpp) is asked before each drawing
// and throws Stopped
struct Output {
  Figure figure;
  std::filesystem::path stem;
};
void write(const std::vector<Output>& outputs, const std::vector<Format>& formats, const Page& page);

// 1-2-5 steps between lo and hi, about `count` of them; and a tick's label with as many decimals
// as the step between ticks needs (the frames' inset uses them too)
std::vector<double> nice_ticks(double lo, double hi, int count);
std::string tick_label(double v, double step);

}  // namespace vipro::figure
