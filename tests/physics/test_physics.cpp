#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "vipro/physics/controller.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/world.hpp"

using namespace vipro::physics;

namespace {

struct Drive {
  double distance;     // final |robot - target|, m
  double max_lateral;  // largest sideways speed of the axle seen, m/s
  double path;         // m driven
  double turned;       // rad of heading change, summed
  int steps_to_arrive; // consensus periods until within tolerance (-1: never)
};

Drive drive_one(Pose start, Vec2 target, int periods = 400) {
  PhysicsDef phys;
  RobotsDef def;
  const Pose starts[] = {start};
  const Vec2 pts[] = {{start.x, start.y}, target};
  World w(phys, def, starts, fit_arena(phys, def, pts), std::make_unique<DirectController>(def));
  w.set_target(0, target);
  Drive d{0.0, 0.0, 0.0, 0.0, -1};
  double heading = start.theta;
  for (int k = 0; k < periods; ++k) {
    w.advance();
    const RobotSample& r = w.samples()[0];
    d.max_lateral = std::fmax(d.max_lateral, std::fabs(r.lateral));
    d.turned += std::fabs(wrap_angle(r.pose.theta - heading));
    heading = r.pose.theta;
    const double rho = std::hypot(r.pose.x - target.x, r.pose.y - target.y);
    if (d.steps_to_arrive < 0 && rho <= def.position_tolerance) d.steps_to_arrive = k + 1;
    d.distance = rho;
  }
  d.path = w.stats().path_length[0];
  return d;
}

}  // namespace

TEST_CASE("one robot reaches a target from every start heading, without circling or sliding", "[physics]") {
  const Vec2 target{1.0, 0.5};
  const double straight = std::hypot(1.0, 0.5);
  for (double heading : {0.0, 0.8, 1.6, 2.4, 3.1, -0.8, -1.6, -2.4}) {
    INFO("start heading " << heading);
    const Drive d = drive_one({0.0, 0.0, heading}, target);
    CHECK(d.steps_to_arrive > 0);
    CHECK(d.distance <= RobotsDef{}.position_tolerance);
    CHECK(d.max_lateral < 0.015);      // the no-slip constraint: no sideways motion
    CHECK(d.path < 1.15 * straight);   // no detours
    CHECK(d.turned < 2.0);             // a quarter turn (it may reverse) and some correction: no circling
  }
}

TEST_CASE("a target just behind is reached by reversing, not by turning around", "[physics]") {
  const Drive d = drive_one({0.0, 0.0, 0.0}, {-0.5, 0.0});
  CHECK(d.steps_to_arrive > 0);
  CHECK(d.turned < 0.05);
}

TEST_CASE("the controller turns on the spot when the target is abeam and saturates keeping the curvature", "[physics]") {
  RobotsDef def;
  // target straight ahead and far: both wheels at the limit
  WheelCommand c = go_to({0, 0, 0}, {5, 0}, def);
  CHECK(c.left == Approx(def.max_wheel_speed));
  CHECK(c.right == Approx(def.max_wheel_speed));
  // straight behind: full reverse, no turning
  c = go_to({0, 0, 0}, {-5, 0}, def);
  CHECK(c.left == Approx(-def.max_wheel_speed));
  CHECK(c.right == Approx(-def.max_wheel_speed));
  // abeam (α = π/2): no forward speed, pure rotation towards it
  c = go_to({0, 0, 0}, {0, 1}, def);
  CHECK(c.left + c.right == Approx(0.0).margin(1e-12));
  CHECK(c.right > 0.0);
  // saturation scales both wheels by one factor: the curvature is kept
  RobotsDef fast = def;
  fast.max_wheel_speed = 1e9;  // no saturation
  def.max_wheel_speed = 0.1;
  const WheelCommand free = go_to({0, 0, 0.2}, {0.3, 0.2}, fast);
  c = go_to({0, 0, 0.2}, {0.3, 0.2}, def);
  CHECK(std::fmax(std::fabs(c.left), std::fabs(c.right)) == Approx(0.1));
  CHECK(c.left / c.right == Approx(free.left / free.right).epsilon(1e-9));
  // tiny errors are driven, not ignored (no dead band), and ω fades near the target
  c = go_to({0, 0, 0}, {1e-4, 0.0}, RobotsDef{});
  CHECK(c.left > 0.0);
  CHECK(c.left == Approx(c.right));
  c = go_to({0, 0, 0}, {1e-4, 1e-4}, RobotsDef{});
  CHECK(c.left + c.right > 0.0);
  CHECK(std::fabs(c.right - c.left) / RobotsDef{}.wheel_base < 0.1);  // ω < 0.1 rad/s
  CHECK(go_to({1, 2, 0.3}, {1, 2}, RobotsDef{}).left == 0.0);
}

TEST_CASE("mappings: lanes apart, formations apart, and to_state inverts target", "[physics]") {
  RobotsDef lanes;
  const TargetMap l(lanes, 6);
  CHECK(l.target(0, 2.0, 0.0).x == Approx(0.5));
  CHECK(l.target(1, 0.0, 0.0).y - l.target(0, 0.0, 0.0).y == Approx(lanes.lane_spacing));
  CHECK(l.target(0, 0.0, 0.0).y == -l.target(5, 0.0, 0.0).y);
  double x = 0, y = 0;
  const Vec2 t = l.target(3, -1.25, 0.0);
  l.to_state(3, {t.x, t.y, 0.4}, x, y);
  CHECK(x == Approx(-1.25));

  for (Formation f : {Formation::circle, Formation::grid}) {
    RobotsDef plane;
    plane.mapping = Mapping::plane;
    plane.formation = f;
    const TargetMap p(plane, 12);
    double closest = 1e9;
    for (int i = 0; i < 12; ++i)
      for (int j = i + 1; j < 12; ++j) {
        const Vec2 a = p.target(i, 1.0, 2.0), b = p.target(j, 1.0, 2.0);
        closest = std::fmin(closest, std::hypot(a.x - b.x, a.y - b.y));
      }
    CHECK(closest >= plane.formation_spacing - 1e-9);  // they meet without piling up
    const Vec2 q = p.target(7, 1.0, 2.0);
    p.to_state(7, {q.x, q.y, 0.0}, x, y);
    CHECK(x == Approx(1.0));
    CHECK(y == Approx(2.0));
  }
}

TEST_CASE("robots that are driven into each other collide and are counted", "[physics]") {
  PhysicsDef phys;
  RobotsDef def;
  const Pose start[] = {{-0.5, 0.0, 0.0}, {0.5, 0.0, 3.141592653589793}};
  const Vec2 pts[] = {{-1.0, 0.0}, {1.0, 0.0}};
  World w(phys, def, start, fit_arena(phys, def, pts), std::make_unique<DirectController>(def));
  w.set_target(0, {0.5, 0.0});
  w.set_target(1, {-0.5, 0.0});
  for (int k = 0; k < 100; ++k) w.advance();
  CHECK(w.stats().robot_contacts >= 1);
  CHECK(w.stats().max_wheel_force > 0.0);
  CHECK(w.stats().max_wheel_force <= def.wheel_force);
  // pushed apart, not through each other
  const double gap = w.samples()[1].pose.x - w.samples()[0].pose.x;
  CHECK(std::fabs(gap) >= def.length * 0.9);
}

namespace {

// a controller that holds every robot still and records how World calls it
struct Recorder final : Controller {
  std::vector<std::vector<Vec2>>* updates;  // the targets each update saw
  std::int64_t* commands;
  Recorder(std::vector<std::vector<Vec2>>* u, std::int64_t* c) : updates(u), commands(c) {}
  void update(std::span<const RobotSample> robots) override {
    updates->emplace_back();
    for (const RobotSample& r : robots) updates->back().push_back(r.target);
  }
  WheelCommand command(std::size_t, const Pose&) const override { return ++*commands, WheelCommand{}; }
};

}  // namespace

TEST_CASE("the controller seam: World updates its controller once a period and asks it every Box2D step", "[physics]") {
  PhysicsDef phys;
  RobotsDef def;
  const Pose start[] = {{-0.5, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  const Vec2 pts[] = {{-1.0, 0.0}, {1.0, 0.0}};
  std::vector<std::vector<Vec2>> updates;
  std::int64_t commands = 0;
  World w(phys, def, start, fit_arena(phys, def, pts), std::make_unique<Recorder>(&updates, &commands));
  CHECK(updates.empty());  // nothing before the first period
  w.set_target(0, {0.8, 0.3});
  for (int k = 0; k < 3; ++k) w.advance();
  REQUIRE(updates.size() == 3);
  CHECK(commands == 3 * phys.substeps * 2);
  CHECK(updates[0] == std::vector<Vec2>{{0.8, 0.3}, {0.5, 0.0}});  // the targets set before the period
  // told to stand still, the robots stand still wherever their targets are
  CHECK(std::hypot(w.samples()[0].pose.x + 0.5, w.samples()[0].pose.y) < 1e-6);
  CHECK(w.controller().route(0).empty());
}

TEST_CASE("the direct controller is the go-to law at the period's targets", "[physics]") {
  RobotsDef def;
  DirectController direct(def);
  RobotSample a, b;
  a.target = {1.0, 0.5}, b.target = {-2.0, 0.25};
  const RobotSample robots[] = {a, b};
  direct.update(robots);
  for (const Pose& p : {Pose{0.0, 0.0, 0.0}, Pose{0.3, -0.2, 2.0}}) {
    const WheelCommand got0 = direct.command(0, p), want0 = go_to(p, a.target, def);
    const WheelCommand got1 = direct.command(1, p), want1 = go_to(p, b.target, def);
    CHECK((got0.left == want0.left && got0.right == want0.right));
    CHECK((got1.left == want1.left && got1.right == want1.right));
    CHECK(want0.left != want1.left);  // the two targets give two commands: the index is used
  }
  CHECK(direct.route(0).empty());
}
