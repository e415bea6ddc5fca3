#pragma once
// Internal: the update kernels behind the protocol seam (protocol.cpp). The ring kernel is exposed
// at a chosen instruction set for the tests that check every set (the dispatcher picks one per
// machine, best_isa() of isa.hpp, so the others would otherwise go untested here).

#include <cstdint>

#include "isa.hpp"
#include "vipro/core/protocol.hpp"

namespace vipro::core::detail {

// x(k+1) of a ring of n agents from x(k) (cur) and x(k - d) (del); out may alias del (and cur,
// when d = 0): the kernel reads every value before its slot is overwritten
using RingKernel = RowRange (*)(const double* cur, const double* del, double* out, std::int64_t n, double a);

// 2 doubles a vector portably, 4 with AVX2, 8 with AVX-512; run only where isa_supported(isa)
RingKernel ring_kernel(Isa isa, UpdateRule rule);

}  // namespace vipro::core::detail
