#pragma once
// Internal: the pieces of the frames' inset plot (compose.cpp): the palette of the plots, axes
// with ticks and labels, data series clipped to their box, and the agents' states with their
// threshold band. The end-of-run figures are the figure module's (cairo), not these.

#include <cstdint>
#include <string>
#include <vector>

#include "vipro/figure/draw.hpp"
#include "vipro/render/compose.hpp"
#include "vipro/render/draw.hpp"

namespace vipro::render::detail {

inline constexpr Rgba ink{0.15f, 0.15f, 0.15f, 1.0f};
inline constexpr Rgba faint{0.55f, 0.55f, 0.55f, 1.0f};
inline constexpr Rgba grid_ink{0.88f, 0.88f, 0.88f, 1.0f};
inline constexpr Rgba good{0.10f, 0.55f, 0.20f, 1.0f};
inline constexpr Rgba bad{0.80f, 0.20f, 0.15f, 1.0f};
inline constexpr Rgba amber{0.72f, 0.42f, 0.02f, 1.0f};
inline constexpr Rgba settle_ink{0.20f, 0.35f, 0.80f, 1.0f};

std::string fmt(const char* f, double v);  // printf of one number
using figure::nice_ticks;  // the figures' ticks, on the frames' inset and arena too
using figure::tick_label;
// ticks, grid lines, the box, the title above it and the axis labels
void draw_axes(DrawList& d, const Axes& a, const std::string& title, const std::string& xlabel,
               const std::string& ylabel, float u);
// ys[i * stride] against xs[i], clipped to the box; non-finite points are skipped
void draw_series(DrawList& d, const Axes& a, const std::int64_t* xs, const float* ys, std::size_t n,
                 std::size_t stride, float width, Rgba c);
struct StatesPlot {
  const std::int64_t* steps;   // (points)
  const float* states;         // agent-major: states[i * points + p]    (agents x points)
  std::size_t points;
  std::int32_t agents;
  double band_centre = 0.0, band_width = 0.0;  // width 0: no band
  float band_alpha = 0.25f;
  float line_width = 1.6f;     // in units of u
};
// each agent's line in its colour, over the threshold band
void plot_states(DrawList& d, const Axes& a, const StatesPlot& p, const RenderDef& def, float u);

}  // namespace vipro::render::detail
