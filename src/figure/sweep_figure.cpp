// A sweep's column against a varied key: a median line with its p10-p90 band per group.
#include "vipro/figure/sweep_figure.hpp"

#include <algorithm>

namespace vipro::figure {

Figure sweep_figure(const SweepPlot& plot, const Style& style) {
  Figure f;
  f.title = plot.title;
  Panel p;
  p.x = plot.x;
  p.y = plot.y;
  bool any_band = false;
  for (std::size_t g = 0; g < plot.groups.size(); ++g) {
    const SweepGroup& group = plot.groups[g];
    const Colour c = style.agent(static_cast<std::int32_t>(g));
    bool band = false;
    for (std::size_t i = 0; i < group.x.size(); ++i) band |= group.p90[i] > group.p10[i];
    if (band) p.bands.push_back({group.x, group.p10, group.p90, {c.r, c.g, c.b, 0.18f}, ""});
    any_band |= band;
    p.lines.push_back({group.x, group.median, c, 1.4, false, group.label});
    for (std::size_t i = 0; i < group.x.size(); ++i) p.points.push_back({Point::Shape::circle, group.x[i], group.median[i], c, true, 4.0});
  }
  if (any_band) p.keys.push_back({"p10 to p90 of the runs", Point::Shape::square, {0.5f, 0.5f, 0.5f, 0.35f}, true, true});
  p.legend_note = plot.note;
  if (plot.groups.size() == 1 && plot.groups.front().label.empty()) {
    p.lines.front().label = "median";
    if (!any_band && plot.note.empty()) p.legend = false;
  }
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace vipro::figure
