#pragma once
// The Box2D world of differential-drive robots. Box2D stays behind this class (pimpl): callers see
// robot indices, vipro's Pose and plain statistics.
//
// Each robot is a chassis body (box or disc) in a zero-gravity top-down world with sleeping off.
// Two wheels on an axle through the centre are force servos towards their set speeds, applied at
// their contact points; a no-slip impulse cancels the axle's sideways velocity each Box2D step,
// limited to μ m g dt so that robots skid in collisions instead of teleporting. Arena walls are
// static edges. The controller (controller.hpp, given by the caller) is updated once per period,
// before the period's Box2D steps, and commands the wheels every Box2D step with the fixed
// dt = period / substeps.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/controller.hpp"
#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

struct WorldStats {
  std::int64_t robot_contacts = 0;  // robot-robot contacts begun
  std::int64_t wall_contacts = 0;   // robot-wall contacts begun
  double max_wheel_force = 0.0;     // N, the largest servo force any wheel applied
  double max_penetration = 0.0;     // m, the deepest a robot overlapped a wall or obstacle after any Box2D step
  std::vector<double> path_length;  // m per robot                                 (robots)
};

class World {
 public:
  // robots start at rest at `start`, each with its target where it stands, steered by `controller`
  World(const PhysicsDef& physics, const RobotsDef& robots, std::span<const Pose> start, const Arena& arena,
        std::unique_ptr<Controller> controller);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  std::int32_t robots() const;
  void set_target(std::int32_t i, Vec2 target);
  // moves robot i to `pose` at rest, its wheels stopped (a study's intervention between periods)
  void place(std::int32_t i, const Pose& pose);
  // one consensus period: `substeps` times (controller, wheel forces, no-slip, Box2D step)
  void advance();
  double time() const;  // s of robot time
  std::span<const RobotSample> samples() const;  // every robot after the last advance (robots)
  const WorldStats& stats() const;
  const Arena& arena() const;
  const Controller& controller() const;  // its routes, for the frames

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vipro::physics
