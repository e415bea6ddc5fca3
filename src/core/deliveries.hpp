#pragma once
// Internal: how a kernel reads what an agent holds (the row x(k - d), or one value per link) and
// its gain (one for all, or one per agent). The laws' kernels are templates over both, so each
// combination compiles to its own loop and a step never branches on them.

#include <cstdint>
#include <type_traits>

#include "vipro/core/protocol.hpp"

namespace vipro::core::detail {

// What agent i holds of its neighbours: under a uniform delay, the row x(k - d); and the row its
// own term is read from when the law reads one (Delivered::own).
struct UniformDelivery {
  const double* delayed;  // x_c(k - d)   (N)
  const double* own_row;  // x_c(k - d), or x̂_c(k) (own_term = "broadcast", neighbor law)   (N)
  static constexpr bool masked = false;
  double neighbour(std::int64_t /*edge*/, std::int32_t j) const { return delayed[j]; }
  double own(std::int64_t /*edge*/, std::int32_t i) const { return own_row[i]; }
  bool link_up(std::int64_t) const { return true; }
};

// What agent i holds when links differ: the values the network delivered, per link.
template <bool Masked>
struct LinkDelivery {
  const double* held;  // per link, this coordinate   (E)
  const double* own_then;  // the receiver's value at the held message's send step   (E)
  const std::uint8_t* up;  // switching topologies: which links exist now
  static constexpr bool masked = Masked;
  double neighbour(std::int64_t edge, std::int32_t /*j*/) const { return held[edge]; }
  double own(std::int64_t edge, std::int32_t /*i*/) const { return own_then[edge]; }
  bool link_up(std::int64_t edge) const { return up[edge] != 0; }
};

// a uniform delivery of what `in` delivers: the own row is the delayed one unless the model gave another
inline UniformDelivery uniform_delivery(const Delivered& in) { return {in.delayed, in.own ? in.own : in.delayed}; }

// the gain of agent i's update: one for all, or one each (local and age gains)
struct ScalarGain {
  double a;
  double operator()(std::int32_t) const { return a; }
};
struct AgentGain {
  const double* a;  // (N)
  double operator()(std::int32_t i) const { return a[i]; }
};

// the gain a kernel reads from what it was delivered
template <class Gain>
Gain gain_of(const Delivered& in) {
  if constexpr (std::is_same_v<Gain, AgentGain>) return AgentGain{in.gains};
  else return ScalarGain{in.gain};
}

}  // namespace vipro::core::detail
