#pragma once
// The frame's layout: a FrameSnapshot -> a DrawList. Pure CPU work, no GL: the layout can be
// tested on its numbers, and the pixels through GlCanvas.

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

// the frame: heads-up line, arena with grid, scale bar, graph, messages, ghosts, trails, robots and
// targets, and the inset plot of the states so far
void compose_frame(const FrameSnapshot& s, const RenderDef& def, std::int32_t width, std::int32_t height,
                   DrawList& out);
// where the frame draws the arena: metres -> pixels (for tests)
Axes frame_arena(const FrameSnapshot& s, std::int32_t width, std::int32_t height);

}  // namespace vipro::render
