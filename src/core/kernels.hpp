#pragma once
// Internal: the update kernels behind the protocol seam (protocol.cpp). The ring kernel is exposed
// at a chosen vector width for the tests that check every width (the dispatcher picks one per
// machine, so the others would otherwise go untested here).

#include <cstdint>

#include "vipro/core/protocol.hpp"

namespace vipro::core::detail {

// x(k+1) of a ring of n agents from x(k) (cur) and x(k - d) (del); out may alias del (and cur,
// when d = 0): the kernel reads every value before its slot is overwritten
using RingKernel = RowRange (*)(const double* cur, const double* del, double* out, std::int64_t n, double a);

// widths compiled in and supported by this processor: 2 always, 4 with AVX2, 8 with AVX-512F
bool ring_width_supported(int width);
int ring_best_width();  // the widest supported, found once
RingKernel ring_kernel(int width, UpdateRule rule);

}  // namespace vipro::core::detail
