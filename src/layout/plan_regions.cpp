#include "vipro/navigation/plan_regions.hpp"

namespace vipro::navigation {

// a flood fill from each unlabelled free cell, over the 4-neighbours, with an explicit stack (a
// map's free space may be millions of cells)
PlanRegions::PlanRegions(const PlanGrid& grid) : grid_(grid), label_(static_cast<std::size_t>(grid.cells()), -1) {
  const std::int64_t cols = grid.columns(), rows = grid.rows();
  std::vector<std::int64_t> stack;
  for (std::int64_t seed = 0; seed < grid.cells(); ++seed) {
    if (grid.blocked_cell(seed) || label_[static_cast<std::size_t>(seed)] >= 0) continue;
    const std::int32_t id = regions_++;
    label_[static_cast<std::size_t>(seed)] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::int64_t c = stack.back();
      stack.pop_back();
      const std::int64_t x = c % cols, y = c / cols;
      const std::int64_t next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : next) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= cols || q[1] >= rows) continue;
        const std::int64_t n = q[1] * cols + q[0];
        if (grid.blocked_cell(n) || label_[static_cast<std::size_t>(n)] >= 0) continue;
        label_[static_cast<std::size_t>(n)] = id;
        stack.push_back(n);
      }
    }
  }
}

bool PlanRegions::connected(Vec2 a, Vec2 b) const {
  if (grid_.visible(a, b)) return true;
  const std::int64_t from = grid_.endpoint(a), to = grid_.endpoint(b);
  return from >= 0 && to >= 0 && label_[static_cast<std::size_t>(from)] == label_[static_cast<std::size_t>(to)];
}

}  // namespace vipro::navigation
