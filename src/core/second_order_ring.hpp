#pragma once
// Internal: the second-order law's ring kernel, at a chosen vector width (the tests check every
// width this processor supports; kernels.hpp's ring_width_supported says which).

#include <cstdint>

#include "row_range.hpp"

namespace vipro::core::detail {

// one coordinate of the ring of n >= 3 agents: x(k), v(k), x(k - d), v(k - d) in; x(k+1), v(k+1)
// out, which may be the rows of x(k - d), v(k - d) (and of x(k), v(k) when d = 0)
struct SecondOrderRing {
  const double *x, *v, *xd, *vd;
  double *x_next, *v_next;
  std::int64_t n;
  double ta, dt, damping;  // ta = T a(k)
};

using SecondOrderRingKernel = RowRange (*)(const SecondOrderRing& ring);
SecondOrderRingKernel second_order_ring_kernel(int width);

}  // namespace vipro::core::detail
