#pragma once
// Consensus states <-> robot positions ([robots] mapping). Pure: no Box2D.
//
//   lanes (1-D state): robot i drives on lane y_i; target (origin_x + scale x_i, y_i), lanes
//                      lane_spacing apart and centred on origin_y.
//   plane (2-D state): target = origin + scale (x_i, y_i) + offset_i; the offsets place the robots
//                      in a formation around the consensus point so that they meet without piling up.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

class TargetMap {
 public:
  TargetMap(const RobotsDef& def, std::int32_t robots);

  std::int32_t robots() const { return static_cast<std::int32_t>(offset_.size()); }
  // target of robot i for the state coordinates x (state[c] = x_c(i))
  Vec2 target(std::int32_t i, double x, double y) const;
  // the state a robot's measured position stands for (inverse of target)
  void to_state(std::int32_t i, const Pose& p, double& x, double& y) const;
  Vec2 offset(std::int32_t i) const { return offset_[static_cast<std::size_t>(i)]; }

 private:
  RobotsDef def_;
  std::vector<Vec2> offset_;  // lane (0, y_i) or formation offset, metres         (robots)
};

}  // namespace vipro::physics
