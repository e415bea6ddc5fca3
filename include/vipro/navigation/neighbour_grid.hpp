#pragma once
// Which robots are near which: a uniform grid of square cells, rebuilt every navigation step, so
// that finding a robot's neighbours costs the robots in its 3 x 3 cells instead of all N.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/physics/robot.hpp"

namespace vipro::navigation {

class NeighbourGrid {
 public:
  // cells at least `radius` wide, so every point within `radius` lies in the 3 x 3 cells around
  void rebuild(std::span<const physics::Vec2> positions, double radius);
  // the robots within the rebuild's radius of robot i, i excluded, nearest first (ties by index), at
  // most `limit` of them
  void near(std::size_t i, std::size_t limit, std::vector<std::size_t>& out) const;
  // every robot within the rebuild's radius of robot i, i excluded, by ascending index, with its
  // squared distance to i
  struct Near {
    std::size_t index;
    double distance_squared;
  };
  void within(std::size_t i, std::vector<Near>& out) const;

 private:
  std::int64_t cell_of(double x, double y, std::int64_t& cx, std::int64_t& cy) const;
  void collect(std::size_t i) const;  // found_: (squared distance, index) of those within the radius

  std::vector<physics::Vec2> positions_;
  double radius_ = 0.0, cell_ = 1.0, min_x_ = 0.0, min_y_ = 0.0;
  std::int64_t cols_ = 1, rows_ = 1;
  std::vector<std::uint32_t> first_;  // robots of cell c: order_[first_[c] .. first_[c + 1])
  std::vector<std::uint32_t> order_;
  std::vector<physics::Vec2> placed_;  // positions_ in order_'s order: a cell's robots read in a row
  std::vector<std::uint32_t> fill_;  // the counting sort's cursors, kept so a rebuild allocates nothing
  mutable std::vector<std::pair<double, std::size_t>> found_;
};

}  // namespace vipro::navigation
