#pragma once
// Definitions of the Box2D co-simulation ([physics], [robots]). Plain structs with defaults, parsed
// and validated by the scene loader; the physics module (the only one that includes Box2D) reads
// them. Units are SI: metres, seconds, kilograms, newtons.

#include <cstdint>
#include <utility>
#include <vector>

namespace vipro::physics {

enum class Coupling {
  reference,  // the consensus runs on its own states and the robots track them
  feedback,   // each update uses the robots' measured positions (their lag adds to the delay)
};

struct PhysicsDef {
  bool enabled = true;                   // false: the consensus alone, no robots
  Coupling coupling = Coupling::reference;
  double period = 0.05;                  // s of robot time per consensus step; > 0
  std::int32_t substeps = 4;             // Box2D steps per consensus step (dt = period / substeps)
  std::int32_t velocity_iterations = 8;  // Box2D solver iterations; 1..100
  std::int32_t position_iterations = 3;  // Box2D solver iterations; 1..100
  double arena_width = 0.0;              // m; 0: fit the initial targets plus arena_margin
  double arena_height = 0.0;             // m; 0: fit the initial targets plus arena_margin
  double arena_margin = 1.0;             // m around the initial targets when the arena is fitted
  double gravity = 9.81;                 // m/s², for the wheels' friction limits (the world is top-down)
};

enum class Mapping {
  lanes,  // 1-D state: robot i on its own lane, target (origin_x + scale x_i, lane_y_i)
  plane,  // 2-D state: target = origin + scale x_i + formation offset_i
};

enum class Shape { box, disc };
enum class Formation { none, circle, grid, custom };

struct RobotsDef {
  Mapping mapping = Mapping::lanes;
  // mapping from state units to metres
  double scale = 0.25;          // m per state unit
  double origin_x = 0.0;        // m: where state 0 lies
  double origin_y = 0.0;        // m
  double lane_spacing = 0.4;    // lanes: m between lanes, centred on origin_y
  Formation formation = Formation::circle;  // plane: offsets that keep robots apart at rendezvous
  double formation_spacing = 0.4;           // plane: m between neighbours in the formation
  std::vector<std::pair<double, double>> offsets;  // plane, formation = "custom": one per robot (m)
  // body
  Shape shape = Shape::box;
  double length = 0.20;         // m, box chassis along the heading
  double width = 0.15;          // m, box chassis across
  double radius = 0.10;         // m, disc chassis
  double mass = 1.5;            // kg
  double wheel_base = 0.14;     // m between the two wheels, on an axle through the centre
  double max_wheel_speed = 0.5; // m/s at each wheel's contact point
  double max_wheel_accel = 2.0; // m/s², rate limit on each wheel's set speed
  double wheel_force = 6.0;     // N, the most a wheel's servo pushes (its traction)
  double wheel_gain = 20.0;     // N per m/s of wheel speed error
  double lateral_friction = 0.8;  // μ: the no-slip impulse is at most μ m g dt, so robots skid in collisions
  double restitution = 0.1;     // of chassis collisions
  double friction = 0.3;        // between chassis (and walls)
  // go-to-target controller
  double k_distance = 1.5;      // 1/s: v = k_distance · ρ (saturated)
  double k_heading = 4.0;       // 1/s: ω = k_heading · α
  double position_tolerance = 0.005;  // m: a robot stops within this of its target
  // the physical verdict: a robot within 2 position_tolerance of its target is at it; one that is
  // not, and has not come closer to a target that stayed put for stuck_time, is stuck
  double stuck_time = 5.0;      // s
  double at_target() const { return 2.0 * position_tolerance; }
};

}  // namespace vipro::physics
