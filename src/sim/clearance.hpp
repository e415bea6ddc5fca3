#pragma once
// Internal to sim: how close the robots came to each other and to the walls and obstacles, over the
// rows of a run (metrics.json physics.min_robot_distance, min_robot_clearance, min_wall_clearance).
// A robot is its bounding disc here (body_reach: the box's half diagonal, the disc's radius), so a
// clearance >= 0 means no two robots, whichever way they faced, and no robot and wall touched.

#include <limits>
#include <span>
#include <vector>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::sim::detail {

class ClearanceWatch {
 public:
  ClearanceWatch(const physics::PhysicsDef& physics, const physics::RobotsDef& robots, const physics::Arena& arena);

  // one row: the robots' true poses
  void observe(std::span<const physics::RobotSample> robots);

  // the smallest centre distance between two robots (infinite with fewer than two)
  double min_robot_distance() const { return min_pair_; }
  // that distance minus the chassis' bounding diameter
  double min_robot_clearance() const { return min_pair_ - 2.0 * reach_; }
  // the smallest distance from a centre to a wall or obstacle, minus the chassis' reach
  double min_wall_clearance() const { return min_wall_ - reach_; }

 private:
  double closest_pair(std::span<const physics::RobotSample> robots, double below);
  double nearest_wall(physics::Vec2 p, double below) const;

  const physics::PhysicsDef& physics_;
  physics::Arena arena_;
  double reach_ = 0.0;
  std::vector<physics::Bounds> bounds_;  // of each obstacle: a lower bound on the distance to it
  std::vector<std::size_t> order_;       // the robots along x, kept from row to row (nearly sorted)
  std::vector<double> xs_, ys_;          // this row's centres, compact
  double min_pair_ = std::numeric_limits<double>::infinity();
  double min_wall_ = std::numeric_limits<double>::infinity();
};

}  // namespace vipro::sim::detail
