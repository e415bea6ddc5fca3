// A sweep's column against a varied key: a median line with its p10-p90 band per group.
#include "vipro/figure/sweep_figure.hpp"

#include <algorithm>

#include "vipro/figure/palette.hpp"

namespace vipro::figure {

Figure sweep_figure(const SweepPlot& plot, const Style& style) {
  Figure f;
  f.title = plot.title;
  Panel p;
  p.x = plot.x;
  p.y = plot.y;
  bool any_band = false;
  Colour band_colour;  // the first band's: the legend's swatch is drawn as the band is
  const auto groups = static_cast<std::int32_t>(plot.groups.size());
  for (std::int32_t g = 0; g < groups; ++g) {
    const SweepGroup& group = plot.groups[static_cast<std::size_t>(g)];
    const Colour c = style.agent(g, groups);
    bool band = false;
    for (std::size_t i = 0; i < group.x.size(); ++i) band |= group.p90[i] > group.p10[i];
    if (band) {
      if (!any_band) band_colour = {c.r, c.g, c.b, 0.18f};
      p.bands.push_back({group.x, group.p10, group.p90, {c.r, c.g, c.b, 0.18f}, ""});
    }
    any_band |= band;
    p.lines.push_back({group.x, group.median, c, 1.4, false, group.label});
    if (plot.show_mean && group.mean.size() == group.x.size())  // the first one named in the legend
      p.lines.push_back({group.x, group.mean, c, 1.0, true, g > 0 ? "" : groups > 1 ? "mean (dashed), in its line's colour" : "mean"});
    for (std::size_t i = 0; i < group.x.size(); ++i) p.points.push_back({Point::Shape::circle, group.x[i], group.median[i], c, true, 4.0});
  }
  if (any_band)
    p.keys.push_back({groups > 1 ? "p10 to p90 of the runs, in its line's colour" : "p10 to p90 of the runs",
                      Point::Shape::square, band_colour, true, true});
  p.legend_note = plot.note;
  if (plot.groups.size() == 1 && plot.groups.front().label.empty() && !p.lines.empty()) {
    p.lines.front().label = plot.line_label;
    if (!any_band && plot.note.empty()) p.legend = false;
  }
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace vipro::figure
