// The disk's strips (strips.hpp).
#include "vipro/distributed/strips.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "vipro/distributed/partition.hpp"

namespace vipro::distributed {

std::vector<std::vector<std::int32_t>> cut_into_strips(std::span<const double> x, std::span<const double> y, int ranks) {
  if (x.size() != y.size() || ranks < 1) throw std::invalid_argument("cut_into_strips: x and y differ in size, or no ranks");
  const auto n = static_cast<std::int32_t>(x.size());
  const auto [lo_x, hi_x] = std::minmax_element(x.begin(), x.end());
  const auto [lo_y, hi_y] = std::minmax_element(y.begin(), y.end());
  const bool across_x = n == 0 || *hi_x - *lo_x >= *hi_y - *lo_y;
  const std::span<const double> along = across_x ? x : y, other = across_x ? y : x;
  std::vector<std::int32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (along[ua] != along[ub]) return along[ua] < along[ub];
    if (other[ua] != other[ub]) return other[ua] < other[ub];
    return a < b;
  });
  std::vector<std::vector<std::int32_t>> strips(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    const Block b = block_of(n, r, ranks);
    auto& s = strips[static_cast<std::size_t>(r)];
    s.assign(order.begin() + b.begin, order.begin() + b.end);
    std::sort(s.begin(), s.end());
  }
  return strips;
}

namespace {

// range with a margin far above the rounding of the radio's distance test and of the boxes
double margin_reach(double range) { return range * (1.0 + 1e-6) + 1e-9; }

}  // namespace

bool Box::within(double px, double py, double range) const {
  const double dx = std::max({lo_x - px, 0.0, px - hi_x}), dy = std::max({lo_y - py, 0.0, py - hi_y});
  const double reach = margin_reach(range);
  return dx * dx + dy * dy <= reach * reach;
}

bool Box::near(const Box& o, double range) const {
  const double dx = std::max({lo_x - o.hi_x, 0.0, o.lo_x - hi_x}), dy = std::max({lo_y - o.hi_y, 0.0, o.lo_y - hi_y});
  const double reach = margin_reach(range);
  return dx * dx + dy * dy <= reach * reach;
}

}  // namespace vipro::distributed
