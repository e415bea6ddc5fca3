#pragma once
// Internal: the second-order law's ring kernel, at a chosen instruction set (the tests check every
// set this processor supports; isa.hpp's isa_supported says which).

#include <cstdint>

#include "isa.hpp"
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
SecondOrderRingKernel second_order_ring_kernel(Isa isa);

}  // namespace vipro::core::detail
