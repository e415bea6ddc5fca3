#pragma once
// The consensus gain a(k) (docs/model.md, "The gain").
//
//   constant:  a(k) = value
//   adaptive:  a(k) = min + (max - min) E(k),  E(k) = min(1, δ(k) / δ(0))
//
// δ(k) is the disagreement max_i x_i(k) - min_i x_i(k) (the largest per-coordinate spread for a
// 2-D state). When δ(0) = 0 the agents agree from the start and E(k) = 0.
//
// Gains an agent can compute from what it holds (no global max and min), one per agent:
//   local:  a_i(k) = min + (max - min) E_i(k),  E_i(k) = min(1, s_i(k) / s_i(0)),
//           s_i(k) = the spread of {x_i(k)} and the neighbour values agent i holds at step k
//           (largest over coordinates); E_i = 1 if s_i(0) = 0 < s_i(k), 0 if both are 0.
//   age:    a_i(k) = min + (max - min) / (1 + age_i(k) / age_scale),
//           age_i(k) = the mean age, in steps, of the neighbour values agent i holds.
// Both stay in [min, max], so the neighbor rule stays convex while max · (largest degree) <= 1.

#include <stdexcept>
#include <string_view>

namespace vipro::core {

enum class GainMode { constant, adaptive, local, age };

struct GainDef {
  GainMode mode = GainMode::adaptive;
  double value = 0.12;  // constant gain a; > 0 (paper: 0.12)
  double min = 0.02;    // adaptive a_min; > 0 (paper: 0.02)
  double max = 0.12;    // adaptive a_max; >= min (paper: 0.12)
  double age_scale = 10.0;  // age mode: steps of age that halve the gain's range; > 0

  // throws std::invalid_argument naming the offending field
  void validate() const;

  // a(k) for the disagreement δ(k) and the initial disagreement δ(0)
  double at(double disagreement, double initial_disagreement) const {
    if (mode == GainMode::constant) return value;
    if (per_agent()) return max;  // not used for the update; per-agent gains are computed by step()
    double e = initial_disagreement > 0.0 ? disagreement / initial_disagreement : 0.0;
    if (!(e < 1.0)) e = 1.0;  // also catches NaN: the largest gain, and the run stops anyway
    return min + (max - min) * e;
  }

  // the largest gain this definition can produce
  double largest() const { return mode == GainMode::constant ? value : max; }
  // one gain per agent, from what it holds (local, age)
  bool per_agent() const { return mode == GainMode::local || mode == GainMode::age; }
};

std::string_view to_string(GainMode m);

}  // namespace vipro::core
