#include "agent_gains.hpp"

#include <algorithm>

namespace vipro::core::detail {

AgentGains::AgentGains(std::int32_t agents)
    : gains_(static_cast<std::size_t>(agents), 0.0), initial_spread_(static_cast<std::size_t>(agents), 0.0),
      seen_spread_(static_cast<std::size_t>(agents), 0.0) {}

double AgentGains::update(const GainDef& gd, const Graph& g, const History& h, std::int32_t positions,
                          std::int64_t k, std::int32_t delay, const LinkState* links) {
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const std::uint8_t* up = links ? links->up : nullptr;
  const std::size_t e_count = links ? links->links() : 0;
  const double* cur = h.row(k);
  // x(k - d) under the uniform delay; a per-link network's values are what each link holds (its
  // history is only as deep as its links' delays, so row k - d may not be kept)
  const double* del = links ? nullptr : h.row(k - delay);
  const std::int64_t stride = h.stride();
  const std::int32_t agents = g.agents();
  double sum = 0.0;
  for (std::int32_t i = 0; i < agents; ++i) {
    // what agent i sees: its own state and the neighbour values it holds, and their age
    double spread = 0.0, age = 0.0;
    for (std::int32_t c = 0; c < positions; ++c) {
      double lo = cur[c * stride + i], hi = lo;
      for (std::int64_t e = off[i]; e < off[i + 1]; ++e) {
        if (up && !up[e]) continue;
        const double v = links ? links->held[static_cast<std::size_t>(c) * e_count + static_cast<std::size_t>(e)]
                               : del[c * stride + nb[e]];
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
      }
      spread = std::max(spread, hi - lo);
    }
    std::int64_t deg = 0;
    for (std::int64_t e = off[i]; e < off[i + 1]; ++e) deg += (up && !up[e]) ? 0 : 1;
    if (deg > 0) {
      if (links) {
        for (std::int64_t e = off[i]; e < off[i + 1]; ++e)
          if (!up || up[e]) age += static_cast<double>(k - links->held_sent[static_cast<std::size_t>(e)]);
        age /= static_cast<double>(deg);
      } else {
        age = static_cast<double>(std::min<std::int64_t>(k, delay));  // x(k - d), or x(0) while k < d
      }
    }
    seen_spread_[static_cast<std::size_t>(i)] = spread;
    double a;
    if (gd.mode == GainMode::local) {
      const double s0 = initial_spread_[static_cast<std::size_t>(i)];
      const double e_i = s0 > 0.0 ? std::min(1.0, spread / s0) : (spread > 0.0 ? 1.0 : 0.0);
      a = gd.min + (gd.max - gd.min) * e_i;
    } else {
      a = gd.min + (gd.max - gd.min) / (1.0 + age / gd.age_scale);
    }
    gains_[static_cast<std::size_t>(i)] = a;
    sum += a;
  }
  return sum / agents;
}

}  // namespace vipro::core::detail
