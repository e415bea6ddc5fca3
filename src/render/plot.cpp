// The frames' inset plot: axes, ticks, series and the states with their threshold band (plot.hpp).
#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vipro::render {

float Axes::px(double x) const {
  return left + static_cast<float>((x - x_lo) / (x_hi - x_lo)) * (right - left);
}

float Axes::py(double y) const {
  double t;
  if (log_y) {
    const double ly = std::log10(std::max(y, y_lo * 1e-3));
    t = (ly - std::log10(y_lo)) / (std::log10(y_hi) - std::log10(y_lo));
  } else {
    t = (y - y_lo) / (y_hi - y_lo);
  }
  return bottom - static_cast<float>(t) * (bottom - top);
}

namespace detail {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// frame, ticks, labels and title of a plot
void draw_axes(DrawList& d, const Axes& a, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, float u) {
  const float fs = 13.0f * u;
  // y ticks
  if (a.log_y) {
    for (int e = static_cast<int>(std::floor(std::log10(a.y_lo))); e <= static_cast<int>(std::ceil(std::log10(a.y_hi))); ++e) {
      const double v = std::pow(10.0, e);
      if (v < a.y_lo * 0.999 || v > a.y_hi * 1.001) continue;
      const float y = a.py(v);
      d.line(a.left, y, a.right, y, 1.0f * u, grid_ink);
      d.text(a.left - 6 * u, y + 4.5f * u, "1e" + std::to_string(e), fs, ink, 1.0f);
    }
  } else {
    const auto ticks = nice_ticks(a.y_lo, a.y_hi, 6);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
    for (double v : ticks) {
      const float y = a.py(v);
      d.line(a.left, y, a.right, y, 1.0f * u, grid_ink);
      d.text(a.left - 6 * u, y + 4.5f * u, tick_label(v, step), fs, ink, 1.0f);
    }
  }
  const auto xt = nice_ticks(a.x_lo, a.x_hi, 7);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double v : xt) {
    const float x = a.px(v);
    d.line(x, a.top, x, a.bottom, 1.0f * u, grid_ink);
    d.line(x, a.bottom, x, a.bottom + 4 * u, 1.2f * u, ink);
    d.text(x, a.bottom + 18 * u, tick_label(v, xstep), fs, ink, 0.5f);
  }
  // the box
  d.line(a.left, a.top, a.right, a.top, 1.2f * u, ink);
  d.line(a.left, a.bottom, a.right, a.bottom, 1.2f * u, ink);
  d.line(a.left, a.top, a.left, a.bottom, 1.2f * u, ink);
  d.line(a.right, a.top, a.right, a.bottom, 1.2f * u, ink);
  if (!title.empty()) d.text((a.left + a.right) / 2, a.top - 10 * u, title, 16.0f * u, ink, 0.5f);
  if (!xlabel.empty()) d.text((a.left + a.right) / 2, a.bottom + 38 * u, xlabel, fs, ink, 0.5f);
  if (!ylabel.empty()) d.text(a.left, a.top - 10 * u + (title.empty() ? 0 : -18 * u), ylabel, fs, faint, 0.0f);
}

// a data series clipped to the plot box
void draw_series(DrawList& d, const Axes& a, const std::int64_t* xs, const float* ys, std::size_t n,
                 std::size_t stride, float width, Rgba c) {
  std::vector<float> pts;
  pts.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const double y = ys[i * stride];
    if (!std::isfinite(y)) continue;
    pts.push_back(a.px(static_cast<double>(xs[i])));
    pts.push_back(std::clamp(a.py(y), a.top, a.bottom));
  }
  d.polyline(pts.data(), pts.size() / 2, width, c);
}

void plot_states(DrawList& d, const Axes& a, const StatesPlot& p, const RenderDef& def, float u) {
  if (p.band_width > 0.0) {
    const float b0 = a.py(p.band_centre - p.band_width / 2), b1 = a.py(p.band_centre + p.band_width / 2);
    d.rect((a.left + a.right) / 2, (b0 + b1) / 2, (a.right - a.left) / 2, std::max(0.75f, (b0 - b1) / 2), 0,
           {0.10f, 0.55f, 0.20f, p.band_alpha});
  }
  for (std::int32_t i = 0; i < p.agents; ++i)
    draw_series(d, a, p.steps, p.states + static_cast<std::size_t>(i) * p.points, p.points, 1, p.line_width * u,
                with_alpha(agent_colour(def, i, p.agents), 1.0f));
}

}  // namespace detail

}  // namespace vipro::render
