#include <cmath>
#include <numbers>

#include "vipro/core/counter_rng.hpp"

#include "counter.hpp"

namespace vipro::core {

std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t link, std::uint64_t step, Stream stream) {
  return detail::mix_bits(detail::step_key(seed, step, static_cast<std::uint64_t>(stream)), link);
}

double counter_uniform(std::uint64_t seed, std::uint64_t link, std::uint64_t step, Stream stream) {
  return detail::jitter_uniform(counter_bits(seed, link, step, stream));  // 53 bits in [0, 1)
}

}  // namespace vipro::core

namespace vipro::core {

double counter_normal(std::uint64_t seed, std::uint64_t index, std::uint64_t step, Stream stream) {
  const double u1 = counter_uniform(seed, 2 * index, step, stream);
  const double u2 = counter_uniform(seed, 2 * index + 1, step, stream);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);  // 1 − u1 in (0, 1]
}

}  // namespace vipro::core
