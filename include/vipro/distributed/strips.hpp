#pragma once
// Topology "disk" over R ranks (docs/distributed.md, "The disk radio"): the agents are cut into R
// strips of where they stand at row 0, across the longer side of the box they fill, so that a
// rank's agents hear mostly each other and the other ranks' agents near its strip's edges. The
// pure part (no MPI): who owns whom, and which of a rank's agents another rank's radio may pair.

#include <cstdint>
#include <span>
#include <vector>

namespace vipro::distributed {

// every rank's agents (ascending ids), rank r's the r-th strip along the longer side of the box
// of (x[i], y[i]): agents sorted by that coordinate, then the other, then id, and cut into blocks
// of block_of's sizes (no two ranks' counts differ by more than one agent)
std::vector<std::vector<std::int32_t>> cut_into_strips(std::span<const double> x, std::span<const double> y, int ranks);

// the axis-aligned box a rank's agents stand in
struct Box {
  double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
  // whether (px, py) may be within `range` of a point of the box: the distance to the box, with a
  // margin far above the radio's own rounding (a superset is safe; a point missed is not)
  bool within(double px, double py, double range) const;
  // whether a point of this box may be within `range` of a point of `other` (the same margin):
  // true whenever within() is for a point of this box, and the same both ways
  bool near(const Box& other, double range) const;
};

}  // namespace vipro::distributed
