#pragma once
// The turn guard: a box chassis sweeps its diagonal when it turns, so two robots whose centres are
// closer than twice the chassis' reach can touch by turning on the spot, which neither ORCA's discs
// nor the braking guard (a bound on speeds along the line between the centres) sees. Random starts
// put robots that close (a rendezvous from drawn states), and there the go-to law's first act is
// to turn towards the target.
//
// The gap between two boxes is measured by the separating-axis test: the largest separation of
// their projections on the four edge normals (a lower bound of their true distance, exact when
// one edge faces the other). A turn that would leave a gap under `needed` and smaller than the gap
// now is blocked: the robot keeps its heading and, if it was not moving, drives away from that
// neighbour along its heading until it has room to turn. Turns that open the gap always pass, so
// two robots already too close can still part. Pure.

#include <span>

#include "vipro/physics/robot.hpp"

namespace vipro::navigation {

struct BoxShape {
  double half_length;  // m, along the heading
  double half_width;   // m, across
};

// the separating-axis gap between two boxes of `shape` at poses a and b (m; negative: overlap)
double box_gap(const physics::Pose& a, const physics::Pose& b, BoxShape shape);

struct TurnVerdict {
  bool blocked = false;
  double away = 1.0;  // +1: forward along the heading leads away from the first blocking neighbour, -1: backward
};

// whether turning `pose` by `turn` rad (held, the rest of the motion left out) brings it closer
// than `needed` to any of `others`
TurnVerdict judge_turn(const physics::Pose& pose, double turn, std::span<const physics::Pose> others, BoxShape shape,
                       double needed);

}  // namespace vipro::navigation
