#include "vipro/navigation/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::navigation {

void NeighbourGrid::rebuild(std::span<const physics::Vec2> positions, double radius) {
  positions_.assign(positions.begin(), positions.end());
  radius_ = radius;
  double max_x = 0.0, max_y = 0.0;
  min_x_ = min_y_ = 0.0;
  if (!positions.empty()) {
    min_x_ = max_x = positions[0].x;
    min_y_ = max_y = positions[0].y;
  }
  for (const physics::Vec2& p : positions) {
    min_x_ = std::min(min_x_, p.x), max_x = std::max(max_x, p.x);
    min_y_ = std::min(min_y_, p.y), max_y = std::max(max_y, p.y);
  }
  // at most about 4 cells per robot: a robot far away from the rest widens the cells, not the memory
  cell_ = std::max(radius, 1e-6);
  const double budget = 4.0 * static_cast<double>(positions.size()) + 16.0;
  while (((max_x - min_x_) / cell_ + 1.0) * ((max_y - min_y_) / cell_ + 1.0) > budget) cell_ *= 2.0;
  cols_ = static_cast<std::int64_t>((max_x - min_x_) / cell_) + 1;
  rows_ = static_cast<std::int64_t>((max_y - min_y_) / cell_) + 1;
  // counting sort by cell, robots in index order within each
  first_.assign(static_cast<std::size_t>(cols_ * rows_) + 1, 0);
  std::int64_t cx = 0, cy = 0;
  for (const physics::Vec2& p : positions) ++first_[static_cast<std::size_t>(cell_of(p.x, p.y, cx, cy)) + 1];
  for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
  order_.resize(positions.size());
  fill_.assign(first_.begin(), first_.end() - 1);
  for (std::size_t i = 0; i < positions.size(); ++i)
    order_[fill_[static_cast<std::size_t>(cell_of(positions[i].x, positions[i].y, cx, cy))]++] = static_cast<std::uint32_t>(i);
  placed_.resize(positions.size());
  for (std::size_t k = 0; k < order_.size(); ++k) placed_[k] = positions[order_[k]];
}

std::int64_t NeighbourGrid::cell_of(double x, double y, std::int64_t& cx, std::int64_t& cy) const {
  cx = std::clamp(static_cast<std::int64_t>((x - min_x_) / cell_), std::int64_t{0}, cols_ - 1);
  cy = std::clamp(static_cast<std::int64_t>((y - min_y_) / cell_), std::int64_t{0}, rows_ - 1);
  return cy * cols_ + cx;
}

void NeighbourGrid::collect(std::size_t i) const {
  found_.clear();
  const physics::Vec2 p = positions_[i];
  std::int64_t cx = 0, cy = 0;
  cell_of(p.x, p.y, cx, cy);
  const double r2 = radius_ * radius_;
  for (std::int64_t y = std::max<std::int64_t>(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y)
    for (std::int64_t x = std::max<std::int64_t>(0, cx - 1); x <= std::min(cols_ - 1, cx + 1); ++x) {
      const auto c = static_cast<std::size_t>(y * cols_ + x);
      for (std::uint32_t k = first_[c]; k < first_[c + 1]; ++k) {
        const std::size_t j = order_[k];
        if (j == i) continue;
        const double dx = placed_[k].x - p.x, dy = placed_[k].y - p.y, d2 = dx * dx + dy * dy;
        if (d2 <= r2) found_.emplace_back(d2, j);
      }
    }
}

void NeighbourGrid::within(std::size_t i, std::vector<Near>& out) const {
  collect(i);
  out.clear();
  for (const auto& f : found_) out.push_back({f.second, f.first});
  std::sort(out.begin(), out.end(), [](const Near& a, const Near& b) { return a.index < b.index; });
}

void NeighbourGrid::near(std::size_t i, std::size_t limit, std::vector<std::size_t>& out) const {
  out.clear();
  collect(i);
  const std::size_t keep = std::min(limit, found_.size());
  std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(keep), found_.end());
  for (std::size_t k = 0; k < keep; ++k) out.push_back(found_[k].second);
}

}  // namespace vipro::navigation
