#pragma once
// Internal: what a panel holds, drawn into its frame (clipped to the box), and what goes beside it:
// the legend and the colour bar, measured first so the layout can make room for them.

#include <cairo.h>

#include "frame.hpp"

namespace vipro::figure::detail {

// grid lines at the ticks, then maps, strips, bands, shapes, lines, rugs and points, in that order
void draw_content(cairo_t* cr, const Panel& p, const Frame& f, const std::vector<Tick>& xt, const std::vector<Tick>& yt);
// a marker of `size` pt across centred on (x, y)
void draw_marker(cairo_t* cr, Point::Shape shape, double x, double y, double size, Colour c, bool filled);

struct Size {
  double width = 0.0, height = 0.0;
};
// the legend beside a box `box_height` pt tall (columns when it is taller); zero when there is none
Size legend_size(const Text& t, const Panel& p, double box_height);
void draw_legend(cairo_t* cr, Text& t, const Panel& p, double x, double top, double box_height);
Size colour_bar_size(const Text& t, const Panel& p);
void draw_colour_bar(cairo_t* cr, Text& t, const Panel& p, double x, double top, double bottom);

}  // namespace vipro::figure::detail
