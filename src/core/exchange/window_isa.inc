// Internal: the body of one instruction set's translation unit of the windowed exchange
// (window_avx2.cpp, window_avx512.cpp), which define VIPRO_LANES_HEADER, VIPRO_LANES,
// VIPRO_EXCHANGE and VIPRO_JITTER and are compiled with that set's -m flags (src/CMakeLists.txt).
// It includes only plain structs, constants and intrinsics, and everything it defines but the two
// entry points has internal linkage, so no code built for that set can be shared with a caller on
// a processor without it.
// GCC 12's AVX-512 headers trip its own -W(maybe-)uninitialized (a false positive: GCC bug 105593)
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <cstddef>
#include <cstdint>

#include "../draw_constants.hpp"
#include "window_isa.hpp"
#include "window_step.hpp"

// the lane types are always inlined; GCC's note that passing wide vectors by value changed ABI
// does not apply to them
#pragma GCC diagnostic ignored "-Wpsabi"

namespace vipro::core::detail {

namespace {
#include "window_lanes_scalar.hpp"
#include VIPRO_LANES_HEADER
#include "window_loop.hpp"
}  // namespace

std::int64_t VIPRO_EXCHANGE(const WindowStep& p, const WindowLinks& l, const WindowKeys& keys) {
  return window_links<VIPRO_LANES>(p, l, keys);
}

std::int64_t VIPRO_JITTER(std::uint64_t bits, std::int32_t span) {
  using L = VIPRO_LANES;
  const L::F u = L::mulf(L::u53_to_f(L::shr<11>(L::set(bits))), L::setf(0x1.0p-53));  // as WindowLoop::uniform
  return static_cast<std::int64_t>(L::lane0(L::trunc_small(L::mulf(u, L::setf(static_cast<double>(span))))));
}

}  // namespace vipro::core::detail
