#pragma once
// The agents' colours, sized to how many there are: the scene's render.palette when it has one
// (cycled), else matplotlib's tab10 up to 10 agents, 20 perceptually spaced colours up to 20
// (tools/palette.py), and beyond that a continuous colormap over the agents' numbers, which the
// figure explains with a colour bar (no legend can name 64 lines). The frames use the same colours.

#include <cstdint>
#include <span>

#include "vipro/figure/figure.hpp"

namespace vipro::figure {

inline constexpr std::int32_t max_qualitative = 20;  // agents with colours of their own

// agent i's colour of `count` agents
Colour agent_colour(std::span<const Colour> palette, std::int32_t i, std::int32_t count);
// the colours run along a colormap (count > 20 without a palette of the scene's): the figure gets a colour bar
bool continuous_colours(std::span<const Colour> palette, std::int32_t count);
// a palette of the scene's too short for `count` agents: its colours repeat
bool colours_repeat(std::span<const Colour> palette, std::int32_t count);
// the colormap at t in [0, 1] (agent 0 at 0, the last at 1): dark blue through green to light yellow
Colour colormap(double t);

}  // namespace vipro::figure
