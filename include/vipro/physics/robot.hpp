#pragma once
// What the rest of vipro sees of a robot: plain numbers, no Box2D types.

#include <cmath>
#include <numbers>

#include "vipro/physics/geometry.hpp"

namespace vipro::physics {

struct Pose {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, heading of the chassis, counter-clockwise from +x
};

struct RobotSample {
  Pose pose;
  double v = 0.0;      // m/s, forward speed of the axle centre
  double omega = 0.0;  // rad/s
  double lateral = 0.0;  // m/s, sideways speed of the axle centre (the no-slip constraint keeps it ~0)
  Vec2 target;         // m
  Pose measured;       // what the robot's sensors say (the true pose without [sensing] noise)
};

inline double wrap_angle(double a) {  // to (-π, π]
  constexpr double pi = std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -pi) a += two_pi;
  if (a > pi) a -= two_pi;
  return a;
}

}  // namespace vipro::physics
