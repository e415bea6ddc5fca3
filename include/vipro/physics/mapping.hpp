#pragma once
// Consensus states <-> robot positions ([robots] mapping). Pure: no Box2D.
//
//   lanes (1-D state): robot i drives on lane y_i; target (origin_x + scale x_i, y_i), lanes
//                      lane_spacing apart and centred on origin_y.
//   plane (2-D state): target = origin + scale (x_i, y_i) + offset_i; the offsets place the robots
//                      in a formation around the consensus point so that they meet without piling up.
//
// Formation slots: robot i takes slot i (assignment = "fixed"), and starts on its target; or the
// slots are assigned (assignment = "optimal", see navigation/assignment.hpp) and the robots start
// on the points their states stand for, with their slots still to reach.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

class TargetMap {
 public:
  TargetMap(const RobotsDef& def, std::int32_t robots);

  std::int32_t robots() const { return static_cast<std::int32_t>(slot_.size()); }
  // target of robot i for the state coordinates x (state[c] = x_c(i))
  Vec2 target(std::int32_t i, double x, double y) const;
  // the state a robot's measured position stands for (inverse of target)
  void to_state(std::int32_t i, const Pose& p, double& x, double& y) const;
  // where robot i starts for the initial state (x, y), or its [[robot]] start
  Vec2 start(std::int32_t i, double x, double y) const;
  Vec2 offset(std::int32_t i) const { return slots_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(i)])]; }
  // the formation's slots: offsets from the consensus point (or the lanes' offsets), metres
  std::span<const Vec2> slots() const { return slots_; }
  // the point of the plane the state (x, y) stands for, without a slot
  Vec2 point(double x, double y) const { return {def_.origin_x + def_.scale * x, def_.origin_y + def_.scale * y}; }
  // the points the arena is fitted round (fit_arena): the starts, the [[robot]] goals, and with
  // assignment = "optimal" the formation round the starts' mean as well, since the robots start
  // off their slots
  std::vector<Vec2> arena_points(std::span<const Vec2> starts) const;
  // slot_of[i]: robot i's slot, a permutation of 0 .. robots - 1
  void assign(std::vector<std::int32_t> slot_of);

 private:
  RobotsDef def_;
  std::vector<Vec2> slots_;         // lane (0, y_i) or formation offset, metres            (robots)
  std::vector<std::int32_t> slot_;  // robot i's slot                                      (robots)
};

}  // namespace vipro::physics
