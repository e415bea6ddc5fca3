#pragma once
// Which free cells of a PlanGrid one can go between: its connected regions, labelled once in
// O(cells), so that whether plan() finds a way is known without searching for it.
//
// plan() searches the 8-connected cells, but a diagonal step only between two free side cells:
// that step can always be made as two side steps, so its regions are those of the 4-connected free
// cells. connected() then asks what plan() asks, in its order: the two points in sight of each
// other, or their endpoint() cells in one region. plan(a, b) is empty exactly when connected(a, b)
// is false (tests/navigation/test_plan_regions.cpp checks it on random maps).

#include <cstdint>
#include <vector>

#include "vipro/navigation/plan_grid.hpp"

namespace vipro::navigation {

class PlanRegions {
 public:
  explicit PlanRegions(const PlanGrid& grid);  // keeps a reference: the grid must outlive it

  bool connected(Vec2 a, Vec2 b) const;
  std::int32_t regions() const { return regions_; }
  // the region of cell c, numbered from 0 in the order of their first cells; -1 for a blocked cell
  std::int32_t region(std::int64_t cell) const { return label_[static_cast<std::size_t>(cell)]; }

 private:
  const PlanGrid& grid_;
  std::vector<std::int32_t> label_;
  std::int32_t regions_ = 0;
};

}  // namespace vipro::navigation
