#pragma once
// Checks of where a scene puts its robots, run when the scene loads: a start outside the walls is
// an error, as are [[robot]] starts and goals outside the walls or inside an obstacle and [[robot]]
// starts closer than the chassis' bounding diameter to another start, and [[robot]] goals the
// navigator finds no path to (goal_paths.hpp); slots on top of each other, targets that may leave
// the arena, a wheel servo that overshoots and robots on a map's unknown cells are warnings. Pure: no Box2D.

#include <span>
#include <string>
#include <vector>

#include "vipro/physics/physics_def.hpp"

namespace vipro::physics {

struct LayoutReport {
  std::string error;      // "" when the robots fit
  std::string error_key;  // the [physics] key the error belongs to: "arena_width" or "arena_height"; "start"
                          // for a start beyond ±1e6 m (the initial states' or robots.scale's)
  std::int32_t obstacle = -1;  // or the obstacle it belongs to (its index in physics.obstacles)
  std::int32_t robot = -1;     // or the robot whose [[robot]] table it belongs to, at robot_key
  std::string robot_key;       // "start", or "goals" for its goal goal_index (`goal` or an entry of `goals`)
  std::int32_t goal_index = -1;
  std::vector<std::string> warnings;
  // warnings the scene prints at a position: at robot `robot`'s [[robot]] key (robot_key,
  // goal_index as above), or at [physics.map] when robot is -1
  struct Located {
    std::int32_t robot = -1;
    std::string robot_key;
    std::int32_t goal_index = -1;
    std::string message;
  };
  std::vector<Located> located_warnings;
};

// x0: the initial state, coordinate-major (D x N); D = 1 (lanes) or 2 (plane)
LayoutReport check_layout(const PhysicsDef& physics, const RobotsDef& robots, std::int32_t agents,
                          std::span<const double> x0);

}  // namespace vipro::physics
