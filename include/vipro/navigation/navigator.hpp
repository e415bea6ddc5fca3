#pragma once
// The "navigate" controller: each robot follows a path planned around the static obstacles and
// avoids the other robots with ORCA, as a differential-drive robot can. Pure: no Box2D.
//
// Once per consensus period (update):
//   1. path: planned on the PlanGrid (obstacles inflated by the footprint) when there are
//      obstacles, again whenever the target has moved more than replan_distance from the goal the
//      path was planned for (a smaller move only moves its last waypoint); waypoints are dropped as
//      the robot reaches them or sees the next one. Without obstacles the path is the target.
//   2. preferred velocity: towards the next waypoint at full speed, slowing as k_distance · ρ on
//      the last leg.
//   3. ORCA (orca.hpp) against the max_neighbours nearest robots within reach (NeighbourGrid),
//      each a disc of the footprint's radius, horizon time_horizon, and against the nearest
//      points of the obstacles and arena walls within reach (horizon time_horizon / 2, the whole
//      avoidance the robot's); the walls' half-planes come first. When ORCA has to override the
//      go-to law the preferred velocity is turned 20° clockwise first, one convention for all
//      robots, so that a symmetric jam becomes a roundabout: the holonomic velocity u.
//   4. differential drive: a robot only moves along its heading. If the go-to law towards the
//      waypoint (controller.hpp) already moves it inside every ORCA half-plane, it drives with that
//      law, every Box2D step, exactly as "direct" would. Otherwise it turns towards u at
//      ω = k_heading · β (β folded so the front or the rear leads, as in the go-to law) and moves
//      along its heading at the speed s closest to u's component there with s · heading inside
//      every half-plane and |s| + |ω| b/2 <= max_wheel_speed, so neither wheel exceeds its limit;
//      if no such s exists, the s that violates the worst half-plane least.
//   5. parked robots give way: a robot held up for jam_seconds (its velocity towards its waypoint
//      under a tenth of the top speed while it wants at least half of it) is jammed; a robot
//      within its footprint of its target is parked. A jammed robot leaves the parked ones out of
//      its program (the guard still keeps them apart), and a parked robot takes all of the
//      avoidance of a jammed one, as if it came on at its preferred velocity: it steps aside and
//      comes back. (A robot whose slot lies beyond a finished formation no longer waits outside
//      it for ever.) Robots under way keep sharing the avoidance half and half. Two jammed robots
//      head-on (their preferred velocities opposed, closer than twice `keep`): the one without
//      the right of way (right_of_way.hpp: the one heading further east goes) backs off along
//      the way it came, at half speed, for back_off_seconds, so a counterflow in a door drains
//      one side at a time.
//   6. the braking guard (braking_guard.hpp), every Box2D step: whichever command 4 chose, its
//      forward speed is cut so that no robot closes on a neighbour faster than it could brake
//      before their centres are `keep` apart: twice the chassis' bounding radius plus the safety
//      margin (Box2D gives a box a 1 cm skin, so two boxes touch from 2 · reach + 2 cm; ORCA's
//      discs are the footprint's, a margin wider still, but hold only for robots that follow
//      ORCA's velocity at once, which a differential drive turning first does not).
//   7. the turn guard (turn_guard.hpp), every Box2D step, for box chassis: a turn that would bring
//      the box within turn_needed of a neighbour closer than twice the reach (and nearer than it
//      is now) is not made; a robot so held drives away from that neighbour along its heading.
//
// Everything is computed from the robots' measured poses.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vipro/navigation/braking_guard.hpp"
#include "vipro/navigation/neighbour_grid.hpp"
#include "vipro/navigation/orca.hpp"
#include "vipro/navigation/plan_grid.hpp"
#include "vipro/navigation/turn_guard.hpp"
#include "vipro/physics/arena.hpp"
#include "vipro/physics/controller.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/physics_def.hpp"

namespace vipro::navigation {

struct NavigationStats {
  std::int64_t plans = 0;         // paths planned
  std::int64_t failed_plans = 0;  // of them, with no free way (the robot then heads straight on)
  std::int64_t avoiding = 0;      // robot-periods in which ORCA overrode the go-to law
};

class Navigator final : public physics::Controller {
 public:
  Navigator(const physics::PhysicsDef& physics, const physics::RobotsDef& robots, const physics::Arena& arena,
            std::size_t count);

  // once per period, with every robot's state and target
  void update(std::span<const physics::RobotSample> robots) override;
  // every Box2D step: robot i's wheel set speeds at its present pose
  physics::WheelCommand command(std::size_t i, const physics::Pose& pose) const override;
  // the waypoints still ahead of robot i, its target last
  std::span<const Vec2> route(std::size_t i) const override { return robots_[i].route; }
  double footprint() const { return footprint_; }  // m: the disc's radius
  const NavigationStats& stats() const { return stats_; }

 private:
  struct Robot {
    std::vector<Vec2> route;
    Vec2 planned_for;              // the target the route was planned for
    bool planned = false;
    bool follow = true;            // drive with the go-to law towards route.front()
    physics::WheelCommand wheels;  // otherwise these set speeds for the period
    std::int32_t stalled = 0;      // periods held up (5. above), counted down as it moves
    bool jammed = false, parked = false;
    std::int32_t backing = 0;      // periods still to back off, giving way (5. above)
  };

  void follow_path(std::size_t i, const physics::RobotSample& r);
  // on the last leg to a [[robot]] table's goal, which stays put: arrival.hpp's braking approach
  bool fixed_goal(std::size_t i) const;
  // the go-to law towards route.front(), or arrive() on a fixed goal
  physics::WheelCommand drive(std::size_t i, const physics::Pose& pose) const;
  Vec2 preferred(std::size_t i, const physics::RobotSample& r) const;
  void avoid(std::size_t i, const physics::RobotSample& r, Vec2 u, std::span<const HalfPlane> planes);
  void wall_planes(const Disc& robot);  // the obstacles and arena walls within reach, into planes_
  void guard(std::size_t i);             // robot i's braking bounds against near_, into approaches_
  void wall_guard(std::size_t i);  // the walls robot i's braking guard sees, into near_walls_
  // `speed` bounded so that the robot at `pose` keeps wall_keep_ from each of `walls`
  double wall_guarded(double speed, const physics::Pose& pose, std::span<const std::size_t> walls) const;
  // `speed` at `pose` bounded by the braking guard's `bounds` and `walls`
  double bounded(double speed, const physics::Pose& pose, std::span<const Approach> bounds,
                 std::span<const std::size_t> walls) const;
  void judge_jam(std::size_t i, const physics::RobotSample& r);  // 5.: jammed, parked
  bool in_passage(std::size_t i) const;  // a wall or obstacle within 2 keep_ of robot i (5.)
  void give_way(std::size_t i);                                   // 5.: backing
  HalfPlane pair_plane(std::size_t i, std::size_t j) const;      // i's avoidance of j

  physics::RobotsDef def_;
  double period_;
  double footprint_;
  std::unique_ptr<PlanGrid> grid_;  // none without obstacles
  std::vector<physics::Obstacle> walls_;  // the obstacles and the arena's four walls
  std::vector<physics::Bounds> wall_bounds_;
  NeighbourGrid neighbours_;
  std::vector<Robot> robots_;
  std::vector<Vec2> positions_;
  std::vector<Disc> discs_;
  std::vector<Vec2> intended_;  // every robot's preferred velocity: what it does when nothing is in the way
  std::vector<std::size_t> near_;
  std::vector<HalfPlane> planes_;
  double keep_;                            // m between centres the braking guard keeps
  double wall_keep_;                       // m from a centre to a wall
  double wall_range_;                      // m beyond wall_keep_ from which a full-speed robot can stop
  std::vector<std::size_t> near_walls_;    // every robot's walls for the guard, robot by robot
  std::vector<std::size_t> walls_begin_;   // robot i's are [begin[i], begin[i + 1])  (robots + 1)
  std::vector<Approach> approaches_;       // every robot's braking bounds, robot by robot
  std::vector<std::size_t> approach_begin_;  // robot i's are [begin[i], begin[i + 1])  (robots + 1)
  bool box_ = false;                         // the turn guard (turn_guard.hpp) is for box chassis
  BoxShape shape_{};
  std::vector<physics::Pose> poses_;         // every robot's measured pose at the update
  std::vector<double> speeds_;               // and its forward speed (m/s)
  std::vector<double> turn_rates_;           // and its turn rate (rad/s)
  double guard_range_ = 0.0;                 // m between centres within which the braking guard binds
  std::vector<NeighbourGrid::Near> within_;  // guard(): the robots within the grid's radius
  std::vector<std::pair<double, std::size_t>> guarded_;  // and those within guard_range_, nearest first
  std::vector<physics::Pose> close_;         // the neighbours a turn could touch, robot by robot
  std::vector<std::size_t> close_begin_;     // robot i's are [begin[i], begin[i + 1])  (robots + 1)
  NavigationStats stats_;
};

}  // namespace vipro::navigation
