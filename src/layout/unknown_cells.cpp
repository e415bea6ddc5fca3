#include "vipro/physics/unknown_cells.hpp"

#include <cmath>
#include <cstdint>

namespace vipro::physics {

bool on_unknown_cell(const PhysicsDef& physics, Vec2 p) {
  if (!physics.map || !physics.map->unknown) return false;
  const MapInfo& m = *physics.map;
  const double fx = std::floor((p.x - m.origin_x) / m.resolution), fy = std::floor((p.y - m.origin_y) / m.resolution);
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= m.width && fy <= m.height)) return false;  // off the image (or NaN)
  const auto column = static_cast<std::int64_t>(std::fmin(fx, m.width - 1.0));
  const auto from_bottom = static_cast<std::int64_t>(std::fmin(fy, m.height - 1.0));
  const std::int64_t image_row = m.height - 1 - from_bottom;  // the image's row 0 is its top
  return (*m.unknown)[static_cast<std::size_t>(image_row * m.width + column)];
}

}  // namespace vipro::physics
