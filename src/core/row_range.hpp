#pragma once
// Internal: the range of a freshly written row, gathered in the same pass that writes it (the row
// is then still in registers). Lanes keep the loops vectorisable without -ffast-math: min and max
// are exact in any order, and `bad` turns NaN once any value is inf or NaN (v - v is 0 only for
// finite v).

#include <limits>

#include "vipro/core/protocol.hpp"

namespace vipro::core::detail {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double bad = 0.0;
  void add(double v) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    bad += v - v;
  }
  RowRange row_range() const { return {lo, hi, bad == 0.0}; }
};

inline constexpr int lanes = 8;

struct LaneRange {
  double lo[lanes], hi[lanes], bad[lanes];
  LaneRange() {
    for (int j = 0; j < lanes; ++j) {
      lo[j] = std::numeric_limits<double>::infinity();
      hi[j] = -std::numeric_limits<double>::infinity();
      bad[j] = 0.0;
    }
  }
  void add(int j, double v) {
    lo[j] = v < lo[j] ? v : lo[j];
    hi[j] = v > hi[j] ? v : hi[j];
    bad[j] += v - v;
  }
  Range fold() const {
    Range r;
    for (int j = 0; j < lanes; ++j) {
      r.lo = lo[j] < r.lo ? lo[j] : r.lo;
      r.hi = hi[j] > r.hi ? hi[j] : r.hi;
      r.bad += bad[j];
    }
    return r;
  }
};

}  // namespace vipro::core::detail
