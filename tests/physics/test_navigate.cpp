#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>
#include <tuple>
#include <vector>

#include "vipro/navigation/navigator.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/world.hpp"

using namespace vipro::physics;

namespace {

constexpr double pi = 3.141592653589793;

struct Outcome {
  std::vector<RobotSample> last;
  WorldStats stats;
  double worst_miss = 0.0;  // m: the farthest any robot ends from its target
  double closest = 1e9;     // m: the nearest two robots' centres came, period by period
  double arrival = -1.0;    // s: when every robot was within at_target() of its target
};

// robots start at `starts` facing their targets (or `heading`) and drive there with "navigate" for `seconds`
Outcome swap(const std::vector<Vec2>& starts, const std::vector<Vec2>& targets, double seconds,
             const PhysicsDef& phys = {}, const double* heading = nullptr) {
  RobotsDef def;
  def.controller = ControllerKind::navigate;
  std::vector<Pose> poses;
  std::vector<Vec2> fit(starts);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    poses.push_back({starts[i].x, starts[i].y,
                     heading ? *heading : std::atan2(targets[i].y - starts[i].y, targets[i].x - starts[i].x)});
    fit.push_back(targets[i]);
  }
  const Arena arena = fit_arena(phys, def, fit);
  World w(phys, def, poses, arena, std::make_unique<vipro::navigation::Navigator>(phys, def, arena, starts.size()));
  for (std::size_t i = 0; i < targets.size(); ++i) w.set_target(static_cast<std::int32_t>(i), targets[i]);
  const auto periods = static_cast<int>(seconds / phys.period);
  Outcome o;
  for (int k = 0; k < periods; ++k) {
    w.advance();
    const auto s = w.samples();
    bool arrived = true;
    for (std::size_t i = 0; i < s.size(); ++i) {
      arrived = arrived && std::hypot(s[i].pose.x - targets[i].x, s[i].pose.y - targets[i].y) < def.at_target();
      for (std::size_t j = i + 1; j < s.size(); ++j)
        o.closest = std::min(o.closest, std::hypot(s[i].pose.x - s[j].pose.x, s[i].pose.y - s[j].pose.y));
    }
    if (arrived && o.arrival < 0.0) o.arrival = (k + 1) * phys.period;
  }
  o.last.assign(w.samples().begin(), w.samples().end());
  o.stats = w.stats();
  for (std::size_t i = 0; i < targets.size(); ++i)
    o.worst_miss = std::max(o.worst_miss, std::hypot(o.last[i].pose.x - targets[i].x, o.last[i].pose.y - targets[i].y));
  return o;
}

bool same_bits(const Outcome& a, const Outcome& b) {
  for (std::size_t i = 0; i < a.last.size(); ++i)
    if (std::memcmp(&a.last[i].pose, &b.last[i].pose, sizeof(Pose)) != 0) return false;
  return a.last.size() == b.last.size();
}

}  // namespace

TEST_CASE("navigate: two robots head-on pass each other without contact", "[physics][navigate]") {
  const Outcome o = swap({{-2.0, 0.0}, {2.0, 0.0}}, {{2.0, 0.0}, {-2.0, 0.0}}, 30.0);
  CHECK(o.stats.robot_contacts == 0);
  CHECK(o.worst_miss < RobotsDef{}.at_target());
  CHECK(same_bits(o, swap({{-2.0, 0.0}, {2.0, 0.0}}, {{2.0, 0.0}, {-2.0, 0.0}}, 30.0)));
}

TEST_CASE("navigate: four robots swap corners without contact", "[physics][navigate]") {
  const std::vector<Vec2> corners = {{1.5, 1.5}, {-1.5, 1.5}, {-1.5, -1.5}, {1.5, -1.5}};
  const std::vector<Vec2> opposite = {corners[2], corners[3], corners[0], corners[1]};
  const Outcome o = swap(corners, opposite, 40.0);
  CHECK(o.stats.robot_contacts == 0);
  CHECK(o.worst_miss < RobotsDef{}.at_target());
  CHECK(same_bits(o, swap(corners, opposite, 40.0)));
}

TEST_CASE("navigate: a ring of robots swaps to the antipodes without contact", "[physics][navigate]") {
  for (int n : {8, 16}) {
    std::vector<Vec2> ring, antipodes;
    const double radius = 0.25 * n;  // 8: 2 m, 16: 4 m (neighbours ≈ 1.6 m apart)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * pi * i / n;
      ring.push_back({radius * std::cos(a), radius * std::sin(a)});
      antipodes.push_back({-radius * std::cos(a), -radius * std::sin(a)});
    }
    const Outcome o = swap(ring, antipodes, 80.0);
    INFO(n << " robots");
    CHECK(o.stats.robot_contacts == 0);
    CHECK(o.worst_miss < RobotsDef{}.at_target());
    CHECK(same_bits(o, swap(ring, antipodes, 80.0)));
  }
}

TEST_CASE("navigate: a robot inside a U-shaped obstacle comes out and round it, touching nothing", "[physics][navigate]") {
  PhysicsDef phys;
  phys.obstacles = {make_box({0.5, 0.0}, 0.1, 2.0, 0.0), make_box({-0.25, 0.95}, 1.6, 0.1, 0.0),
                    make_box({-0.25, -0.95}, 1.6, 0.1, 0.0)};
  const Outcome o = swap({{0.0, 0.0}}, {{1.5, 0.0}}, 40.0, phys);
  CHECK(o.stats.wall_contacts == 0);
  CHECK(o.worst_miss < RobotsDef{}.at_target());
  CHECK(o.stats.path_length[0] > 4.0);  // it went round: the straight line is 1.5 m
}

// Issue 31: at RVO2's spacing (3.35 footprint radii between neighbours on the circle) the robots
// used to come closer than the chassis' diagonal (0.25 m): 64 facing their goals, 0.247 m and a
// contact. The braking guard keeps them 2 · reach + margin = 0.28 m apart, and they arrived sooner
// (38.9 s before, 34.5 s with it), facing +x or facing their goals. 43.1 s since the guard's
// rules for robots that turn (navigator.cpp, command(): a robot braking for a bound keeps its
// turn, and the bounds hold a period of the turn ahead), which dense crowds and fast wheels needed
// (they touched): the ring's crowd in the middle is chaotic, and its arrival moves by seconds.
TEST_CASE("navigate: robots in a tight ring keep a chassis diagonal apart, whichever way they start", "[physics][navigate]") {
  const RobotsDef def;
  const double footprint = body_reach(def) + def.safety_margin, diagonal = std::hypot(def.length, def.width);
  const double east = 0.0;
  const double* goals = nullptr;
  // 16 facing their goals used to jam for good in a ring at the ORCA distance (no pair head-on):
  // every other robot now backs off, by number
  for (const auto& [n, heading, seconds] : {std::tuple{16, &east, 20.0}, std::tuple{16, goals, 40.0}, std::tuple{64, goals, 50.0}}) {
    const double radius = n * 3.35 * footprint / (2.0 * pi);  // 16: 1.32 m, 64: 5.29 m
    std::vector<Vec2> ring, antipodes;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * pi * i / n;
      ring.push_back({radius * std::cos(a), radius * std::sin(a)});
      antipodes.push_back({-radius * std::cos(a), -radius * std::sin(a)});
    }
    const Outcome o = swap(ring, antipodes, seconds, {}, heading);
    INFO(n << " robots, " << (heading ? "facing +x" : "facing their goals"));
    CHECK(o.stats.robot_contacts == 0);
    CHECK(o.closest >= diagonal);
    CHECK(o.worst_miss < def.at_target());
    CHECK(o.arrival > 0.0);
    if (n == 64) CHECK(o.arrival < 45.0);
  }
}

// Random starts put robots closer than the chassis diagonal; a box turning on the spot there
// swings a corner into its neighbour (rendezvous-10, seeds 15, 16, 19). The turn guard holds the
// turn and backs the robot out first.
TEST_CASE("navigate: robots started closer than the diagonal turn away without touching", "[physics][navigate]") {
  const double east = 0.0;
  for (const auto& [beside, ahead] : {std::pair{0.18, 0.05}, std::pair{0.175, 0.12}, std::pair{0.24, 0.0}}) {
    // side by side, 2.5-3 cm apart (Box2D touches at 2 cm), each to a goal abeam: the go-to law turns first
    const Outcome o = swap({{0.0, 0.0}, {ahead, beside}}, {{0.0, -2.0}, {ahead, beside + 2.0}}, 20.0, {}, &east);
    INFO(beside << " m beside, " << ahead << " m ahead");
    CHECK(o.stats.robot_contacts == 0);
    CHECK(o.worst_miss < RobotsDef{}.at_target());
  }
}

// doorway.toml with 1 mm/s wheel noise touched the wall on seeds 1, 2, 6 and 10: the turn guard,
// holding a turn towards a neighbour, drove the robot away along its heading, and that led into
// the wall ahead. The braking guard bounds the speed towards walls as towards robots.
TEST_CASE("navigate: a robot the turn guard drives away from a neighbour stops short of the wall ahead",
          "[physics][navigate]") {
  PhysicsDef phys;
  Obstacle wall;
  wall.shape = ObstacleShape::polyline;
  wall.points = {{0.16, -3.0}, {0.16, 3.0}};  // 3.5 cm beyond the nose's skin
  phys.obstacles = {wall};
  const double east = 0.0;
  // side by side, 2.5 cm apart along y, the neighbour a little behind and parked, the robot to a goal abeam
  const Outcome o = swap({{0.0, 0.0}, {-0.05, 0.175}}, {{0.0, -2.0}, {-0.05, 0.175}}, 20.0, phys, &east);
  CHECK(o.stats.wall_contacts == 0);
  CHECK(o.stats.robot_contacts == 0);
  CHECK(o.worst_miss < RobotsDef{}.at_target());
}

// intersection.toml with 1 mm/s wheel noise touched a wall on seeds 4 and 5: a robot whose turn
// command flipped sign each period kept backing at its old speed (the saturated turn left the
// wheels no room to change their mean), into the corner of a block. It now brakes, then turns.
TEST_CASE("navigate: four arms of three cross an intersection with wheel noise, touching no wall", "[physics][navigate]") {
  PhysicsDef phys;
  phys.arena_width = 7.0, phys.arena_height = 7.0;
  for (double x : {-2.0, 2.0})
    for (double y : {-2.0, 2.0}) phys.obstacles.push_back(make_box({x, y}, 2.8, 2.8, 0.0));
  std::vector<Vec2> starts, goals;
  for (const auto& [a, b] : {std::pair{3.0, 0.25}, {2.4, -0.25}, {1.8, 0.25}})
    for (double side : {-1.0, 1.0}) {
      starts.push_back({-side * a, -side * b}), goals.push_back({side * a, side * b});  // west-east
      starts.push_back({side * b, -side * a}), goals.push_back({-side * b, side * a});  // south-north
    }
  for (std::uint64_t seed : {4, 5}) {
    phys.sensing.wheel_noise = 0.001, phys.sensing.seed = seed;
    const Outcome o = swap(starts, goals, 40.0, phys);
    INFO("seed " << seed);
    CHECK(o.stats.wall_contacts == 0);
    CHECK(o.stats.robot_contacts == 0);
    CHECK(o.arrival > 0.0);
  }
}

// Issue 31: two groups of eight swapping rooms through scenes/navigation/doorway.toml's 0.7 m
// door used to jam for good (12 of 16 stuck; with 1 mm/s wheel noise 3 seeds of 5 finished).
// Jammed head-on, the robots heading west back off and the door drains one side at a time.
TEST_CASE("navigate: eight robots a side cross one door, with and without wheel noise", "[physics][navigate]") {
  PhysicsDef phys;
  phys.arena_width = 6.4, phys.arena_height = 3.2;
  Obstacle below, above;
  below.shape = above.shape = ObstacleShape::polyline;
  below.points = {{0.0, -1.6}, {0.0, -0.35}};
  above.points = {{0.0, 0.35}, {0.0, 1.6}};
  phys.obstacles = {below, above};
  std::vector<Vec2> starts, goals;
  for (double side : {-1.0, 1.0})
    for (double x : {2.4, 1.8})
      for (double y : {-0.9, -0.3, 0.3, 0.9}) starts.push_back({side * x, y}), goals.push_back({-side * x, y});
  for (const auto& [noise, seed] : {std::pair{0.0, 0}, std::pair{0.001, 2}, std::pair{0.001, 7}}) {
    phys.sensing.wheel_noise = noise, phys.sensing.seed = static_cast<std::uint64_t>(seed);
    const Outcome o = swap(starts, goals, 200.0, phys);
    INFO("wheel noise " << noise << ", seed " << seed);
    CHECK(o.arrival > 0.0);
    CHECK(o.worst_miss < RobotsDef{}.at_target());
    CHECK(o.stats.robot_contacts == 0);
    CHECK(o.closest >= std::hypot(RobotsDef{}.length, RobotsDef{}.width));
  }
}
