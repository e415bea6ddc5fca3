// The end-of-run figures (states.png, disagreement.png, gain.png, connectivity.png) and vipro
// check's panel of several runs, drawn into a DrawList with the plotting pieces of plot.hpp.
#include <algorithm>
#include <cmath>

#include "plot.hpp"
#include "vipro/render/compose.hpp"

namespace vipro::render {

using namespace detail;

void compose_figure(Figure which, const Series& s, const RenderDef& def, std::int32_t width, std::int32_t height,
                    DrawList& d, Axes* out_axes) {
  d.clear();
  const float u = static_cast<float>(height) / 700.0f;
  Axes a;
  a.left = 90 * u, a.right = static_cast<float>(width) - 30 * u, a.top = 70 * u, a.bottom = static_cast<float>(height) - 70 * u;
  a.x_lo = 0, a.x_hi = static_cast<double>(std::max<std::int64_t>(1, s.total_steps));
  const std::size_t n = s.steps.size();
  std::string title = s.title, ylabel;
  if (which == Figure::states) {
    states_range(s.states, 0.05, a.y_lo, a.y_hi);
    title += ": agent states";
    ylabel = "x_i(k)";
  } else if (which == Figure::disagreement) {
    double lo = s.threshold > 0 ? s.threshold : 1e300, hi = 0;
    for (double v : s.disagreement)
      if (std::isfinite(v) && v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > 0)) hi = 1;
    if (!(lo < hi)) lo = hi / 10;
    a.log_y = true;
    a.y_lo = std::pow(10.0, std::floor(std::log10(lo))), a.y_hi = std::pow(10.0, std::ceil(std::log10(hi)));
    title += ": disagreement δ(k), log scale";
    ylabel = "δ(k)";
  } else if (which == Figure::connectivity) {
    double hi = 0.0;
    for (double v : s.lambda2) hi = std::max(hi, v);
    a.y_lo = 0.0, a.y_hi = hi > 0.0 ? 1.1 * hi : 1.0;
    title += ": algebraic connectivity λ2 of the working links (red: split)";
    ylabel = "λ2(k)";
  } else {
    double lo = 1e300, hi = -1e300;
    for (double v : s.gain) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > lo)) lo = lo * 0.9, hi = hi * 1.1 + 1e-12;
    const double pad = 0.08 * (hi - lo);
    a.y_lo = std::max(0.0, lo - pad), a.y_hi = hi + pad;
    title += ": gain a(k)";
    ylabel = "a(k)";
  }
  const bool two_d = which == Figure::states && !s.states_y.empty();
  if (two_d) {  // one panel per coordinate: x above, y below, one step axis
    Axes top = a, low = a;
    const float middle = (a.top + a.bottom) / 2;
    top.bottom = middle - 30 * u;
    low.top = middle + 30 * u;
    states_range(s.states_y, 0.05, low.y_lo, low.y_hi);
    draw_axes(d, top, s.title + ": agent states, x coordinate (above) and y (below)", "", "x_i(k)", u);
    draw_axes(d, low, "", "discrete-time step k", "", u);
    d.text(low.left, low.top - 10 * u, "y_i(k)", 13.0f * u, faint, 0.0f);
    plot_states(d, top, {.steps = s.steps.data(), .states = s.states.data(), .points = n, .agents = s.agents,
                         .band_centre = s.consensus_value, .band_width = s.threshold, .band_alpha = 0.30f, .line_width = 1.8f},
                def, u);
    plot_states(d, low, {.steps = s.steps.data(), .states = s.states_y.data(), .points = n, .agents = s.agents,
                         .band_centre = s.consensus_value_y, .band_width = s.threshold, .band_alpha = 0.30f, .line_width = 1.8f},
                def, u);
    a = top;  // the marks below go on the x panel, and out_axes is it
  } else {
    draw_axes(d, a, title, "discrete-time step k", ylabel, u);
  }
  if (which == Figure::states) {
    if (!two_d)
      plot_states(d, a, {.steps = s.steps.data(), .states = s.states.data(), .points = n, .agents = s.agents,
                         .band_centre = s.consensus_value, .band_width = s.threshold, .band_alpha = 0.30f, .line_width = 1.8f},
                  def, u);
  } else if (which == Figure::disagreement) {
    if (s.threshold > 0) {
      d.line(a.left, a.py(s.threshold), a.right, a.py(s.threshold), 1.5f * u, bad);
      d.text(a.right - 6 * u, a.py(s.threshold) - 6 * u, "τ = " + fmt("%.3g", s.threshold), 13.0f * u, bad, 1.0f);
    }
    draw_series(d, a, s.steps, s.disagreement, 1.8f * u, {0.122f, 0.467f, 0.706f, 1});
  } else if (which == Figure::connectivity) {
    // the steps the graph was split: a red tick each along the bottom, under the λ₂ line
    const float tick = 14.0f * u;
    for (std::int64_t k : s.split_steps) {
      const float x = a.px(static_cast<double>(k));
      d.line(x, a.bottom - tick, x, a.bottom, std::max(1.0f, 1.2f * u), Rgba{bad.r, bad.g, bad.b, 0.7f});
    }
    draw_series(d, a, s.lambda2_steps, s.lambda2, 1.8f * u, {0.122f, 0.467f, 0.706f, 1});
  } else {
    draw_series(d, a, s.steps, s.gain, 1.8f * u, {0.122f, 0.467f, 0.706f, 1});
  }
  if (s.first_hit) vertical_mark(d, a, *s.first_hit, "first-hit " + std::to_string(*s.first_hit), good, u, 0);
  if (s.settled) vertical_mark(d, a, *s.settled, "settled " + std::to_string(*s.settled), settle_ink, u, 1);
  if (out_axes) *out_axes = a;
}

void compose_panel(std::span<const Series> runs, const RenderDef& def, std::int32_t width, std::int32_t height, DrawList& d) {
  d.clear();
  const std::size_t n = runs.size();
  const std::size_t cols = std::min<std::size_t>(4, n), rows = (n + 3) / 4;
  const float u = static_cast<float>(height) / (360.0f * static_cast<float>(rows));
  const float cw = static_cast<float>(width) / static_cast<float>(cols), ch = static_cast<float>(height) / static_cast<float>(rows);
  for (std::size_t k = 0; k < n; ++k) {
    const Series& s = runs[k];
    Axes a;
    a.left = static_cast<float>(k % cols) * cw + 58 * u;
    a.right = static_cast<float>(k % cols + 1) * cw - 14 * u;
    a.top = static_cast<float>(k / cols) * ch + 40 * u;
    a.bottom = static_cast<float>(k / cols + 1) * ch - 46 * u;
    a.x_lo = 0, a.x_hi = static_cast<double>(std::max<std::int64_t>(1, s.total_steps));
    states_range(s.states, 0.05, a.y_lo, a.y_hi);
    draw_axes(d, a, s.title, "step", "", u);
    plot_states(d, a, {.steps = s.steps.data(), .states = s.states.data(), .points = s.steps.size(), .agents = s.agents,
                       .line_width = 1.4f},
                def, u);
    if (s.first_hit) vertical_mark(d, a, *s.first_hit, "hit " + std::to_string(*s.first_hit), good, u, 0);
    if (s.settled) vertical_mark(d, a, *s.settled, "settled " + std::to_string(*s.settled), settle_ink, u, 1);
  }
}

}  // namespace vipro::render
