#pragma once
// Internal: a panel's plotting box with its data ranges (the map from data to points), the ranges
// the data asks for, and the ticks of an axis.

#include <string>
#include <vector>

#include "text.hpp"
#include "vipro/figure/figure.hpp"

namespace vipro::figure::detail {

struct Frame {
  double left = 0, top = 0, right = 1, bottom = 1;  // pt from the page's top left
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_x = false, log_y = false;
  double px(double x) const;
  double py(double y) const;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

// the axes' ranges: the Axis's own, or the data's (lines, bands, strips, points, shapes, maps)
// padded (linear) or widened to whole decades (log)
void resolve_ranges(const Panel& p, Frame& f);
// an equal-aspect panel: widen one range so a data unit is as long across as up
void equalise(Frame& f);

struct Tick {
  double value = 0.0;
  std::string label;
};
// ticks over [lo, hi] for an axis `length` pt long whose labels must not touch: the axis's own,
// or 1-2-5 steps (linear) or decades (log), fewer until the labels fit
std::vector<Tick> axis_ticks(const Text& t, const Axis& axis, double lo, double hi, double length, bool horizontal);

}  // namespace vipro::figure::detail
