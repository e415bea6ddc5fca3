#pragma once
// Layouts: a FrameSnapshot or a run's Series -> a DrawList. Pure CPU work, no GL: the layouts can be
// tested on their numbers, and the pixels through GlCanvas.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vipro/render/draw.hpp"
#include "vipro/render/snapshot.hpp"

namespace vipro::render {

// a plot's box (px) and its data ranges; maps data to pixels
struct Axes {
  float left = 0, top = 0, right = 1, bottom = 1;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_y = false;
  float px(double x) const;
  float py(double y) const;
};

// 1-2-5 steps between lo and hi, about `count` of them
std::vector<double> nice_ticks(double lo, double hi, int count);

// the frame: heads-up line, arena with grid, scale bar, graph, messages, ghosts, trails, robots and
// targets, and the inset plot of the states so far
void compose_frame(const FrameSnapshot& s, const RenderDef& def, std::int32_t width, std::int32_t height,
                   DrawList& out);
// where the frame draws the arena: metres -> pixels (for tests)
Axes frame_arena(const FrameSnapshot& s, std::int32_t width, std::int32_t height);

enum class Figure { states, disagreement, gain, connectivity };
// the end-of-run figures (the paper's Figs 2-7 for `states`); `axes` receives the plot's box
void compose_figure(Figure which, const Series& s, const RenderDef& def, std::int32_t width,
                    std::int32_t height, DrawList& out, Axes* axes = nullptr);
// several runs' state plots side by side (vipro check --figures)
void compose_panel(std::span<const Series> runs, const RenderDef& def, std::int32_t width,
                   std::int32_t height, DrawList& out);

}  // namespace vipro::render
