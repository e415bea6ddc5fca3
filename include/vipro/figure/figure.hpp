#pragma once
// A figure described as data: panels of axes holding lines, bands, marks, points, shapes and heat
// maps, with what the axes and the legend should say. The builders (run_figures.hpp) fill one from
// a run, a check or a sweep; draw.hpp lays it out and draws it, the same way into PNG, SVG and PDF.
// Nothing here knows a pixel: sizes are points (1/72 in), positions are data.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace vipro::figure {

struct Colour {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

inline constexpr Colour ink{0.15f, 0.15f, 0.15f};
inline constexpr Colour faint{0.45f, 0.45f, 0.45f};
inline constexpr Colour good{0.10f, 0.55f, 0.20f};
inline constexpr Colour bad{0.80f, 0.20f, 0.15f};
inline constexpr Colour settle_ink{0.20f, 0.35f, 0.80f};
inline constexpr Colour blue{0.122f, 0.467f, 0.706f};

struct Axis {
  std::string label;  // with its unit: "time step k", "x (m)"
  bool log = false;
  // the range; lo >= hi: from the data (padded for a linear axis, to decades for a log one)
  double lo = 0.0, hi = 0.0;
  // ticks at these values with these labels (categories: 0, 1, 2 named "neighbor", "full", ...);
  // empty: 1-2-5 steps or decades
  std::vector<std::pair<double, std::string>> ticks;
  // the same axis in a second unit, along the top of the box (x only): value · scale, with its
  // own ticks and label ("robot time t (s)" over the steps); scale 0: none
  struct Secondary {
    double scale = 0.0;
    std::string label;
  } secondary;
};

// y against x; a label makes it a legend entry
struct Line {
  std::vector<double> x, y;  // non-finite points break the line
  Colour colour = blue;
  double width = 1.0;  // pt
  bool dashed = false;
  std::string label;
};

// the area between lo(x) and hi(x) (a p10-p90 band); a label makes it a legend entry
struct Band {
  std::vector<double> x, lo, hi;
  Colour colour = blue;  // drawn at its alpha
  std::string label;
};

// a horizontal strip across the panel (the threshold band around the consensus value) or, with
// lo == hi, a line (τ on the disagreement plot)
struct Strip {
  double lo = 0.0, hi = 0.0;
  Colour colour = good;
  std::string label;
};

// a vertical dashed line with a label (first hit, settled); the labels are laid out so they
// overlap nothing
struct Mark {
  double x = 0.0;
  std::string label;
  Colour colour = good;
};

// short ticks along the bottom of the panel at these x (the steps a graph was split)
struct Rug {
  std::vector<double> x;
  Colour colour = bad;
  std::string label;
};

struct Point {
  enum class Shape { circle, square, diamond, cross } shape = Shape::circle;
  double x = 0.0, y = 0.0;
  Colour colour = ink;
  bool filled = true;
  double size = 5.0;  // pt across
};

// a filled polygon or disc in data units (obstacles), or an open polyline (walls)
struct Shape {
  enum class Kind { polygon, disc, polyline } kind = Kind::polygon;
  std::vector<double> xy;  // x, y interleaved (polygon, polyline)
  double cx = 0.0, cy = 0.0, radius = 0.0;  // disc
  Colour fill{0.55f, 0.55f, 0.58f, 0.85f};
};

// a legend entry that is no series: a marker ("start", "end", "slot") or a swatch
struct Key {
  std::string label;
  Point::Shape shape = Point::Shape::circle;
  Colour colour = ink;
  bool filled = true;
  bool swatch = false;  // a filled square of the colour instead of the marker
};

// cells over [x_lo, x_hi] x [y_lo, y_hi] (nx by ny, `values` row by row from y_lo) coloured by
// `colour_of`, beside a colour bar whose colour at t (0 bottom, 1 top) is `bar_colour(t)`, with
// labels at `bar_ticks` (t, text); the cells on either side of the `contour` level are parted
// by a black line
struct HeatMap {
  std::int32_t nx = 0, ny = 0;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  std::vector<double> values;
  std::function<Colour(double)> colour_of;
  std::function<Colour(double)> bar_colour;
  std::vector<std::pair<double, std::string>> bar_ticks;
  std::string bar_label;
  bool has_contour = false;
  double contour = 1.0;
};

// a colour bar beside the panel that is no heat map's (the agents' colours by number, when there
// are too many to name); colour(t) at t from 0 (bottom) to 1 (top), labels at ticks (t, text)
struct ColourBar {
  std::function<Colour(double)> colour;  // empty: no bar
  std::vector<std::pair<double, std::string>> ticks;
  std::string label;
};

struct Panel {
  std::string title;
  Axis x, y;
  bool equal_aspect = false;  // x-y plots of the plane: a metre is as long on both axes
  std::vector<Strip> strips;
  std::vector<Band> bands;
  std::vector<Shape> shapes;
  std::vector<HeatMap> maps;  // at most one
  std::vector<Line> lines;
  std::vector<Point> points;
  std::vector<Rug> rugs;
  std::vector<Mark> marks;
  std::vector<Key> keys;      // legend entries after the lines'
  std::string legend_note;    // a line under the legend ("64 agents; colours cycle")
  ColourBar bar;              // a heat map's own bar comes first
  bool legend = true;
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  std::int32_t columns = 1;  // panels fill rows of this many
  bool share_x = false;      // panels in a column share the x axis: only the bottom one is labelled
};

}  // namespace vipro::figure
