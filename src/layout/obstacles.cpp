#include "vipro/physics/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace vipro::physics {

namespace {

Vec2 segment_closest(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

// > 0 when o, a, b turn counter-clockwise
double cross(Vec2 o, Vec2 a, Vec2 b) { return physics::cross(a - o, b - o); }

// inside a convex, counter-clockwise polygon
bool inside(std::span<const Vec2> poly, Vec2 p) {
  for (std::size_t i = 0; i < poly.size(); ++i)
    if (cross(poly[i], poly[(i + 1) % poly.size()], p) < 0.0) return false;
  return true;
}

// segments p-q and r-s meet (touching counts)
bool segments_meet(Vec2 p, Vec2 q, Vec2 r, Vec2 s) {
  const double d1 = cross(r, s, p), d2 = cross(r, s, q), d3 = cross(p, q, r), d4 = cross(p, q, s);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](Vec2 a, Vec2 b, Vec2 c, double d) {  // c on segment a-b, given it is on the line
    return d == 0.0 && std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
           c.y <= std::max(a.y, b.y);
  };
  return on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4);
}

}  // namespace

void place_chassis(const RobotsDef& robots, Pose pose, Obstacle& into) {
  into.center = {pose.x, pose.y};
  if (robots.shape == Shape::disc) {
    into.shape = ObstacleShape::circle;
    into.radius = robots.radius;
    into.points.clear();
    return;
  }
  into.shape = ObstacleShape::polygon;  // convex: crosses() tests its inside too
  const double c = std::cos(pose.theta), s = std::sin(pose.theta), hl = robots.length / 2.0, hw = robots.width / 2.0;
  const double corner[4][2] = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  into.points.resize(4);
  for (int k = 0; k < 4; ++k)
    into.points[static_cast<std::size_t>(k)] = {pose.x + c * corner[k][0] - s * corner[k][1], pose.y + s * corner[k][0] + c * corner[k][1]};
}

bool crosses(const Obstacle& o, Vec2 a, Vec2 b) {
  if (o.shape == ObstacleShape::circle) {
    const Vec2 q = segment_closest(o.center, a, b);
    return std::hypot(q.x - o.center.x, q.y - o.center.y) <= o.radius;
  }
  const bool closed = o.shape != ObstacleShape::polyline;
  if (closed && inside(o.points, a)) return true;
  const std::size_t n = o.points.size(), edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i)
    if (segments_meet(a, b, o.points[i], o.points[(i + 1) % n])) return true;
  return false;
}

namespace {

// the least distance between two segments that do not meet: from an end of one to the other
double apart(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto gap = [](Vec2 p, Vec2 u, Vec2 v) {
    const Vec2 q = segment_closest(p, u, v);
    return std::hypot(q.x - p.x, q.y - p.y);
  };
  return std::min({gap(a, c, d), gap(b, c, d), gap(c, a, b), gap(d, a, b)});
}

}  // namespace

double segment_distance(const Obstacle& o, Vec2 a, Vec2 b) {
  if (crosses(o, a, b)) return 0.0;
  if (o.shape == ObstacleShape::circle) {
    const Vec2 q = segment_closest(o.center, a, b);
    return std::hypot(q.x - o.center.x, q.y - o.center.y) - o.radius;
  }
  const std::size_t n = o.points.size(), edges = o.shape != ObstacleShape::polyline ? n : n - 1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < edges; ++i) best = std::min(best, apart(a, b, o.points[i], o.points[(i + 1) % n]));
  return n == 1 ? distance_to(o, a) : best;
}

Vec2 closest_point(const Obstacle& o, Vec2 p) {
  if (o.shape == ObstacleShape::circle) {
    const double dx = p.x - o.center.x, dy = p.y - o.center.y, d = std::hypot(dx, dy);
    if (d <= o.radius) return p;
    return {o.center.x + dx * o.radius / d, o.center.y + dy * o.radius / d};
  }
  const bool closed = o.shape != ObstacleShape::polyline;
  if (closed && inside(o.points, p)) return p;
  Vec2 best = o.points[0];
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t n = o.points.size(), edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i) {
    const Vec2 q = segment_closest(p, o.points[i], o.points[(i + 1) % n]);
    const double d2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
    if (d2 < best_d2) best_d2 = d2, best = q;
  }
  return best;
}

double distance_to(const Obstacle& o, Vec2 p) {
  if (o.shape == ObstacleShape::circle) return std::max(0.0, std::hypot(p.x - o.center.x, p.y - o.center.y) - o.radius);
  const Vec2 q = closest_point(o, p);
  return std::hypot(q.x - p.x, q.y - p.y);
}

Bounds bounds_of(const Obstacle& o) {
  if (o.shape == ObstacleShape::circle)
    return {o.center.x - o.radius, o.center.y - o.radius, o.center.x + o.radius, o.center.y + o.radius};
  Bounds b{o.points[0].x, o.points[0].y, o.points[0].x, o.points[0].y};
  for (const Vec2& q : o.points)
    b = {std::min(b.min_x, q.x), std::min(b.min_y, q.y), std::max(b.max_x, q.x), std::max(b.max_y, q.y)};
  return b;
}

Obstacle make_box(Vec2 c, double w, double h, double angle) {
  Obstacle o;
  o.shape = ObstacleShape::box;
  o.center = c;
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (const auto& [u, v] : {std::pair{-0.5, -0.5}, std::pair{0.5, -0.5}, std::pair{0.5, 0.5}, std::pair{-0.5, 0.5}})
    o.points.push_back({c.x + ca * u * w - sa * v * h, c.y + sa * u * w + ca * v * h});
  return o;
}

std::vector<Obstacle> merge_occupied(std::span<const std::uint8_t> occupied, std::int32_t width, std::int32_t height,
                                     double resolution, Vec2 origin, std::size_t limit) {
  // open rectangles by their run [x0, x1): the row (from the bottom) where they start
  struct Open {
    std::int32_t bottom = 0, top = 0;  // rows from the bottom, [bottom, top]
  };
  std::map<std::pair<std::int32_t, std::int32_t>, Open> open;
  std::vector<Obstacle> out;
  auto close = [&](std::pair<std::int32_t, std::int32_t> run, const Open& o) {
    const double w = (run.second - run.first) * resolution, h = (o.top - o.bottom + 1) * resolution;
    out.push_back(make_box({origin.x + run.first * resolution + w / 2.0, origin.y + o.bottom * resolution + h / 2.0},
                           w, h, 0.0));
  };
  for (std::int32_t r = 0; r < height; ++r) {  // r: rows from the bottom
    const std::int32_t image_row = height - 1 - r;
    std::map<std::pair<std::int32_t, std::int32_t>, Open> next;
    for (std::int32_t x = 0; x < width;) {
      if (!occupied[static_cast<std::size_t>(image_row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]) {
        ++x;
        continue;
      }
      std::int32_t end = x;
      while (end < width &&
             occupied[static_cast<std::size_t>(image_row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(end)])
        ++end;
      const auto run = std::make_pair(x, end);
      auto it = open.find(run);
      if (it != open.end()) {
        next[run] = {it->second.bottom, r};
        open.erase(it);
      } else {
        next[run] = {r, r};
      }
      x = end;
    }
    for (const auto& [run, o] : open) close(run, o);  // runs that did not continue into this row
    open = std::move(next);
    if (out.size() + open.size() >= limit) break;  // each open run is one more box
  }
  for (const auto& [run, o] : open) close(run, o);
  if (out.size() > limit) out.resize(limit);
  return out;
}

}  // namespace vipro::physics
