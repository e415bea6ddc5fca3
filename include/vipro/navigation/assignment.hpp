#pragma once
// Which formation slot each robot takes: the assignment of least total cost (the Hungarian method,
// Kuhn 1955, in its O(n³) shortest-augmenting-path form with row and column potentials). With
// squared travel distances as costs, the paths of an optimal assignment never cross: swapping two
// crossing robots' slots would shorten the total. Pure.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/robot.hpp"

namespace vipro::navigation {

// cost: n x n, row-major, cost[i * n + j] = robot i in slot j. Returns slot[i] for each robot; the
// lowest-index optimum when several tie (the method is deterministic).
std::vector<std::int32_t> assign_least_cost(std::span<const double> cost, std::size_t n);

// robots at `from` to the points `to` (as many): least total squared distance
std::vector<std::int32_t> assign_nearest(std::span<const physics::Vec2> from, std::span<const physics::Vec2> to);

}  // namespace vipro::navigation
