#pragma once
// Definitions of the Box2D co-simulation ([physics], [robots]). Plain structs with defaults, parsed
// and validated by the scene loader; the physics module (the only one that includes Box2D) reads
// them. Units are SI: metres, seconds, kilograms, newtons.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vipro/physics/robot.hpp"

namespace vipro::physics {

enum class Coupling {
  reference,  // the consensus runs on its own states and the robots track them
  feedback,   // each update uses the robots' measured positions (their lag adds to the delay)
};

// A static obstacle in the arena's frame (metres): `[[obstacle]]` tables, and the merged boxes of
// a map's occupied cells.
enum class ObstacleShape { box, circle, polygon, polyline };
struct Obstacle {
  ObstacleShape shape = ObstacleShape::box;
  std::vector<Vec2> points;  // box: its 4 corners; polygon: convex, counter-clockwise; polyline: its vertices
  Vec2 center;               // circle (and the box's centre)
  double radius = 0.0;       // circle
};

// An occupancy map read at load (`[physics.map]`, the ROS map_server convention)
struct MapInfo {
  std::string image;              // as the scene names it
  double resolution = 0.05;       // m per pixel
  double origin_x = 0.0, origin_y = 0.0;  // m: the world position of the image's lower-left corner
  std::int32_t width = 0, height = 0;     // pixels
  std::int64_t occupied_cells = 0;
  std::int32_t boxes = 0;         // the static fixtures they became
  // the unknown cells (occupancy between free_threshold and occupied_threshold: grey), row-major
  // from the image's top row; shared, as a model is copied (a sweep's runs); null when there are none.
  // No wall: paths and bodies cross them; a robot that starts or ends on one gets a warning.
  std::shared_ptr<const std::vector<bool>> unknown;
  std::int64_t unknown_cells = 0;
};

// Sensing and actuation noise ([sensing]), all counter-based draws of the scene's seed: the
// measured pose is the true one plus odometry drift (a random walk, m/√s) plus white noise; the
// wheels' set speeds get white noise every Box2D step. Zero everywhere: no noise at all.
struct SensingDef {
  double position_noise = 0.0;  // σ, m, per coordinate
  double heading_noise = 0.0;   // σ, rad
  double odometry_drift = 0.0;  // m/√s: the drift's σ after t seconds is odometry_drift · √t
  double wheel_noise = 0.0;     // σ, m/s, on each wheel's set speed
  std::uint64_t seed = 0;       // the scene's seed
  bool any() const { return position_noise > 0.0 || heading_noise > 0.0 || odometry_drift > 0.0 || wheel_noise > 0.0; }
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
  std::vector<Obstacle> obstacles;       // [[obstacle]] tables, then the map's boxes
  SensingDef sensing;
  std::optional<MapInfo> map;
};

enum class Mapping {
  lanes,  // 1-D state: robot i on its own lane, target (origin_x + scale x_i, lane_y_i)
  plane,  // 2-D state: target = origin + scale x_i + formation offset_i
};

enum class Shape { box, disc };
enum class Formation { none, circle, grid, custom };

enum class ControllerKind {
  direct,    // drive straight at the target (the go-to law of controller.hpp)
  navigate,  // follow a path planned around the obstacles, avoiding the other robots (ORCA)
};

enum class Assignment {
  fixed,    // robot i takes formation slot i, and starts on it
  optimal,  // robots start where their states put them; slots minimise the total squared travel
};

// A [[robot]] table: where one robot starts and where it goes. A robot with goals drives to them
// in order (its target is its current goal, not its state's) and is not coupled to the consensus;
// its state still runs in the protocol with the others'.
struct RobotPlan {
  std::optional<Vec2> start;  // m; none: where its initial state puts it
  double heading = 0.0;       // rad at the start (the scene gives degrees)
  std::vector<Vec2> goals;    // m, visited in order; empty: the robot tracks its state's target
};

enum class StartRule {
  drawn,  // robots start where the initial states put them; one inside an obstacle refuses the scene
  free,   // a drawn start inside an obstacle, across a wall or on another robot is drawn again
};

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
  ControllerKind controller = ControllerKind::direct;  // the scene's default: navigate in the plane
  // navigate: the footprint is a disc of body reach + safety_margin, for planning and avoidance
  double safety_margin = 0.03;    // m
  double time_horizon = 2.0;      // s: ORCA avoids contacts within this time
  double plan_resolution = 0.05;  // m per cell of the planning grid
  double replan_distance = 0.2;   // m the target may move before the path is planned again
  std::int32_t max_neighbours = 10;  // the nearest robots ORCA avoids
  Assignment assignment = Assignment::fixed;
  StartRule start = StartRule::drawn;  // what a drawn start that does not fit becomes
  double assignment_interval = 0.0;  // s between recomputed assignments (optimal); 0: once, at the start
  // the physical verdict: a robot within 2 position_tolerance of its target is at it; one that is
  // not, and has not come closer to a target that stayed put for stuck_time, is stuck
  double stuck_time = 5.0;      // s
  // [[robot]] tables: one plan per robot (network.agents of them), or none at all
  std::vector<RobotPlan> plans;
  const RobotPlan* plan(std::int32_t i) const {
    return static_cast<std::size_t>(i) < plans.size() ? &plans[static_cast<std::size_t>(i)] : nullptr;
  }
  bool has_goals(std::int32_t i) const { return plan(i) && !plan(i)->goals.empty(); }
  // every one of `robots` drives to [[robot]] goals: none tracks the consensus, whatever the coupling
  bool all_have_goals(std::int32_t robots) const {
    for (std::int32_t i = 0; i < robots; ++i)
      if (!has_goals(i)) return false;
    return robots > 0;
  }
  double at_target() const { return 2.0 * position_tolerance; }
};

// how the robots and the consensus were coupled in a run, for metrics.json and the captions:
// `reference` or `feedback` for the robots without goals, `none` when every robot has goals
inline const char* coupling_name(Coupling c, const RobotsDef& robots, std::int32_t agents) {
  if (robots.all_have_goals(agents)) return "none";
  return c == Coupling::reference ? "reference" : "feedback";
}

}  // namespace vipro::physics
