#include "vipro/navigation/assignment.hpp"

#include <limits>
#include <stdexcept>

namespace vipro::navigation {

std::vector<std::int32_t> assign_least_cost(std::span<const double> cost, std::size_t n) {
  if (cost.size() != n * n) throw std::invalid_argument("assign_least_cost: the cost matrix is not n x n");
  constexpr double inf = std::numeric_limits<double>::infinity();
  // 1-based: column 0 is a virtual start; row_of[j] is the robot in slot j (0: none yet)
  std::vector<double> row_potential(n + 1, 0.0), column_potential(n + 1, 0.0);
  std::vector<std::size_t> row_of(n + 1, 0), came_from(n + 1, 0);
  for (std::size_t robot = 1; robot <= n; ++robot) {
    // Dijkstra over the reduced costs, from the virtual column holding the new robot, to the first
    // free slot; then flip the assignments along the way found.
    row_of[0] = robot;
    std::size_t column = 0;
    std::vector<double> reach(n + 1, inf);
    std::vector<bool> done(n + 1, false);
    do {
      done[column] = true;
      const std::size_t row = row_of[column];
      double best = inf;
      std::size_t next = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (done[j]) continue;
        const double reduced = cost[(row - 1) * n + (j - 1)] - row_potential[row] - column_potential[j];
        if (reduced < reach[j]) reach[j] = reduced, came_from[j] = column;
        if (reach[j] < best) best = reach[j], next = j;
      }
      if (next == 0) throw std::invalid_argument("assign_least_cost: a cost is not finite");
      for (std::size_t j = 0; j <= n; ++j) {
        if (done[j]) {
          row_potential[row_of[j]] += best;
          column_potential[j] -= best;
        } else {
          reach[j] -= best;
        }
      }
      column = next;
    } while (row_of[column] != 0);
    while (column != 0) {
      const std::size_t previous = came_from[column];
      row_of[column] = row_of[previous];
      column = previous;
    }
  }
  std::vector<std::int32_t> slot(n, -1);
  for (std::size_t j = 1; j <= n; ++j) slot[row_of[j] - 1] = static_cast<std::int32_t>(j - 1);
  return slot;
}

std::vector<std::int32_t> assign_nearest(std::span<const physics::Vec2> from, std::span<const physics::Vec2> to) {
  if (from.size() != to.size()) throw std::invalid_argument("assign_nearest: as many robots as points, please");
  const std::size_t n = from.size();
  std::vector<double> cost(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = from[i].x - to[j].x, dy = from[i].y - to[j].y;
      cost[i * n + j] = dx * dx + dy * dy;
    }
  return assign_least_cost(cost, n);
}

}  // namespace vipro::navigation
