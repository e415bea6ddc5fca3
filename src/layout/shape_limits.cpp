#include "vipro/physics/shape_limits.hpp"

#include <box2d/b2_common.h>
#include <numbers>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <utility>

namespace vipro::physics {

namespace {

struct FloatPoint {
  float x, y;
};

// a coordinate as world.cpp hands it to Box2D
FloatPoint as_box2d(Vec2 p) { return {static_cast<float>(p.x), static_cast<float>(p.y)}; }

double apart(FloatPoint a, FloatPoint b) {
  return std::hypot(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y);
}

std::string format(const char* f, auto... args) {
  char buf[300];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

// `subject` names what is short and ends in "is" or "are"; `apart` for a distance between points
std::string too_short(const char* subject, double length, bool apart = false) {
  return format("%s %.3g mm%s in single precision, as Box2D gets it: below Box2D's smallest length, "
                "b2_linearSlop = %.3g mm",
                subject, length * 1e3, apart ? " apart" : "", smallest_length() * 1e3);
}

float cross(FloatPoint o, FloatPoint a, FloatPoint b) {
  const float ax = a.x - o.x, ay = a.y - o.y, bx = b.x - o.x, by = b.y - o.y;
  return ax * by - ay * bx;
}

// b2PolygonShape::Set's gift wrapping, in float as Box2D computes it: the hull's points in order
std::size_t box2d_hull(std::span<const FloatPoint> ps, std::array<std::size_t, b2_maxPolygonVertices>& hull) {
  const std::size_t n = ps.size();
  std::size_t i0 = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (ps[i].x > ps[i0].x || (ps[i].x == ps[i0].x && ps[i].y < ps[i0].y)) i0 = i;
  std::size_t m = 0, ih = i0;
  for (;;) {
    if (m == hull.size()) return m + 1;  // cannot happen for distinct points; never loop on
    hull[m] = ih;
    std::size_t ie = 0;
    for (std::size_t j = 1; j < n; ++j) {
      if (ie == ih) {
        ie = j;
        continue;
      }
      const float c = cross(ps[hull[m]], ps[ie], ps[j]);
      const float rx = ps[ie].x - ps[hull[m]].x, ry = ps[ie].y - ps[hull[m]].y;
      const float vx = ps[j].x - ps[hull[m]].x, vy = ps[j].y - ps[hull[m]].y;
      if (c < 0.0f || (c == 0.0f && vx * vx + vy * vy > rx * rx + ry * ry)) ie = j;
    }
    ++m;
    ih = ie;
    if (ie == i0) return m;
  }
}

// ComputeCentroid's area (its assert: area > b2_epsilon), triangles from the first point, in float
float box2d_area(std::span<const FloatPoint> ps, std::span<const std::size_t> hull) {
  const FloatPoint s = ps[hull[0]];
  float area = 0.0f;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const FloatPoint p2 = ps[hull[i]], p3 = ps[hull[(i + 1) % hull.size()]];
    const float e1x = p2.x - s.x, e1y = p2.y - s.y, e2x = p3.x - s.x, e2y = p3.y - s.y;
    area += 0.5f * (e1x * e2y - e1y * e2x);
  }
  return area;
}

}  // namespace

double smallest_length() { return static_cast<double>(b2_linearSlop); }

std::string polygon_problem(std::span<const Vec2> points) {
  const std::size_t n = points.size();
  if (n < 3 || n > b2_maxPolygonVertices)
    return format("a polygon has 3 to %d points (Box2D's b2_maxPolygonVertices), found %zu", b2_maxPolygonVertices, n);
  std::array<FloatPoint, b2_maxPolygonVertices> ps{};
  for (std::size_t k = 0; k < n; ++k) ps[k] = as_box2d(points[k]);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (const double d = apart(ps[i], ps[j]); !(d >= smallest_length()))
        return too_short(format("two of its corners (%zu and %zu) are", i, j).c_str(), d, true);
  const std::span<const FloatPoint> corners(ps.data(), n);
  std::array<std::size_t, b2_maxPolygonVertices> hull{};
  const std::size_t m = box2d_hull(corners, hull);
  if (m != n)
    return format("%zu of its %zu corners are on Box2D's convex hull (in single precision): the others are inside "
                  "it or on a line with their neighbours",
                  m, n);
  if (!(box2d_area(corners, std::span<const std::size_t>(hull.data(), m)) > b2_epsilon))
    return format("its area is below Box2D's b2_epsilon (%.3g m²) in single precision", static_cast<double>(b2_epsilon));
  return {};
}

std::string edge_problem(Vec2 a, Vec2 b) {
  const double d = apart(as_box2d(a), as_box2d(b));
  return d >= smallest_length() ? std::string() : too_short("a segment is", d);
}

std::string circle_problem(Vec2 centre, double radius) {
  (void)centre;  // a circle has no corners to round together: only its size matters
  const double diameter = 2.0 * static_cast<double>(static_cast<float>(radius));
  return diameter >= smallest_length() ? std::string() : too_short("its diameter is", diameter);
}

std::string obstacle_problem(const Obstacle& o) {
  if (o.shape == ObstacleShape::circle) return circle_problem(o.center, o.radius);
  if (o.shape != ObstacleShape::polyline) return polygon_problem(o.points);
  for (std::size_t k = 0; k + 1 < o.points.size(); ++k)
    if (std::string p = edge_problem(o.points[k], o.points[k + 1]); !p.empty())
      return format("segment %zu: ", k) + p;
  return {};
}

ChassisProblem chassis_problem(const RobotsDef& robots) {
  double area = 0.0;
  if (robots.shape == Shape::disc) {
    if (std::string p = circle_problem({}, robots.radius); !p.empty()) return {"radius", p};
    area = std::numbers::pi * robots.radius * robots.radius;
  } else {
    for (const auto& [key, side] : {std::pair{"length", robots.length}, std::pair{"width", robots.width}})
      if (!(static_cast<float>(side) >= b2_linearSlop)) return {key, too_short("the chassis' side is", side)};
    area = robots.length * robots.width;
  }
  // world.cpp gives Box2D the density; below float's smallest normal number the body has no mass
  if (!(static_cast<float>(robots.mass / area) >= FLT_MIN))
    return {"mass", format("%.3g kg over the chassis' %.3g m² is a density Box2D's single precision cannot hold",
                           robots.mass, area)};
  return {};
}

}  // namespace vipro::physics
