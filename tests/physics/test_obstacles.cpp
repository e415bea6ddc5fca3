#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "vipro/navigation/navigator.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/world.hpp"

using namespace vipro::physics;

TEST_CASE("distances to obstacles: inside is 0, outside the nearest edge", "[physics][obstacles]") {
  const Obstacle box = make_box({0, 0}, 2.0, 1.0, 0.0);
  CHECK(distance_to(box, {0.2, 0.1}) == 0.0);
  CHECK(distance_to(box, {3.0, 0.0}) == Approx(2.0));
  CHECK(distance_to(box, {2.0, 1.5}) == Approx(std::hypot(1.0, 1.0)));
  const Obstacle turned = make_box({0, 0}, 2.0, 1.0, 3.141592653589793 / 2);  // now 1 wide, 2 high
  CHECK(distance_to(turned, {0.0, 1.5}) == Approx(0.5).margin(1e-12));
  Obstacle c;
  c.shape = ObstacleShape::circle, c.center = {1, 1}, c.radius = 0.5;
  CHECK(distance_to(c, {1, 3}) == Approx(1.5));
  Obstacle wall;
  wall.shape = ObstacleShape::polyline, wall.points = {{0, 0}, {1, 0}, {1, 1}};
  CHECK(distance_to(wall, {0.5, 0.5}) == Approx(0.5));  // a polyline has no inside
}

TEST_CASE("an occupancy grid becomes disjoint boxes that cover exactly its occupied cells", "[physics][obstacles]") {
  const std::int32_t w = 23, h = 17;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(w * h));
  std::uint32_t state = 12345;  // a fixed pattern: walls, blobs, single cells
  for (std::size_t i = 0; i < cells.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    const auto x = static_cast<std::int32_t>(i % w), y = static_cast<std::int32_t>(i / w);
    cells[i] = (x == 0 || y == h - 1 || (x > 5 && x < 9 && y > 3 && y < 12) || (state >> 28) == 0) ? 1 : 0;
  }
  const double res = 0.1;
  const std::vector<Obstacle> boxes = merge_occupied(cells, w, h, res, {-1.0, 2.0});
  std::set<std::pair<int, int>> covered;  // (column, row from the bottom)
  for (const Obstacle& b : boxes) {
    const Bounds bb = bounds_of(b);
    for (int x = static_cast<int>(std::lround((bb.min_x + 1.0) / res)); x < std::lround((bb.max_x + 1.0) / res); ++x)
      for (int y = static_cast<int>(std::lround((bb.min_y - 2.0) / res)); y < std::lround((bb.max_y - 2.0) / res); ++y)
        CHECK(covered.insert({x, y}).second);  // no cell twice
  }
  std::size_t occupied = 0;
  for (std::int32_t i = 0; i < w * h; ++i)
    if (cells[static_cast<std::size_t>(i)]) {
      ++occupied;
      CHECK(covered.count({i % w, h - 1 - i / w}) == 1);
    }
  CHECK(covered.size() == occupied);
  CHECK(boxes.size() < occupied / 3);  // merged, not one box per cell
}

TEST_CASE("a robot never enters an obstacle: boxes, a disc, a wall and a map's boxes in its way", "[physics][obstacles]") {
  PhysicsDef phys;
  phys.obstacles.push_back(make_box({1.0, 0.0}, 0.3, 1.0, 0.3));
  Obstacle disc;
  disc.shape = ObstacleShape::circle, disc.center = {0.0, 1.0}, disc.radius = 0.2;
  phys.obstacles.push_back(disc);
  Obstacle wall;
  wall.shape = ObstacleShape::polyline, wall.points = {{-1.2, -0.6}, {-0.8, -1.0}, {-0.2, -1.1}};
  phys.obstacles.push_back(wall);
  const std::vector<std::uint8_t> cells = {1, 1, 1, 0, 1, 1};  // a 3 x 2 map: an L of 0.1 m cells
  for (const Obstacle& b : merge_occupied(cells, 3, 2, 0.1, {0.6, 0.9})) phys.obstacles.push_back(b);
  // four robots at the origin's corners, each sent through an obstacle
  const std::vector<Pose> starts = {{0.3, 0.0, 0.0}, {0.0, 0.4, 1.57}, {-0.5, -0.3, -2.3}, {0.4, 0.6, 0.8}};
  const std::vector<Vec2> targets = {{1.8, 0.1}, {0.0, 1.8}, {-0.7, -1.6}, {0.9, 1.3}};
  std::vector<Vec2> fit(targets);
  for (const Pose& p : starts) fit.push_back({p.x, p.y});
  for (ControllerKind controller : {ControllerKind::direct, ControllerKind::navigate}) {
    RobotsDef def;
    def.controller = controller;
    const Arena arena = fit_arena(phys, def, fit);
    std::unique_ptr<Controller> steer;
    if (controller == ControllerKind::direct) steer = std::make_unique<DirectController>(def);
    else steer = std::make_unique<vipro::navigation::Navigator>(phys, def, arena, starts.size());
    World w(phys, def, starts, arena, std::move(steer));
    for (std::size_t i = 0; i < targets.size(); ++i) w.set_target(static_cast<std::int32_t>(i), targets[i]);
    // the chassis' centre stays at least its half width (minus Box2D's slop) from every obstacle
    const double half = def.width / 2.0 - 0.01;
    double closest = 1e9;
    for (int k = 0; k < 600; ++k) {
      w.advance();
      for (const RobotSample& r : w.samples())
        for (const Obstacle& o : phys.obstacles) closest = std::min(closest, distance_to(o, {r.pose.x, r.pose.y}));
    }
    INFO((controller == ControllerKind::direct ? "direct" : "navigate"));
    CHECK(closest >= half);
    // and, after every Box2D step, no footprint overlaps a fixture by more than Box2D's skin
    // (b2_polygonRadius, 1 cm: the solver lets contacts settle within 2 linear slops)
    CHECK(w.stats().max_penetration <= 0.01);
    if (controller == ControllerKind::direct) {
      CHECK(w.stats().wall_contacts > 0);  // they did run into them
      CHECK(w.stats().max_penetration > 0.0);
    } else {
      CHECK(w.stats().wall_contacts == 0);  // they drove round
      for (std::size_t i = 0; i < targets.size(); ++i)
        CHECK(std::hypot(w.samples()[i].pose.x - targets[i].x, w.samples()[i].pose.y - targets[i].y) < def.at_target());
    }
  }
}

namespace {

// n robots at rest on their targets, 1 m apart on a line
World resting(std::size_t n, const SensingDef& sensing, PhysicsDef& phys, RobotsDef& def) {
  phys.sensing = sensing;
  std::vector<Pose> starts;
  std::vector<Vec2> fit;
  for (std::size_t i = 0; i < n; ++i) starts.push_back({static_cast<double>(i), 0.0, 0.0}), fit.push_back({static_cast<double>(i), 0.0});
  return World(phys, def, starts, fit_arena(phys, def, fit), std::make_unique<DirectController>(def));
}

}  // namespace

TEST_CASE("sensing: white noise of the configured σ, a drift growing as √t, none when off", "[physics][sensing]") {
  PhysicsDef phys;
  RobotsDef def;
  {
    World w = resting(50, {.position_noise = 0.01, .heading_noise = 0.02, .seed = 7}, phys, def);
    double sx = 0.0, sxx = 0.0, st = 0.0;
    std::size_t count = 0;
    for (int k = 0; k < 2000; ++k) {
      w.advance();
      for (const RobotSample& r : w.samples()) {
        const double e = r.measured.x - r.pose.x, t = wrap_angle(r.measured.theta - r.pose.theta);
        sx += e, sxx += e * e, st += t * t, ++count;
      }
    }
    const double n = static_cast<double>(count);  // 10⁵ samples: σ's sampling error is σ / √(2n) ≈ 0.2 %
    CHECK(std::fabs(sx / n) < 4 * 0.01 / std::sqrt(n));
    CHECK(std::sqrt(sxx / n) == Approx(0.01).epsilon(0.01));
    CHECK(std::sqrt(st / n) == Approx(0.02).epsilon(0.01));
  }
  {
    PhysicsDef p2;
    World w = resting(400, {.odometry_drift = 0.02, .seed = 9}, p2, def);
    auto spread = [&] {
      double s = 0.0;
      for (const RobotSample& r : w.samples()) s += (r.measured.x - r.pose.x) * (r.measured.x - r.pose.x);
      return std::sqrt(s / static_cast<double>(w.samples().size()));
    };
    for (int k = 0; k < 200; ++k) w.advance();  // 10 s
    const double at10 = spread();
    for (int k = 0; k < 600; ++k) w.advance();  // 40 s
    const double at40 = spread();
    CHECK(at10 == Approx(0.02 * std::sqrt(10.0)).epsilon(0.1));  // 400 walks: ±7 % sampling error
    CHECK(at40 / at10 == Approx(2.0).epsilon(0.12));
  }
  {
    PhysicsDef p3;
    World w = resting(3, {}, p3, def);
    for (int k = 0; k < 20; ++k) {
      w.advance();
      for (const RobotSample& r : w.samples()) {
        CHECK(r.measured.x == r.pose.x);
        CHECK(r.measured.theta == r.pose.theta);
      }
    }
  }
}

TEST_CASE("a segment crosses an obstacle when it meets its edges or starts inside it", "[physics][obstacles]") {
  const Obstacle box = make_box({0, 0}, 2.0, 1.0, 0.0);
  CHECK(crosses(box, {-3, 0}, {3, 0}));         // through
  CHECK(crosses(box, {0, 0}, {0.1, 0.1}));      // inside
  CHECK(crosses(box, {-3, 0.5}, {3, 0.5}));     // along an edge
  CHECK_FALSE(crosses(box, {-3, 0.6}, {3, 0.6}));
  CHECK_FALSE(crosses(box, {-3, 0}, {-1.1, 0}));  // stops short
  Obstacle c;
  c.shape = ObstacleShape::circle, c.center = {0, 0}, c.radius = 1.0;
  CHECK(crosses(c, {-2, 0.9}, {2, 0.9}));
  CHECK_FALSE(crosses(c, {-2, 1.1}, {2, 1.1}));
  Obstacle wall;
  wall.shape = ObstacleShape::polyline, wall.points = {{0, -1}, {0, 1}, {1, 1}};
  CHECK(crosses(wall, {-1, 0}, {1, 0}));
  CHECK_FALSE(crosses(wall, {0.5, 0}, {0.5, 0.9}));  // inside the bend: a polyline has no inside
}
