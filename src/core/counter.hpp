#pragma once
// Internal: the counter-based draws behind counter_bits (counter_rng.hpp), inline for the exchange
// loops. A draw is SplitMix64's finaliser over a word per (seed, step, stream) and the link, so a
// loop over links computes the step word once.

#include <cstdint>

#include "draw_constants.hpp"
#include "vipro/core/counter_rng.hpp"

namespace vipro::core::detail {

inline constexpr std::uint64_t stream_message = static_cast<std::uint64_t>(Stream::message);
inline constexpr std::uint64_t stream_state = static_cast<std::uint64_t>(Stream::chain);

// the (seed, step, stream) part of a draw: one word per step, shared by all links
inline std::uint64_t step_key(std::uint64_t seed, std::uint64_t step, std::uint64_t stream) {
  return seed ^ (step * step_multiplier) ^ (stream * stream_multiplier);
}

// 64 independent bits per (key, link)
inline std::uint64_t mix_bits(std::uint64_t key, std::uint64_t link) {
  std::uint64_t z = key ^ (link * golden);
  z += golden;
  z = (z ^ (z >> 30)) * mix1;
  z = (z ^ (z >> 27)) * mix2;
  return z ^ (z >> 31);
}

// a message's draw: loss from its low 26 bits, jitter from its high 53. They share bits 11-25,
// which move the jitter's uniform by less than 2^-38: independent to that precision.
// (converted through int64: exact either way, one instruction without AVX-512)
inline double jitter_uniform(std::uint64_t bits) {
  return static_cast<double>(static_cast<std::int64_t>(bits >> 11)) * 0x1.0p-53;
}
inline double loss_uniform(std::uint64_t bits) {
  return static_cast<double>(static_cast<std::int64_t>(bits & loss_bits)) * 0x1.0p-26;
}
// the loss test on a threshold of P(loss) * 2^26 (exact: u * 2^-26 < p  <=>  u < p * 2^26)
inline double loss_threshold(double p) { return p * 0x1.0p26; }

}  // namespace vipro::core::detail
