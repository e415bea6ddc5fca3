#pragma once
// Whether the navigator can find a way to every [[robot]] goal, checked at load: a goal in a closed
// pen, behind a wall without a gap, or past gaps narrower than the planner's clearance would
// otherwise be driven at for the whole run (every plan failing: metrics' failed_plans). Pure: no Box2D.
//
// Only robots with goals under controller = "navigate" in a scene with obstacles: without
// obstacles the navigator plans nothing (the empty arena is convex), "direct" plans nothing (such
// a robot stops against the wall: the verdict's "stuck"), and a robot that tracks the consensus
// has a target that moves. The check uses the navigator's own grid (plan_grid.hpp, the same
// arena, clearance and resolution) and its connected regions (plan_regions.hpp), so it refuses
// exactly the goals plan() finds no way to: goal 0 from the robot's start, goal k from goal k - 1
// (where the robot stands when it sets off for goal k; a goal in a blocked cell near a wall is
// approached from its nearest free cell, as plan() does, and is no error; unless the straight way
// between them crosses an obstacle or passes closer than the chassis' reach, which only coarse,
// conservative cells allow: a pen smaller than a cell is blocked whole).

#include <cstdint>
#include <span>
#include <string>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/physics_def.hpp"

namespace vipro::physics {

struct UnreachableGoal {
  std::int32_t robot = -1;  // -1: every goal can be reached
  std::int32_t goal = -1;   // its index in the robot's goals
  std::string message;
};

// starts: every robot's start, as check_layout computes them
UnreachableGoal unreachable_goal(const PhysicsDef& physics, const RobotsDef& robots, const Arena& arena,
                                 std::span<const Vec2> starts);

}  // namespace vipro::physics
