#pragma once
// The go-to-target law of a differential-drive robot (pure: no Box2D).
//
//   ρ = |target - p|, α = angle to the target - θ, wrapped to (-π, π]
//   v = k_distance · ρ · cos α
//       (negative when the target is behind: the robot reverses instead of turning around, and
//       has no speed while the target is abeam, so it turns on the spot first: no circling)
//   ω = k_heading · β · min(1, ρ / position_tolerance),  β = α folded onto the nearer axis,
//       in (-π/2, π/2]  (the front or the rear turns towards the target; near the target ω fades
//       out, so position noise at ρ ≈ 0 cannot spin the robot)
//   wheels: v_l = v - ω b/2, v_r = v + ω b/2, both scaled by one factor to max_wheel_speed
//       (this saturates v and ω together, keeping the curvature ω / v)
//
// There is no dead band: small target changes (feedback coupling) are driven, and ρ decays
// exponentially with rate k_distance once the robot is aligned.

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

struct WheelCommand {
  double left = 0.0;   // m/s, set speed of the left wheel
  double right = 0.0;  // m/s
};

WheelCommand go_to(const Pose& pose, Vec2 target, const RobotsDef& def);

// a bearing α in (-π, π] folded onto the nearer axis, in (-π/2, π/2]: the turn that points the
// front or the rear, whichever is closer, at the target
inline double fold_bearing(double alpha) {
  constexpr double half_pi = 1.5707963267948966, pi = 3.141592653589793;
  return alpha > half_pi ? alpha - pi : alpha <= -half_pi ? alpha + pi : alpha;
}

}  // namespace vipro::physics
