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
