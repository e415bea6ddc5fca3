#pragma once
// Internal: the search for the predicted settling step (docs/analysis.md, "Predicted settling
// step"), shared by the dense lifted path (settling.cpp) and the modes (settling_modes.cpp).
// bound(k) must fall monotonically and bound δ̂(k) from above; delta(k, floor) is δ̂(k) with the
// modes below `floor` at step k left out.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "vipro/core/factor_text.hpp"
#include "vipro/core/stop.hpp"

#include "settling_envelope.hpp"

namespace vipro::analysis::detail {

// one number in a note, printf-formatted
inline std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// modes below this fraction of τ at a step are left out of the sum there
inline constexpr double negligible_mode = 1e-9;

// the first k >= 0 at which falls(k) holds, falls monotone (false, then true for good); none when
// it does not hold at the largest int64
template <class Falls>
std::optional<std::int64_t> first_step(const Falls& falls) {
  if (falls(0)) return 0;
  constexpr std::int64_t last = std::numeric_limits<std::int64_t>::max();
  std::int64_t lo = 0, hi = 1;  // falls(lo) is false
  while (!falls(hi)) {
    if (hi == last) return std::nullopt;
    lo = hi, hi = hi > last / 2 ? last : 2 * hi;
  }
  while (hi - lo > 1) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    (falls(mid) ? hi : lo) = mid;
  }
  return hi;
}

// The step after the last k with δ̂(k) > τ. δ̂(k) <= envelope(k) = (amplitude ρ^k + rest(k))
// (1 + 10⁻¹²) + 10⁻¹³ bound(k), which falls monotonically (the margins: δ̂'s round-off, a few ulps of
// each term it sums, and of ρ^k's exponent): from the first k where the envelope is at most τ (the
// closed form's step, found by bisection), the search walks back to the last k whose δ̂ is above τ,
// checking each step (an oscillating slowest root crosses τ again within about a period; the margins
// add ~10⁻¹² / (1 − ρ) steps). rest(k): the bound of the terms other than the slowest root's. Any
// ρ < 1 gets a step that fits an int64; none (and `note` says why) beyond, or when the walk takes
// more than `max_walk` evaluations of δ̂.
template <class Bound, class Rest, class Delta>
std::optional<std::int64_t> settling_step(const Bound& bound, const Envelope& slowest, const Rest& rest,
                                          const Delta& delta, double threshold, std::int64_t max_walk,
                                          std::string& note) {
  const auto envelope = [&](std::int64_t k) {
    const double kd = static_cast<double>(k);
    // a term of the slowest root's that δ̂ leaves out at k (below the floor) changes it by at most its bound
    double left_out = 0.0;
    for (const double b : slowest.bounds)
      if (const double size = b * std::pow(slowest.rho, kd); size < negligible_mode * threshold) left_out += size;
    return (slowest.amplitude * std::pow(slowest.rho, kd) + rest(k)) * (1.0 + 1e-12) + 1e-13 * bound(k) + left_out;
  };
  // the closed form, amplitude ρ^k = τ, in logarithms: ρ^k itself underflows long before an int64 ends
  const double closed = (std::log(slowest.amplitude) - std::log(threshold)) / -std::log(slowest.rho);
  // (a NaN, 0/0 of a root at 0 whose part has no spread, goes to the search)
  const auto below = !(closed >= 0x1p63) ? first_step([&](std::int64_t k) { return envelope(k) <= threshold; })
                                         : std::nullopt;
  if (!below) {
    note = "not predicted: δ̂ falls below τ after about " + fmt("%.3g", closed) + " steps (ρ = " +
           core::factor_text(slowest.rho) + "), beyond an int64's 9.2e18";
    return std::nullopt;
  }
  const std::int64_t hi = *below;
  // ... then back from there to the last k whose predicted δ is above τ
  const double floor = negligible_mode * threshold;
  std::int64_t k = hi - 1, walked = 0;
  while (k >= 0 && delta(k, floor) <= threshold) {
    --k;
    if (++walked % 256 == 0) stop::throw_if_requested();
    if (walked > max_walk) {
      note = "not predicted: δ̂ stays below τ for more than " + std::to_string(max_walk) +
             " steps back from where its envelope reaches τ (step " + std::to_string(hi) + ")";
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
    out.note = "the agents agree, but their common value grows by " + core::factor_text(out.common_growth) +
               " per step: the states diverge together";
  return out;
}

}  // namespace vipro::analysis::detail
