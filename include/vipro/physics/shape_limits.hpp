#pragma once
// What Box2D 2.4.1 accepts, checked before a shape reaches it. Box2D checks its input with
// assert(), which aborts the whole process (and a Python interpreter with it), so every shape vipro
// gives it (obstacles, the map's boxes, the chassis, the arena's walls) is checked here first, by
// the scene loader, where the message can point at the key. The checks are made on the single-
// precision vertices Box2D is given (world.cpp converts each coordinate with static_cast<float>):
// a shape far from the origin whose corners round together in float is refused as well.
//
// Only Box2D's constants are used here (b2_linearSlop, b2_maxPolygonVertices, b2_epsilon), so this
// stays in the Box2D-free layout layer.

#include <cstddef>
#include <span>
#include <string>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

// Box2D's b2_linearSlop (5 mm), its collision tolerance: the shortest side, edge or diameter of any
// shape. Box2D welds polygon corners closer than half of it (and asserts when fewer than three are
// left); requiring the full slop leaves a factor two for the rounding to float.
double smallest_length();

// the most obstacles (polyline segments, polygons, circles, the map's boxes) one scene may hold:
// each is a Box2D fixture with a broad-phase proxy, and the navigator's plan grid and the radio's
// wall tests visit them all
constexpr std::size_t max_obstacle_parts = 20000;
// the most points one polyline may have
constexpr std::size_t max_polyline_points = 10000;

// "" when Box2D takes the shape, else why not (a sentence without the key's name)
std::string polygon_problem(std::span<const Vec2> points);  // convex, 3..8 points
std::string edge_problem(Vec2 a, Vec2 b);                   // a two-sided segment
std::string circle_problem(Vec2 centre, double radius);
std::string obstacle_problem(const Obstacle& o);             // by its shape, each segment of a polyline
// the chassis: a box of length x width, or a disc of radius; and its density (mass / area) in float
struct ChassisProblem {
  const char* key = nullptr;  // the [robots] key at fault: "length", "width", "radius", "mass"
  std::string message;        // empty: Box2D takes it
};
ChassisProblem chassis_problem(const RobotsDef& robots);

}  // namespace vipro::physics
