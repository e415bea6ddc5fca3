#pragma once
// The plane's vectors, written once for every layer that does geometry with them (the scene's
// obstacle checks, the obstacles and arena, ORCA, the navigator). A public header because Vec2 is
// part of the public robot types (robot.hpp, physics_def.hpp); no Box2D.
//
// Each operator is the plain expression, in the order the hand-written copies it replaces had
// (a.x * b.y - a.y * b.x, not a fused or reordered form): vipro builds with -ffp-contract=off and
// promises the same bits everywhere, so a rewrite that reorders an operation changes outputs.

namespace vipro::physics {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// the z of the 3-D cross product: > 0 when b lies counter-clockwise of a
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

}  // namespace vipro::physics
