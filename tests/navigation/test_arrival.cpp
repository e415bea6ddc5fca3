// The braking approach to a fixed goal (arrival.hpp): far off it is the go-to law bit for bit; near
// the goal it brakes on the curve the braking guard assumes, and arrives in a fraction of the
// go-to law's exponential tail without overshooting.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "vipro/navigation/arrival.hpp"

using namespace vipro;
using navigation::arrival_speed;

namespace {

// a robot facing +x driven along x by `law` towards x = 0 from `start` at `speed`: its set speed
// rate-limited at max_wheel_accel, the chassis following it with the servo's lag (m / 2 gain);
// returns the time until it stays within 0.01 m, and the farthest it went past the goal
struct Approach {
  double arrival, overshoot;
};

template <class Law>
Approach approach(Law law, double start, double speed, const physics::RobotsDef& def) {
  const double dt = 1e-3, lag = def.mass / (2.0 * def.wheel_gain);
  double x = start, set = speed, v = speed, arrival = -1.0, past = 0.0;
  for (double t = 0.0; t < 10.0; t += dt) {
    const physics::WheelCommand w = law(physics::Pose{x, 0.0, std::numbers::pi});  // facing the goal
    const double want = (w.left + w.right) / 2.0;
    set += std::clamp(want - set, -def.max_wheel_accel * dt, def.max_wheel_accel * dt);
    v += (set - v) * dt / lag;
    x -= v * dt;
    past = std::max(past, -x);
    if (std::fabs(x) < 0.01) {
      if (arrival < 0.0) arrival = t;
    } else {
      arrival = -1.0;
    }
  }
  return {arrival, past};
}

}  // namespace

TEST_CASE("arrival: the speed profile is the top speed, then the braking curve, then a line", "[navigation][arrival]") {
  const physics::RobotsDef def;  // 0.5 m/s, 2 m/s², position_tolerance 5 mm
  const double a = def.max_wheel_accel / 2.0;
  CHECK(arrival_speed(1.0, def) == def.max_wheel_speed);
  CHECK(arrival_speed(0.125, def) == Approx(0.5));  // the curve meets the top speed at v² / 2a
  CHECK(arrival_speed(0.05, def) == Approx(std::sqrt(2.0 * a * 0.05)));
  CHECK(arrival_speed(0.02, def) == Approx(std::sqrt(2.0 * a * 0.02)));  // the line meets the curve at 4 tolerances
  CHECK(arrival_speed(0.01, def) == Approx(10.0 * 0.01));
  CHECK(arrival_speed(0.0, def) == 0.0);
  for (double rho = 0.0; rho < 1.0; rho += 0.001) CHECK(arrival_speed(rho, def) <= std::sqrt(2.0 * a * rho) + 1e-15);
}

TEST_CASE("arrival: far off the go-to law bit for bit, near the goal it arrives without the exponential tail",
          "[navigation][arrival]") {
  const physics::RobotsDef def;
  for (double x : {0.4, 1.0, 5.0})
    for (double theta : {0.0, 0.7, 2.0, 3.0}) {
      const physics::Pose pose{x, 0.3, theta};
      const physics::WheelCommand a = navigation::arrive(pose, {0.0, 0.0}, def), g = physics::go_to(pose, {0.0, 0.0}, def);
      CHECK(a.left == g.left);
      CHECK(a.right == g.right);
    }
  const Approach braking = approach([&](const physics::Pose& p) { return navigation::arrive(p, {0.0, 0.0}, def); }, 0.6, 0.5, def);
  const Approach go_to = approach([&](const physics::Pose& p) { return physics::go_to(p, {0.0, 0.0}, def); }, 0.6, 0.5, def);
  INFO("braking " << braking.arrival << " s, go_to " << go_to.arrival << " s");
  REQUIRE(braking.arrival > 0.0);
  REQUIRE(go_to.arrival > 0.0);
  // the tail: 0.33 m to 0.01 m at 1.5/s is 2.3 s against 0.5 s braking from 0.5 m/s (measured 2.74 s, 1.27 s)
  CHECK(go_to.arrival - braking.arrival > 1.2);
  CHECK(braking.overshoot < 0.01);  // it never leaves the goal's 1 cm once there
}
