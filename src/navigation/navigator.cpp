#include "vipro/navigation/navigator.hpp"

#include <algorithm>
#include <cmath>

#include "vipro/navigation/arrival.hpp"
#include "vipro/navigation/right_of_way.hpp"
#include "vipro/physics/obstacles.hpp"

namespace vipro::navigation {

namespace {

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// held up this long, a robot is jammed (and counts down as fast once it moves again)
constexpr double jam_seconds = 2.0;
// the distance from its goal at whose arrival speed a robot counts as under way (judge_jam)
constexpr double jam_reference_distance = 1.0;

// a robot that gives way backs off this long, at half speed along the way it came
constexpr double back_off_seconds = 4.0;

// m: the least separating-axis gap a turn may leave between two boxes. Box2D gives each polygon a
// 1 cm skin, so two touch from a 2 cm gap; the rest is for the neighbour's own turn meanwhile.
constexpr double turn_needed = 0.035;

// m: the least a robot's centre keeps from a wall beyond its chassis' reach: Box2D's two 1 cm
// skins (the chassis' and the wall's) and 5 mm for the wheel noise of a period
constexpr double wall_skin = 0.025;

// 20 degrees
constexpr double keep_right_cos = 0.9396926207859084, keep_right_sin = 0.3420201433256687;

}  // namespace

Navigator::Navigator(const physics::PhysicsDef& physics, const physics::RobotsDef& robots, const physics::Arena& arena,
                     std::size_t count)
    : def_(robots),
      period_(physics.period),
      footprint_(plan_clearance(robots)),
      robots_(count),
      positions_(count),
      discs_(count),
      intended_(count),
      keep_(2.0 * physics::body_reach(robots) + robots.safety_margin),
      wall_keep_(physics::body_reach(robots) + wall_skin),
      wall_range_(robots.max_wheel_speed * robots.max_wheel_speed / robots.max_wheel_accel + robots.max_wheel_speed * physics.period),
      walls_begin_(count + 1, 0),
      approach_begin_(count + 1, 0),
      box_(robots.shape == physics::Shape::box),
      shape_{robots.length / 2.0, robots.width / 2.0},
      poses_(count),
      speeds_(count),
      turn_rates_(count),
      close_begin_(count + 1, 0) {
  // beyond this the braking guard's bound (guard) is above the top speed: v²/a + 2 v lag past keep
  const double v = robots.max_wheel_speed, a = robots.max_wheel_accel / 2.0, lag = 2.0 * period_;
  guard_range_ = std::max(keep_ + v * v / a + 2.0 * v * lag, 2.0 * physics::body_reach(robots) + turn_needed);
  if (!physics.obstacles.empty())
    grid_ = std::make_unique<PlanGrid>(arena, physics.obstacles, footprint_, robots.plan_resolution);  // as goal_paths.cpp checks
  walls_ = physics.obstacles;
  const Vec2 corner[4] = {{arena.min_x, arena.min_y}, {arena.max_x, arena.min_y}, {arena.max_x, arena.max_y}, {arena.min_x, arena.max_y}};
  for (int k = 0; k < 4; ++k) {
    physics::Obstacle edge;
    edge.shape = physics::ObstacleShape::polyline;
    edge.points = {corner[k], corner[(k + 1) % 4]};
    walls_.push_back(edge);
  }
  for (const physics::Obstacle& o : walls_) wall_bounds_.push_back(physics::bounds_of(o));
}

void Navigator::wall_planes(const Disc& robot) {
  const double horizon = def_.time_horizon / 2.0;
  const double reach = def_.max_wheel_speed * horizon + footprint_;
  const Vec2 p = robot.position;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const physics::Bounds& b = wall_bounds_[k];
    if (p.x < b.min_x - reach || p.x > b.max_x + reach || p.y < b.min_y - reach || p.y > b.max_y + reach) continue;
    const Vec2 q = physics::closest_point(walls_[k], p);
    const double d = distance(p, q);
    if (d >= reach || d <= 1e-9) continue;  // out of reach, or inside (which the contacts prevent)
    planes_.push_back(avoid_static(robot, q, horizon, period_, def_.max_wheel_speed / 2.0));
  }
}

// Both robots of a pair see the same distance, so both keep the same bound. The positions are a
// period old by its end and the wheel servo lags its set speed: a reaction time of two periods.
// Braking at half the wheels' acceleration limit leaves the other half to the turn.
//
// Every robot within guard_range_ is guarded against, not only ORCA's max_neighbours nearest: with
// fast wheels a robot across a ring (circle-64 at 5 m/s: two robots 8 m apart head-on) closes at
// 7.5 m/s from beyond the ten nearest, and in a dense crowd more than ten stand within the range.
// Nearest first (ties by index), as ORCA's list: the turn guard's first blocking neighbour decides.
void Navigator::guard(std::size_t i) {
  const double decel = def_.max_wheel_accel / 2.0, lag = 2.0 * period_;
  neighbours_.within(i, within_);
  guarded_.clear();
  for (const NeighbourGrid::Near& w : within_)
    if (w.distance_squared < guard_range_ * guard_range_) guarded_.emplace_back(w.distance_squared, w.index);
  std::sort(guarded_.begin(), guarded_.end());
  for (const auto& [distance_squared, j] : guarded_) {
    const Vec2 d = positions_[j] - positions_[i];
    const double dist = std::hypot(d.x, d.y);
    const double limit = approach_limit(dist, keep_, decel, lag);
    if (box_ && dist < 2.0 * physics::body_reach(def_) + turn_needed) close_.push_back(poses_[j]);
    if (limit >= def_.max_wheel_speed || dist <= 1e-12) continue;  // a bound no wheel speed reaches
    approaches_.push_back({(1.0 / dist) * d, limit});
  }
}

// The walls bound the speed towards them as the neighbours do (a wall stands still: only the
// robot closes the gap), keeping the centre wall_keep_ from the nearest point of each: then no
// heading of the chassis touches the wall, and no guard's manoeuvre (the turn guard's drive away,
// a back-off) drives into one. Here: the walls within reach of a period at full speed; command()
// bounds against them from the pose of each Box2D step, since the nearest point of a wall's end
// (a door's jamb) swings round fast as a robot passes it.
void Navigator::wall_guard(std::size_t i) {
  const Vec2 p = positions_[i];
  const double reach = wall_keep_ + wall_range_ + def_.max_wheel_speed * period_;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const physics::Bounds& b = wall_bounds_[k];
    if (p.x < b.min_x - reach || p.x > b.max_x + reach || p.y < b.min_y - reach || p.y > b.max_y + reach) continue;
    if (physics::distance_to(walls_[k], p) < reach) near_walls_.push_back(k);
  }
}

double Navigator::wall_guarded(double speed, const physics::Pose& pose, std::span<const std::size_t> walls) const {
  const double decel = def_.max_wheel_accel / 2.0, lag = 2.0 * period_;
  const Vec2 p{pose.x, pose.y}, heading{std::cos(pose.theta), std::sin(pose.theta)};
  for (std::size_t k : walls) {
    const Vec2 d = physics::closest_point(walls_[k], p) - p;
    const double dist = std::hypot(d.x, d.y);
    if (dist <= 1e-12) continue;
    // the pair's bound for one mover: c lag + c² / (2 decel) <= x is the pair's with 2 decel, lag / 2
    const Approach bound{(1.0 / dist) * d, approach_limit(dist, wall_keep_, 2.0 * decel, lag / 2.0)};
    speed = guarded_speed(speed, heading, std::span<const Approach>(&bound, 1));
  }
  return speed;
}

double Navigator::bounded(double speed, const physics::Pose& pose, std::span<const Approach> bounds,
                          std::span<const std::size_t> walls) const {
  return wall_guarded(guarded_speed(speed, {std::cos(pose.theta), std::sin(pose.theta)}, bounds), pose, walls);
}

HalfPlane Navigator::pair_plane(std::size_t i, std::size_t j) const {
  if (robots_[i].parked && robots_[j].jammed) {  // i gives way to j, coming on as it wants to
    const Disc coming{discs_[j].position, intended_[j], footprint_};
    return orca_half_plane(discs_[i], coming, def_.time_horizon, period_, def_.max_wheel_speed / 2.0, 1.0);
  }
  return orca_half_plane(discs_[i], discs_[j], def_.time_horizon, period_, def_.max_wheel_speed / 2.0);
}

void Navigator::judge_jam(std::size_t i, const physics::RobotSample& r) {
  Robot& robot = robots_[i];
  const auto periods = static_cast<std::int32_t>(std::max(1.0, std::round(jam_seconds / period_)));
  const double want = std::hypot(intended_[i].x, intended_[i].y);
  // wanting half the speed it would want a metre from its goal: under way, not creeping in (with
  // fast wheels the arrival law's braking, not the wheels, caps that speed, and half the wheels'
  // top was never wanted: a ring closed on its centre stood still for good)
  const double under_way = arrival_speed(jam_reference_distance, def_) / 2.0;
  const bool held_up = want >= under_way &&
                       dot(discs_[i].velocity, intended_[i]) < 0.1 * def_.max_wheel_speed * want;
  robot.stalled = held_up ? std::min(robot.stalled + 1, 2 * periods) : std::max(robot.stalled - 1, 0);
  robot.jammed = robot.stalled >= periods;
  robot.parked = robot.route.size() == 1 && distance({r.measured.x, r.measured.y}, robot.route.front()) < footprint_;
}

// In the open two robots head-on pass side by side (the keep-right turn of ORCA's preferred
// velocity moves both aside); only walls close by keep them from it: a door, a corridor. (Used for
// robots with [[robot]] goals only: the robots that track the consensus keep the back-off
// everywhere, so that scenes coupling robots to the consensus, radio/fading.toml among them, keep
// their states.csv.)
bool Navigator::in_passage(std::size_t i) const {
  const double room = 2.0 * keep_;
  const Vec2 p = positions_[i];
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const physics::Bounds& b = wall_bounds_[k];
    if (p.x < b.min_x - room || p.x > b.max_x + room || p.y < b.min_y - room || p.y > b.max_y + room) continue;
    if (physics::distance_to(walls_[k], p) < room) return true;
  }
  return false;
}

// after judge_jam for all: a jammed robot in a passage facing a jammed robot head-on that has the
// right of way (right_of_way.hpp) backs off for back_off_seconds
void Navigator::give_way(std::size_t i) {
  Robot& robot = robots_[i];
  if (robot.backing > 0) {
    --robot.backing;
    return;
  }
  if (!robot.jammed) return;
  neighbours_.near(i, static_cast<std::size_t>(def_.max_neighbours), near_);
  for (std::size_t j : near_) {
    if (!robots_[j].jammed || distance(positions_[i], positions_[j]) >= 2.0 * keep_) continue;
    // head-on: the convention decides; otherwise two robots that each want to go towards the
    // other (a ring closing on its centre, where no pair is head-on) are decided by number: the
    // higher gives way to a lower one that is not giving way itself (robots_[j] for j < i is
    // already decided this period), so every other robot of a jammed ring backs off
    const Vec2 d = positions_[j] - positions_[i];
    const bool converging = dot(intended_[i], d) > 0.0 && dot(intended_[j], d) < 0.0;
    const bool by_number = converging && dot(intended_[i], intended_[j]) >= 0.0 && j < i && robots_[j].backing == 0;
    if ((gives_way(intended_[i], intended_[j]) && (!def_.has_goals(static_cast<std::int32_t>(i)) || in_passage(i))) ||
        by_number) {
      robot.backing = static_cast<std::int32_t>(std::max(1.0, std::round(back_off_seconds / period_)));
      return;
    }
  }
}

void Navigator::follow_path(std::size_t i, const physics::RobotSample& r) {
  Robot& robot = robots_[i];
  const Vec2 p{r.measured.x, r.measured.y};
  if (!grid_) {
    robot.route.assign(1, r.target);
    return;
  }
  const bool moved = !robot.planned || distance(r.target, robot.planned_for) > def_.replan_distance;
  // pushed out of sight of its next waypoint (by other robots), both in free cells (a target by a
  // wall lies in a blocked cell and is never "in sight": that is no reason to plan every period)
  const bool lost = robot.planned && !grid_->blocked(p) && !grid_->blocked(robot.route.front()) &&
                    !grid_->visible(p, robot.route.front());
  if (moved || lost) {
    robot.route = grid_->plan(p, r.target);
    ++stats_.plans;
    if (robot.route.empty()) {
      ++stats_.failed_plans;
      robot.route.assign(1, r.target);
    }
    robot.planned_for = r.target;
    robot.planned = true;
  } else {
    robot.route.back() = r.target;
  }
  while (robot.route.size() > 1 && (distance(p, robot.route[0]) < footprint_ || grid_->visible(p, robot.route[1])))
    robot.route.erase(robot.route.begin());
}

Vec2 Navigator::preferred(std::size_t i, const physics::RobotSample& r) const {
  const Vec2 w = robots_[i].route.front();
  const double dx = w.x - r.measured.x, dy = w.y - r.measured.y, rho = std::hypot(dx, dy);
  if (rho <= 1e-12) return {};
  const bool last_leg = robots_[i].route.size() == 1;
  const double speed = !last_leg        ? def_.max_wheel_speed
                       : fixed_goal(i) ? arrival_speed(rho, def_)
                                       : std::min(def_.max_wheel_speed, def_.k_distance * rho);
  return {dx * speed / rho, dy * speed / rho};
}

bool Navigator::fixed_goal(std::size_t i) const {
  return def_.has_goals(static_cast<std::int32_t>(i)) && robots_[i].route.size() == 1;
}

physics::WheelCommand Navigator::drive(std::size_t i, const physics::Pose& pose) const {
  const Vec2 w = robots_[i].route.front();
  return fixed_goal(i) ? arrive(pose, w, def_) : physics::go_to(pose, w, def_);
}

void Navigator::avoid(std::size_t i, const physics::RobotSample& r, Vec2 u, std::span<const HalfPlane> planes) {
  const Vec2 heading{std::cos(r.measured.theta), std::sin(r.measured.theta)};
  double beta = 0.0;
  if (std::hypot(u.x, u.y) > 1e-9) {
    const double alpha = physics::wrap_angle(std::atan2(u.y, u.x) - r.measured.theta);
    beta = physics::fold_bearing(alpha);
  }
  const double half_base = def_.wheel_base / 2.0;
  const double omega = std::clamp(def_.k_heading * beta, -def_.max_wheel_speed / half_base, def_.max_wheel_speed / half_base);
  const double headroom = def_.max_wheel_speed - std::fabs(omega) * half_base;
  const double s = best_speed_along(planes, heading, u.x * heading.x + u.y * heading.y, headroom);
  robots_[i].wheels = {s - omega * half_base, s + omega * half_base};
  robots_[i].follow = false;
}

// Everything here uses what the robots measure (their `measured` poses): a robot cannot know better.
void Navigator::update(std::span<const physics::RobotSample> robots) {
  const std::size_t n = robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    const physics::Pose& q = robots[i].measured;
    const double c = std::cos(q.theta), s = std::sin(q.theta);
    positions_[i] = {q.x, q.y};
    poses_[i] = q;
    speeds_[i] = robots[i].v;
    turn_rates_[i] = robots[i].omega;
    discs_[i] = {positions_[i], {robots[i].v * c - robots[i].lateral * s, robots[i].v * s + robots[i].lateral * c}, footprint_};
  }
  // anyone who could touch within the horizon: both at full speed, towards each other
  neighbours_.rebuild(positions_, std::max(2.0 * def_.max_wheel_speed * def_.time_horizon + 2.0 * footprint_, guard_range_));
  for (std::size_t i = 0; i < n; ++i) {
    follow_path(i, robots[i]);
    intended_[i] = preferred(i, robots[i]);
    judge_jam(i, robots[i]);
  }
  for (std::size_t i = 0; i < n; ++i) give_way(i);
  approaches_.clear();
  close_.clear();
  near_walls_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    Robot& robot = robots_[i];
    robot.follow = true;
    neighbours_.near(i, static_cast<std::size_t>(def_.max_neighbours), near_);
    approach_begin_[i] = approaches_.size();
    close_begin_[i] = close_.size();
    walls_begin_[i] = near_walls_.size();
    guard(i);
    wall_guard(i);
    approach_begin_[i + 1] = approaches_.size();
    close_begin_[i + 1] = close_.size();
    walls_begin_[i + 1] = near_walls_.size();
    planes_.clear();
    wall_planes(discs_[i]);  // first: the program meets them before the robots' planes
    if (near_.empty() && planes_.empty() && robot.backing == 0) continue;
    for (std::size_t j : near_)
      if (!(robots_[i].jammed && robots_[j].parked)) planes_.push_back(pair_plane(i, j));  // a jammed robot goes first
    if (robot.backing > 0) {
      avoid(i, robots[i], best_velocity(planes_, -0.5 * intended_[i], def_.max_wheel_speed), planes_);
      ++stats_.avoiding;
      continue;
    }
    // the go-to law's own motion, if it is already safe
    const physics::WheelCommand direct = drive(i, robots[i].measured);
    const double s = (direct.left + direct.right) / 2.0;
    if (satisfies(planes_, {s * std::cos(robots[i].measured.theta), s * std::sin(robots[i].measured.theta)}, 1e-9)) continue;
    // keep right: the preferred velocity turned clockwise, the same convention for all, so that a
    // symmetric jam (robots swapping through one point) turns into a roundabout instead of a standstill
    const Vec2 want = intended_[i];
    const Vec2 right{keep_right_cos * want.x + keep_right_sin * want.y, -keep_right_sin * want.x + keep_right_cos * want.y};
    avoid(i, robots[i], best_velocity(planes_, right, def_.max_wheel_speed), planes_);
    ++stats_.avoiding;
  }
}

physics::WheelCommand Navigator::command(std::size_t i, const physics::Pose& pose) const {
  const Robot& robot = robots_[i];
  const physics::WheelCommand wheels = robot.follow ? drive(i, pose) : robot.wheels;
  const std::span<const Approach> bounds(approaches_.data() + approach_begin_[i], approach_begin_[i + 1] - approach_begin_[i]);
  const std::span<const physics::Pose> close(close_.data() + close_begin_[i], close_begin_[i + 1] - close_begin_[i]);
  const std::span<const std::size_t> walls(near_walls_.data() + walls_begin_[i], walls_begin_[i + 1] - walls_begin_[i]);
  if (bounds.empty() && close.empty() && walls.empty()) return wheels;
  double speed = (wheels.left + wheels.right) / 2.0, turn = (wheels.right - wheels.left) / 2.0;
  if (!close.empty()) {
    // the turn a period of this command makes (omega = 2 turn / wheel_base)
    const TurnVerdict v = judge_turn(pose, 2.0 * turn / def_.wheel_base * period_, close, shape_, turn_needed);
    if (v.blocked) {
      turn = 0.0;
      if (std::fabs(speed) < def_.max_wheel_speed / 4.0) speed = v.away * def_.max_wheel_speed / 4.0;
    }
  }
  // The wheels reach a new mean speed at the acceleration limit only while the turn leaves them
  // room: each wheel's set speed moves at the rate limit towards its own command, so while the
  // turn's change exceeds the mean's, the two wheels move opposite ways and the mean speed does not
  // move at all. A robot whose speed at the update breaks a bound (a neighbour's or a wall's) keeps
  // the turn the wheels have, changing it no faster than the mean must change (a 500-robot crowd: a
  // robot backing at 0.11 m/s into a neighbour 0.27 m off for three periods while the guard asked
  // for 0, because it was turning from one side to the other). Stopping the turn instead (this
  // code's rule for walls before) spends the braking on unwinding the turn just the same.
  const Vec2 heading{std::cos(pose.theta), std::sin(pose.theta)};
  if (bounded(speeds_[i], pose, bounds, walls) != speeds_[i]) {
    const double now = turn_rates_[i] * def_.wheel_base / 2.0;
    const double room = std::fabs(wall_guarded(guarded_speed(speed, heading, bounds), pose, walls) - speeds_[i]);
    turn = std::clamp(turn, now - room, now + room);
  }
  // A turn swings the velocity round at v ω, which the braking guard's bound on the speed towards
  // each neighbour (and wall) does not see: near them, the turn swings it no faster than the guard
  // assumes the robot brakes, half max_wheel_accel. (With the default 0.5 m/s wheels the go-to
  // law's and ORCA's commands keep v ω under 0.9 m/s², so this hardly binds; with 5 m/s wheels robots
  // backing off at 1.5 m/s turned at 1.3 rad/s and closed on a neighbour faster than they braked.)
  if (!bounds.empty() || !walls.empty()) {
    const double v = std::fabs(bounded(speed, pose, bounds, walls));
    const double most = def_.max_wheel_accel / 2.0 * (def_.wheel_base / 2.0);  // |v turn| at v ω = a / 2
    if (v * std::fabs(turn) > most) turn = std::copysign(most / v, turn);
  }
  // The bounds hold for the heading a period of the turn leads to as well: a robot turning its
  // heading towards a neighbour raises its closing speed by v ω, faster than braking lowers it
  // once v is large (circle-16 at 5 m/s wheels: a robot backing off at 1.1 m/s and turning at
  // 3.8 rad/s closed on its neighbour at 0.4 m/s where the bound was 0.12 m/s, and touched).
  const physics::Pose ahead{pose.x, pose.y, pose.theta + 2.0 * turn / def_.wheel_base * period_};
  const double here = bounded(speed, pose, bounds, walls), later = bounded(speed, ahead, bounds, walls);
  const double guarded = std::fabs(later) < std::fabs(here) ? later : here;
  return {guarded - turn, guarded + turn};
}

}  // namespace vipro::navigation
