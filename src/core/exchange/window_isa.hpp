#pragma once
// Internal: the windowed exchange's loop per instruction set (window_avx2.cpp, window_avx512.cpp,
// each compiled with its own -m flags; call only where isa_supported (../isa.hpp) says so).

#include <cstdint>

#include "window_step.hpp"

namespace vipro::core::detail {

#if VIPRO_X86_ISAS
std::int64_t window_exchange_avx2(const WindowStep& p, const WindowLinks& l, const WindowKeys& keys);
std::int64_t window_exchange_avx512(const WindowStep& p, const WindowLinks& l, const WindowKeys& keys);
std::int64_t window_jitter_avx2(std::uint64_t bits, std::int32_t span);
std::int64_t window_jitter_avx512(std::uint64_t bits, std::int32_t span);
#endif

}  // namespace vipro::core::detail
