#pragma once
// What steers the robots (pure: no Box2D): the Controller seam World calls, the go-to-target law
// of a differential-drive robot, and the "direct" controller that is that law alone.
//
// The go-to-target law:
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

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

struct WheelCommand {
  double left = 0.0;   // m/s, set speed of the left wheel
  double right = 0.0;  // m/s
};

WheelCommand go_to(const Pose& pose, Vec2 target, const RobotsDef& def);

// The seam between the physics and what steers the robots. World calls update() once per
// consensus period, before the period's Box2D steps, with every robot's sample (its measured pose,
// its target), and command() for every robot at every Box2D step, with the pose the robot believes
// it has. The simulation picks the controller (src/sim/robots.hpp): DirectController below for
// "direct", navigation::Navigator for "navigate"; physics knows neither.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void update(std::span<const RobotSample> robots) = 0;
  // robot i's wheel set speeds at `pose`
  virtual WheelCommand command(std::size_t i, const Pose& pose) const = 0;
  // the waypoints still ahead of robot i, its target last; empty for a controller that plans none
  virtual std::span<const Vec2> route(std::size_t /*i*/) const { return {}; }
};

// controller = "direct": the go-to law straight at each robot's target, every Box2D step
class DirectController final : public Controller {
 public:
  explicit DirectController(const RobotsDef& def) : def_(def) {}
  void update(std::span<const RobotSample> robots) override;  // keeps the period's targets
  WheelCommand command(std::size_t i, const Pose& pose) const override { return go_to(pose, targets_[i], def_); }

 private:
  RobotsDef def_;
  std::vector<Vec2> targets_;  // (robots)
};

// a bearing α in (-π, π] folded onto the nearer axis, in (-π/2, π/2]: the turn that points the
// front or the rear, whichever is closer, at the target
inline double fold_bearing(double alpha) {
  constexpr double half_pi = std::numbers::pi / 2.0, pi = std::numbers::pi;
  return alpha > half_pi ? alpha - pi : alpha <= -half_pi ? alpha + pi : alpha;
}

}  // namespace vipro::physics
