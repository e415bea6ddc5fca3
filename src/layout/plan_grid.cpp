#include "vipro/navigation/plan_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>

#include "vipro/physics/obstacles.hpp"

namespace vipro::navigation {

namespace {

bool fits(const physics::Arena& a, double resolution, std::int64_t max_cells) {
  const double w = a.max_x - a.min_x, h = a.max_y - a.min_y;
  return (w / resolution + 1.0) * (h / resolution + 1.0) <= static_cast<double>(max_cells);
}

// What the cells cover: the arena, when it fits in max_cells at this resolution (every scene's
// arena up to 100 x 100 m at the default 0.05 m); else only the obstacles' bounds, padded by the
// clearance (what a conservative cell adds, too) and two cells, so that its outer cells are free
// and any point beyond them, where there is no obstacle, reaches them in a straight line. A side
// that comes within that pad of the arena's wall goes to the wall: no strip too thin to plan in is
// left outside.
physics::Arena cells_region(const physics::Arena& arena, std::span<const physics::Obstacle> obstacles, double clearance,
                            double resolution, std::int64_t max_cells) {
  if (obstacles.empty() || fits(arena, resolution, max_cells)) return arena;
  physics::Bounds u = physics::bounds_of(obstacles[0]);
  for (const physics::Obstacle& o : obstacles) {
    const physics::Bounds b = physics::bounds_of(o);
    u = {std::min(u.min_x, b.min_x), std::min(u.min_y, b.min_y), std::max(u.max_x, b.max_x), std::max(u.max_y, b.max_y)};
  }
  const double slack = resolution > 2.0 * clearance ? resolution * std::sqrt(0.5) : 0.0;
  const double pad = clearance + slack + 2.0 * resolution;
  physics::Arena w{u.min_x - pad, u.min_y - pad, u.max_x + pad, u.max_y + pad};
  if (w.min_x < arena.min_x + pad) w.min_x = arena.min_x;
  if (w.min_y < arena.min_y + pad) w.min_y = arena.min_y;
  if (w.max_x > arena.max_x - pad) w.max_x = arena.max_x;
  if (w.max_y > arena.max_y - pad) w.max_y = arena.max_y;
  return w;
}

}  // namespace

PlanGrid::PlanGrid(const physics::Arena& arena, std::span<const physics::Obstacle> obstacles, double clearance,
                   double resolution, std::int64_t max_cells)
    : arena_(arena), resolution_(resolution), clearance_(clearance) {
  for (;; resolution_ *= 2.0) {
    window_ = cells_region(arena, obstacles, clearance, resolution_, max_cells);
    if (fits(window_, resolution_, max_cells)) break;
  }
  const double w = window_.max_x - window_.min_x, h = window_.max_y - window_.min_y;
  // A wall's band of 2 clearance blocks a closed chain of cells by their centres only while the
  // cells are no wider than it; wider cells are blocked by their squares, so that no wall vanishes.
  conservative_ = resolution_ > 2.0 * clearance;
  // how far past the clearance a blocked cell's centre may lie: the arena's walls by the square's
  // half side (exact), the obstacles by its half diagonal (any point of the square within reach)
  const double wall_slack = conservative_ ? resolution_ / 2.0 : 0.0;
  const double obstacle_slack = conservative_ ? resolution_ * std::sqrt(0.5) : 0.0;
  const double reach = clearance + obstacle_slack;
  cols_ = std::max(1, static_cast<std::int32_t>(std::ceil(w / resolution_)));
  rows_ = std::max(1, static_cast<std::int32_t>(std::ceil(h / resolution_)));
  blocked_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0);
  for (std::int64_t c = 0; c < static_cast<std::int64_t>(blocked_.size()); ++c) {
    const Vec2 p = centre(c);
    const double wall = std::min({p.x - arena.min_x, arena.max_x - p.x, p.y - arena.min_y, arena.max_y - p.y});
    if (wall < clearance + wall_slack) blocked_[static_cast<std::size_t>(c)] = 1;
  }
  for (const physics::Obstacle& o : obstacles) {
    const physics::Bounds b = physics::bounds_of(o);
    const auto x0 = std::max(0, static_cast<std::int32_t>(std::floor((b.min_x - reach - window_.min_x) / resolution_)));
    const auto y0 = std::max(0, static_cast<std::int32_t>(std::floor((b.min_y - reach - window_.min_y) / resolution_)));
    const auto x1 = std::min(cols_ - 1, static_cast<std::int32_t>(std::floor((b.max_x + reach - window_.min_x) / resolution_)));
    const auto y1 = std::min(rows_ - 1, static_cast<std::int32_t>(std::floor((b.max_y + reach - window_.min_y) / resolution_)));
    for (std::int32_t y = y0; y <= y1; ++y)
      for (std::int32_t x = x0; x <= x1; ++x) {
        const std::int64_t c = static_cast<std::int64_t>(y) * cols_ + x;
        if (!blocked_[static_cast<std::size_t>(c)] && physics::distance_to(o, centre(c)) < reach)
          blocked_[static_cast<std::size_t>(c)] = 1;
      }
  }
}

std::int64_t PlanGrid::index(Vec2 p) const {
  const double fx = (p.x - window_.min_x) / resolution_, fy = (p.y - window_.min_y) / resolution_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_)) return -1;
  return static_cast<std::int64_t>(fy) * cols_ + static_cast<std::int64_t>(fx);
}

Vec2 PlanGrid::centre(std::int64_t cell) const {
  return {window_.min_x + (static_cast<double>(cell % cols_) + 0.5) * resolution_,
          window_.min_y + (static_cast<double>(cell / cols_) + 0.5) * resolution_};
}

// beyond the cells: free but for the arena's wall (the cells cover every obstacle)
bool PlanGrid::blocked(Vec2 p) const {
  const std::int64_t c = index(p);
  if (c >= 0) return blocked_[static_cast<std::size_t>(c)] != 0;
  if (!(p.x >= arena_.min_x && p.x < arena_.max_x && p.y >= arena_.min_y && p.y < arena_.max_y)) return true;
  return std::min({p.x - arena_.min_x, arena_.max_x - p.x, p.y - arena_.min_y, arena_.max_y - p.y}) < clearance_;
}

// On conservative cells every point within the clearance of an obstacle lies in a blocked cell, and
// a segment that meets an obstacle runs at least the clearance through such points (from the point
// it meets, towards an end, or an end is itself one of them): samples a clearance apart catch it.
bool PlanGrid::visible(Vec2 a, Vec2 b) const {
  const bool whole = window_.min_x == arena_.min_x && window_.min_y == arena_.min_y && window_.max_x == arena_.max_x &&
                     window_.max_y == arena_.max_y;
  if (!whole) return visible_through_cells(a, b);
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double step = conservative_ ? std::min(0.5 * resolution_, clearance_) : 0.5 * resolution_;
  const auto n = static_cast<std::int64_t>(std::ceil(len / step));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = n == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(n);
    if (blocked({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})) return false;
  }
  return true;
}

// When the cells cover the obstacles' region only, a segment beyond them is blocked only by the
// arena's wall, and its distance to each of the four walls is least at one of its ends: the ends
// are tested, then the samples are taken along the part within the cells alone (a robot 2 km out
// would otherwise sample its whole way every half cell, every period).
bool PlanGrid::visible_through_cells(Vec2 a, Vec2 b) const {
  if (blocked(a) || blocked(b)) return false;
  double t0 = 0.0, t1 = 1.0;  // the part of a-b within the cells' rectangle (Liang-Barsky)
  const double d[2] = {b.x - a.x, b.y - a.y}, from[2] = {a.x, a.y};
  const double lo[2] = {window_.min_x, window_.min_y}, hi[2] = {window_.max_x, window_.max_y};
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (from[axis] < lo[axis] || from[axis] > hi[axis]) return true;
      continue;
    }
    double enter = (lo[axis] - from[axis]) / d[axis], leave = (hi[axis] - from[axis]) / d[axis];
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter), t1 = std::min(t1, leave);
  }
  if (t0 > t1) return true;
  const double len = std::hypot(d[0], d[1]) * (t1 - t0);
  const double step = conservative_ ? std::min(0.5 * resolution_, clearance_) : 0.5 * resolution_;
  const auto n = static_cast<std::int64_t>(std::ceil(len / step));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = t0 + (n == 0 ? 0.0 : (t1 - t0) * static_cast<double>(k) / static_cast<double>(n));
    if (blocked({a.x + t * d[0], a.y + t * d[1]})) return false;
  }
  return true;
}

namespace {

// Where the offset (dx, dy), |dx| + |dy| = d >= 1, sits on the ring of Manhattan distance d: a
// slot in [0, 4d), each quadrant's d cells in turn (the east axis in the first, the north in the
// second, ...)
std::size_t ring_slot(std::int64_t dx, std::int64_t dy, std::int64_t d) {
  if (dx > 0 && dy >= 0) return static_cast<std::size_t>(dy);
  if (dx <= 0 && dy > 0) return static_cast<std::size_t>(d - dx);
  if (dx < 0 && dy <= 0) return static_cast<std::size_t>(2 * d - dy);
  return static_cast<std::size_t>(3 * d + dx);
}

}  // namespace

// The free cell that a breadth-first search over the 4-neighbours from `cell` meets first, without
// the search's O(cells) visited array: plan() asks it on every plan for an end by a wall. That
// search takes the cells in rings of equal Manhattan distance d from `cell` (a 4-neighbour is one
// ring in or out), each ring in the order it reached them from the ring before: that ring's cells in
// turn, each one's neighbours +x, -x, +y, -y. The rings are built here in that order, each from the
// last, so the first free cell of the first ring holding one is the search's; no farther ring can
// beat it, as the search ends ring d before it starts ring d + 1. O(d²) for a free cell d away.
std::int64_t PlanGrid::nearest_free(std::int64_t cell) const {
  if (cell < 0) return -1;
  if (!blocked_[static_cast<std::size_t>(cell)]) return cell;
  const std::int64_t x0 = cell % cols_, y0 = cell / cols_;
  std::vector<std::int64_t> ring{cell}, outer;
  std::vector<std::uint8_t> reached;  // by slot of the outer ring
  for (std::int64_t d = 1; !ring.empty(); ++d) {
    outer.clear();
    reached.assign(static_cast<std::size_t>(4 * d), 0);
    for (const std::int64_t c : ring) {
      const std::int64_t x = c % cols_, y = c / cols_;
      const std::int64_t next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : next) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= cols_ || q[1] >= rows_) continue;
        const std::int64_t dx = q[0] - x0, dy = q[1] - y0;
        if (std::abs(dx) + std::abs(dy) != d) continue;  // back on the ring within
        const std::size_t slot = ring_slot(dx, dy, d);
        if (reached[slot]) continue;
        reached[slot] = 1;
        const std::int64_t n = q[1] * cols_ + q[0];
        if (!blocked_[static_cast<std::size_t>(n)]) return n;  // the ring's first free cell in the search's order
        outer.push_back(n);
      }
    }
    ring.swap(outer);
  }
  return -1;
}

std::int64_t PlanGrid::endpoint(Vec2 p) const {
  std::int64_t c = index(p);
  // beyond the cells: the cell it faces on their edge (the straight way there meets no obstacle)
  if (c < 0) c = index({std::clamp(p.x, window_.min_x, window_.max_x - 1e-9), std::clamp(p.y, window_.min_y, window_.max_y - 1e-9)});
  return nearest_free(c);
}

std::vector<Vec2> PlanGrid::plan(Vec2 start, Vec2 goal) const {
  if (visible(start, goal)) return {goal};
  const std::int64_t from = endpoint(start), to = endpoint(goal);
  if (from < 0 || to < 0) return {};

  const double diagonal = std::sqrt(2.0);
  const std::int64_t tx = to % cols_, ty = to / cols_;
  auto heuristic = [&](std::int64_t c) {
    const double dx = std::fabs(static_cast<double>(c % cols_ - tx)), dy = std::fabs(static_cast<double>(c / cols_ - ty));
    return std::max(dx, dy) + (diagonal - 1.0) * std::min(dx, dy);
  };
  std::vector<double> cost(blocked_.size(), std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(blocked_.size(), -1);
  using Entry = std::pair<double, std::int64_t>;  // (estimate, cell): ties go to the lower cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[static_cast<std::size_t>(from)] = 0.0;
  open.emplace(heuristic(from), from);
  auto free_at = [&](std::int64_t x, std::int64_t y) {
    return x >= 0 && y >= 0 && x < cols_ && y < rows_ && !blocked_[static_cast<std::size_t>(y * cols_ + x)];
  };
  while (!open.empty()) {
    const auto [estimate, c] = open.top();
    open.pop();
    if (c == to) break;
    const double g = cost[static_cast<std::size_t>(c)];
    if (estimate > g + heuristic(c) + 1e-9) continue;  // a stale entry
    const std::int64_t x = c % cols_, y = c / cols_;
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free_at(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (!free_at(x + dx, y) || !free_at(x, y + dy))) continue;  // no corner cutting
        const std::int64_t n = (y + dy) * cols_ + (x + dx);
        const double step = dx != 0 && dy != 0 ? diagonal : 1.0;
        if (g + step < cost[static_cast<std::size_t>(n)]) {
          cost[static_cast<std::size_t>(n)] = g + step;
          parent[static_cast<std::size_t>(n)] = c;
          open.emplace(g + step + heuristic(n), n);
        }
      }
  }
  if (from != to && parent[static_cast<std::size_t>(to)] < 0) return {};

  std::vector<Vec2> cells;  // goal to start
  for (std::int64_t c = to; c >= 0; c = parent[static_cast<std::size_t>(c)]) {
    cells.push_back(centre(c));
    if (c == from) break;
  }
  std::reverse(cells.begin(), cells.end());
  cells.push_back(goal);
  // string pulling: from each anchor, on to the last point still in sight
  std::vector<Vec2> way;
  Vec2 anchor = start;
  std::size_t k = 0;
  while (k < cells.size()) {
    std::size_t reach = k;
    while (reach + 1 < cells.size() && visible(anchor, cells[reach + 1])) ++reach;
    anchor = cells[reach];
    way.push_back(anchor);
    k = reach + 1;
  }
  return way;
}

}  // namespace vipro::navigation
