#pragma once
// The benchmarks' ring: N agents, the adaptive gain, x(0) uniform in [-5, 5] from seed 302, so that
// vipro_bench's steps and vipro_bench_split's blocks step the same model.
#include <cstdint>

#include "vipro/core/consensus.hpp"
#include "vipro/core/rng.hpp"

namespace vipro::bench {

inline core::ConsensusDef ring_def(std::int32_t n, std::int32_t delay) {
  core::ConsensusDef def;
  def.graph = core::Graph::ring(n);
  def.delay = delay;
  def.gain.mode = core::GainMode::adaptive;
  def.initial.resize(static_cast<std::size_t>(n));
  core::NumpyRandom(302).uniform(-5.0, 5.0, def.initial);
  return def;
}

}  // namespace vipro::bench
