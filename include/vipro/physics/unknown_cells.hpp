#pragma once
// The unknown cells of a [physics.map] image (grey: occupancy between free_threshold and
// occupied_threshold). They are no wall: Box2D and the navigator's plan grid see only the occupied
// cells, so robots drive across unknown space (as ROS planners do with allow_unknown). A robot
// put on one, though, stands where the map does not say there is floor: the load warns (layout.cpp).

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

// p on an unknown cell of the scene's map (a point on a border between cells belongs to the cell
// above and to the right of it, the image's last row and column taking their outer borders);
// false without a map or off its image
bool on_unknown_cell(const PhysicsDef& physics, Vec2 p);

}  // namespace vipro::physics
