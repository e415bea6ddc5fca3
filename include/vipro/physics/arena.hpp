#pragma once
// The arena the robots live in: fitted around their start positions or of a set size. Pure: no
// Box2D, shared by the scene loader (which checks the layout) and the physics world.

#include <span>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

struct Arena {
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;  // m
};

// half the chassis' largest extent: the disc's radius, half the box's diagonal
double body_reach(const RobotsDef& robots);

// m: the skin (b2_polygonRadius) Box2D 2.4 puts round every polygon: two boxes touch from a gap
// of twice this (a disc has none)
constexpr double box_skin = 0.01;

// the distance between two robots' centres below which their bodies may touch, whichever way they
// face: the bounding diameter, plus both skins for boxes
double touch_distance(const RobotsDef& robots);

// the distance from a robot's centre to a wall or obstacle below which its body may touch it,
// whichever way it faces: its reach plus the skins between them, the box's and the wall's (every
// Box2D shape of a wall has one but a circle obstacle's b2CircleShape)
double wall_touch_distance(const RobotsDef& robots, bool circle_obstacle);

// the walls: the box around the initial targets and the obstacles plus arena_margin and the body,
// or of arena_width x arena_height (when set) centred on that box
Arena fit_arena(const PhysicsDef& physics, const RobotsDef& robots, std::span<const Vec2> targets);

}  // namespace vipro::physics
