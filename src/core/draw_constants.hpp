#pragma once
// Internal: the constants of vipro's counter-based draws (counter.hpp), alone, for the
// per-instruction-set translation units that must not include inline functions.

#include <cstdint>

namespace vipro::core::detail {

inline constexpr std::uint64_t golden = 0x9E3779B97F4A7C15ull;  // SplitMix64's increment
inline constexpr std::uint64_t mix1 = 0xBF58476D1CE4E5B9ull, mix2 = 0x94D049BB133111EBull;
inline constexpr std::uint64_t step_multiplier = 0xC2B2AE3D27D4EB4Full;
inline constexpr std::uint64_t stream_multiplier = 0x165667B19E3779F9ull;
// a message's draw: loss from its low 26 bits, jitter from its high 53
inline constexpr std::uint64_t loss_bits = (std::uint64_t{1} << 26) - 1;

}  // namespace vipro::core::detail
