#pragma once
// Right of way between two robots jammed head-on (their preferred velocities opposed): one fixed
// convention for everyone, so that a counterflow through a door or a corridor has a side that
// goes and a side that backs off, however the two queues met. The robot heading further east (+x)
// goes; heading equally far east, the one heading further north. Like "keep right", it depends on
// nothing but the two robots' own wishes, so both reach the same verdict. Pure.

#include "vipro/physics/geometry.hpp"

namespace vipro::navigation {

// whether a robot that wants `mine` gives way to one that wants `theirs`: only when the two are
// opposed (mine · theirs < 0) and theirs comes first in the convention
bool gives_way(physics::Vec2 mine, physics::Vec2 theirs);

}  // namespace vipro::navigation
