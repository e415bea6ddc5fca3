#pragma once
// Where a robot's centre may go, and the way there: the arena in square cells, a cell blocked when
// its centre lies closer than `clearance` to an obstacle or a wall (the obstacles inflated by the
// robot's footprint), searched with A* and shortened along lines of sight. Pure: no Box2D.
//
// The cells cover the arena when it fits in the cell limit at the resolution asked for; a larger
// arena gets cells over the obstacles' bounds only (padded by the clearance and two cells), and the
// rest of it, where there is no obstacle, is free but for the clearance of the arena's wall: a
// point out there is taken to the cell it faces on their edge, in a straight line. Only when the
// obstacles' bounds themselves are too large are the cells coarsened (doubled until they fit).
//
// Cells wider than twice the clearance (so coarsened) are blocked conservatively instead: when any point of the cell may lie within the clearance (its centre
// within the clearance plus half its diagonal of an obstacle, plus half its side of the arena's
// wall). By their centres alone a wall's band of 2 clearance would fall between them and the wall
// vanish; so no wall is lost and a free cell is clear all over, at the price of gaps: one is open
// only when wider than about 2 clearance + (1 + sqrt 2) cells (docs/robots.md).
//
// A* runs on the 8-connected cells (a diagonal step only between two free side cells, so a path
// never squeezes between two blocked corners) with the octile distance as its heuristic, and
// breaks ties by cell index so the same query always gives the same path. The cell path is then
// pulled straight: from each waypoint the path jumps to the last cell still in sight.
//
// Built in the layout layer (src/layout/plan_grid.cpp): the scene's load checks [[robot]] goals on
// this same grid (plan_regions.hpp), so that its verdict is the planner's.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/physics_def.hpp"

namespace vipro::navigation {

using physics::Vec2;

// m: how far the navigator keeps a robot's centre from the obstacles and walls when it plans: the
// footprint, the chassis' reach plus robots.safety_margin
inline double plan_clearance(const physics::RobotsDef& robots) {
  return physics::body_reach(robots) + robots.safety_margin;
}

class PlanGrid {
 public:
  // at most `max_cells` cells: over the obstacles' bounds if the arena needs more, and a finer
  // resolution than those allow is coarsened
  PlanGrid(const physics::Arena& arena, std::span<const physics::Obstacle> obstacles, double clearance,
           double resolution, std::int64_t max_cells = 4'000'000);

  double resolution() const { return resolution_; }
  const physics::Arena& covered() const { return window_; }  // what the cells cover (above)
  std::int32_t columns() const { return cols_; }
  std::int32_t rows() const { return rows_; }
  // its cells are blocked conservatively (above): they are wider than twice the clearance
  bool conservative() const { return conservative_; }
  bool blocked(Vec2 p) const;  // outside the arena counts as blocked; beyond the cells, the wall's clearance
  // the segment a-b keeps out of blocked cells (checked every half cell; on conservative cells
  // every clearance, so that it never meets an obstacle)
  bool visible(Vec2 a, Vec2 b) const;
  // Waypoints from `start` to `goal`, the last one `goal` itself. A start or goal inside a
  // blocked cell is first moved to the nearest free cell (the goal is still the last waypoint: the
  // robot drives as close as the obstacle lets it). Empty when no free way connects them.
  std::vector<Vec2> plan(Vec2 start, Vec2 goal) const;

  // the free cell plan() searches from (or towards) for the point p: p's own cell, or the nearest
  // free one when p's is blocked (a point beyond the cells taken to their edge); -1 if none is free
  std::int64_t endpoint(Vec2 p) const;
  std::int64_t cells() const { return static_cast<std::int64_t>(blocked_.size()); }
  bool blocked_cell(std::int64_t cell) const { return blocked_[static_cast<std::size_t>(cell)] != 0; }
  Vec2 centre(std::int64_t cell) const;

 private:
  std::int64_t index(Vec2 p) const;  // -1 outside
  std::int64_t nearest_free(std::int64_t cell) const;  // -1 if none
  bool visible_through_cells(Vec2 a, Vec2 b) const;   // visible(), for cells over the obstacles only

  physics::Arena arena_;
  physics::Arena window_;  // what the cells cover: the arena, or the obstacles' region
  double resolution_;
  double clearance_;
  bool conservative_ = false;
  std::int32_t cols_ = 0, rows_ = 0;
  std::vector<std::uint8_t> blocked_;  // row-major from the arena's lower-left corner
};

}  // namespace vipro::navigation
