#pragma once
// Geometry of the static obstacles (pure: no Box2D), shared by the scene loader's checks, the
// tests and the planner: distances, and an occupancy grid merged into a few boxes.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/physics_def.hpp"
#include "vipro/physics/robot.hpp"

namespace vipro::physics {

// the distance from p to the obstacle's region (0 inside a box, polygon or circle)
double distance_to(const Obstacle& o, Vec2 p);
// a robot's chassis where it stands, as an obstacle: a circle for a disc, the box's 4 corners
// (counter-clockwise) for a box; `into` keeps its storage, so a caller can reuse it every step
void place_chassis(const RobotsDef& robots, Pose pose, Obstacle& into);
// the point of the obstacle's region nearest p (p itself inside)
Vec2 closest_point(const Obstacle& o, Vec2 p);
// whether the segment a-b meets the obstacle's region (its edges, or its inside)
bool crosses(const Obstacle& o, Vec2 a, Vec2 b);
// the least distance from a point of the segment a-b to the obstacle's region (0 if it crosses)
double segment_distance(const Obstacle& o, Vec2 a, Vec2 b);
// the axis-aligned box around it
struct Bounds {
  double min_x, min_y, max_x, max_y;
};
Bounds bounds_of(const Obstacle& o);

// a box of size (w, h) centred at c, turned by `angle` radians counter-clockwise
Obstacle make_box(Vec2 c, double w, double h, double angle);

// Occupied cells of a grid (row 0 at the top, as images are stored) into boxes: runs of occupied
// cells along each row, merged with the identical run of the rows below them. `origin` is the
// world position of the grid's lower-left corner, `resolution` metres per cell. It stops once it
// has made `limit` boxes (a checkerboard of 20000² pixels would make 2·10⁸): the caller, seeing
// `limit` of them, refuses the map.
std::vector<Obstacle> merge_occupied(std::span<const std::uint8_t> occupied, std::int32_t width, std::int32_t height,
                                     double resolution, Vec2 origin, std::size_t limit = SIZE_MAX);

}  // namespace vipro::physics
