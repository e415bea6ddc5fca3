#pragma once
// Internal: the search for the predicted settling step (docs/analysis.md, "Predicted settling
// step"), shared by the dense lifted path (settling.cpp) and the modes (settling_modes.cpp).
// bound(k) must fall monotonically and bound δ̂(k) from above; delta(k, floor) is δ̂(k) with the
// modes below `floor` at step k left out.

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "vipro/core/stop.hpp"

namespace vipro::analysis::detail {

// one number in a note, printf-formatted
inline std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// modes below this fraction of τ at a step are left out of the sum there
inline constexpr double negligible_mode = 1e-9;

// the step after the last k with δ̂(k) > τ; none (and `note` says why) beyond 2^40 steps, or when
// the walk back from the bound's crossing takes more than `max_walk` evaluations of δ̂
template <class Bound, class Delta>
std::optional<std::int64_t> settling_step(const Bound& bound, const Delta& delta, double threshold,
                                          std::int64_t max_walk, std::string& note) {
  // the first k at which no sum of the modes can exceed τ any more (the bound only falls) ...
  std::int64_t hi = 1;
  while (bound(hi) > threshold) {
    if (hi > (std::int64_t{1} << 40)) {
      note = "beyond 10^12 steps";
      return std::nullopt;
    }
    hi *= 2;
  }
  std::int64_t lo = 0;
  if (bound(0) <= threshold) hi = 0;
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    (bound(mid) > threshold ? lo : hi) = mid;
  }
  // ... then back from there to the last k whose predicted δ is above τ
  const double floor = negligible_mode * threshold;
  std::int64_t k = hi - 1, walked = 0;
  while (k >= 0 && delta(k, floor) <= threshold) {
    --k;
    if (++walked % 256 == 0) stop::throw_if_requested();
    if (walked > max_walk) {
      note = "not predicted: δ̂ stays below τ for more than " + std::to_string(max_walk) +
             " steps back from where its bound reaches τ (step " + std::to_string(hi) + ")";
      return std::nullopt;
    }
  }
  return k + 1;
}

// `out` with the step settling_step found (none: `out` as it is, its note saying why), and the
// note of agents that agree while their common value grows
template <class Prediction>
Prediction with_settling_step(Prediction out, std::optional<std::int64_t> step) {
  if (!step) return out;
  out.step = *step;
  if (out.common_growth > 1.0)
    out.note = "the agents agree, but their common value grows by " + fmt("%.6g", out.common_growth) +
               " per step: the states diverge together";
  return out;
}

}  // namespace vipro::analysis::detail
