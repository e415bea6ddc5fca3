#pragma once
// What the planner's tests build their maps from (test_plan_regions, test_coarse_cells,
// test_nearest_free): a counter-based draw, so the same maps come on every run, and walls.

#include <cstdint>
#include <vector>

#include "vipro/navigation/plan_grid.hpp"
#include "vipro/physics/obstacles.hpp"

namespace vipro::navigation::test_maps {

// a counter-based uniform draw in [lo, hi) (splitmix64 of k)
inline double uniform(std::uint64_t k, double lo, double hi) {
  std::uint64_t z = (k + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
}

inline physics::Obstacle wall(Vec2 a, Vec2 b) {
  physics::Obstacle o;
  o.shape = physics::ObstacleShape::polyline;
  o.points = {a, b};
  return o;
}

// a square pen of polylines round c, half-side h, with a gap of `gap` m in its east side (0: closed)
inline std::vector<physics::Obstacle> pen(Vec2 c, double h, double gap) {
  const double x0 = c.x - h, x1 = c.x + h, y0 = c.y - h, y1 = c.y + h;
  std::vector<physics::Obstacle> out = {wall({x0, y0}, {x1, y0}), wall({x0, y1}, {x1, y1}), wall({x0, y0}, {x0, y1})};
  if (gap <= 0.0) {
    out.push_back(wall({x1, y0}, {x1, y1}));
  } else {
    out.push_back(wall({x1, y0}, {x1, c.y - gap / 2.0}));
    out.push_back(wall({x1, c.y + gap / 2.0}, {x1, y1}));
  }
  return out;
}

}  // namespace vipro::navigation::test_maps
