#include "vipro/navigation/navigator.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::navigation {

namespace {

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

Navigator::Navigator(const physics::PhysicsDef& physics, const physics::RobotsDef& robots, const physics::Arena& arena,
                     std::size_t count)
    : def_(robots),
      period_(physics.period),
      footprint_(physics::body_reach(robots) + robots.safety_margin),
      robots_(count),
      positions_(count),
      discs_(count) {
  if (!physics.obstacles.empty())
    grid_ = std::make_unique<PlanGrid>(arena, physics.obstacles, footprint_, robots.plan_resolution);
}

void Navigator::follow_path(std::size_t i, const physics::RobotSample& r) {
  Robot& robot = robots_[i];
  const Vec2 p{r.pose.x, r.pose.y};
  if (!grid_) {
    robot.route.assign(1, r.target);
    return;
  }
  const bool moved = !robot.planned || distance(r.target, robot.planned_for) > def_.replan_distance;
  // pushed out of sight of its next waypoint (by other robots), from a free cell
  const bool lost = robot.planned && !grid_->blocked(p) && !grid_->visible(p, robot.route.front());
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
  const double dx = w.x - r.pose.x, dy = w.y - r.pose.y, rho = std::hypot(dx, dy);
  if (rho <= 1e-12) return {};
  const bool last_leg = robots_[i].route.size() == 1;
  const double speed = last_leg ? std::min(def_.max_wheel_speed, def_.k_distance * rho) : def_.max_wheel_speed;
  return {dx * speed / rho, dy * speed / rho};
}

void Navigator::avoid(std::size_t i, const physics::RobotSample& r, Vec2 u, std::span<const HalfPlane> planes) {
  constexpr double half_pi = 1.5707963267948966, pi = 3.141592653589793;
  const Vec2 heading{std::cos(r.pose.theta), std::sin(r.pose.theta)};
  double beta = 0.0;
  if (std::hypot(u.x, u.y) > 1e-9) {
    const double alpha = physics::wrap_angle(std::atan2(u.y, u.x) - r.pose.theta);
    beta = alpha > half_pi ? alpha - pi : alpha <= -half_pi ? alpha + pi : alpha;
  }
  const double half_base = def_.wheel_base / 2.0;
  const double omega = std::clamp(def_.k_heading * beta, -def_.max_wheel_speed / half_base, def_.max_wheel_speed / half_base);
  const double headroom = def_.max_wheel_speed - std::fabs(omega) * half_base;
  const double s = best_speed_along(planes, heading, u.x * heading.x + u.y * heading.y, headroom);
  robots_[i].wheels = {s - omega * half_base, s + omega * half_base};
  robots_[i].follow = false;
}

void Navigator::update(std::span<const physics::RobotSample> robots) {
  const std::size_t n = robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    const physics::Pose& q = robots[i].pose;
    const double c = std::cos(q.theta), s = std::sin(q.theta);
    positions_[i] = {q.x, q.y};
    discs_[i] = {positions_[i], {robots[i].v * c - robots[i].lateral * s, robots[i].v * s + robots[i].lateral * c}, footprint_};
  }
  // anyone who could touch within the horizon: both at full speed, towards each other
  neighbours_.rebuild(positions_, 2.0 * def_.max_wheel_speed * def_.time_horizon + 2.0 * footprint_);
  for (std::size_t i = 0; i < n; ++i) {
    follow_path(i, robots[i]);
    Robot& robot = robots_[i];
    robot.follow = true;
    neighbours_.near(i, static_cast<std::size_t>(def_.max_neighbours), near_);
    if (near_.empty()) continue;
    planes_.clear();
    for (std::size_t j : near_) planes_.push_back(orca_half_plane(discs_[i], discs_[j], def_.time_horizon, period_, def_.max_wheel_speed / 2.0));
    // the go-to law's own motion, if it is already safe
    const physics::WheelCommand direct = physics::go_to(robots[i].pose, robot.route.front(), def_);
    const double s = (direct.left + direct.right) / 2.0;
    if (satisfies(planes_, {s * std::cos(robots[i].pose.theta), s * std::sin(robots[i].pose.theta)}, 1e-9)) continue;
    avoid(i, robots[i], best_velocity(planes_, preferred(i, robots[i]), def_.max_wheel_speed), planes_);
    ++stats_.avoiding;
  }
}

physics::WheelCommand Navigator::command(std::size_t i, const physics::Pose& pose) const {
  const Robot& robot = robots_[i];
  return robot.follow ? physics::go_to(pose, robot.route.front(), def_) : robot.wheels;
}

}  // namespace vipro::navigation
