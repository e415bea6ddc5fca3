#pragma once
// Internal: the ring kernel at a chosen vector width, for the tests that check every width (the
// dispatcher picks one per machine, so the others would otherwise go untested here).

#include <cstdint>

#include "vipro/core/consensus.hpp"

namespace vipro::core::detail {

struct RowRange {
  double lo, hi;
  bool finite;
};

// widths compiled in and supported by this processor: 2 always, 4 with AVX2, 8 with AVX-512F
bool ring_width_supported(int width);
// one ring update of n agents at the given width; out may alias del (and cur, when d = 0)
RowRange ring_update(int width, UpdateRule rule, const double* cur, const double* del, double* out,
                     std::int64_t n, double a);

}  // namespace vipro::core::detail
