#pragma once
// The consensus gain a(k) (DESIGN.md §1).
//
//   constant:  a(k) = value
//   adaptive:  a(k) = min + (max - min) E(k),  E(k) = min(1, δ(k) / δ(0))
//
// δ(k) is the disagreement max_i x_i(k) - min_i x_i(k) (the largest per-coordinate spread for a
// 2-D state). When δ(0) = 0 the agents agree from the start and E(k) = 0.

#include <stdexcept>
#include <string_view>

namespace vipro::core {

enum class GainMode { constant, adaptive };

struct GainDef {
  GainMode mode = GainMode::adaptive;
  double value = 0.12;  // constant gain a; > 0 (paper: 0.12)
  double min = 0.02;    // adaptive a_min; > 0 (paper: 0.02)
  double max = 0.12;    // adaptive a_max; >= min (paper: 0.12)

  // throws std::invalid_argument naming the offending field
  void validate() const;

  // a(k) for the disagreement δ(k) and the initial disagreement δ(0)
  double at(double disagreement, double initial_disagreement) const {
    if (mode == GainMode::constant) return value;
    double e = initial_disagreement > 0.0 ? disagreement / initial_disagreement : 0.0;
    if (!(e < 1.0)) e = 1.0;  // also catches NaN: the largest gain, and the run stops anyway
    return min + (max - min) * e;
  }

  // the largest gain this definition can produce
  double largest() const { return mode == GainMode::constant ? value : max; }
};

std::string_view to_string(GainMode m);

}  // namespace vipro::core
