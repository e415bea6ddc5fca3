#pragma once
// [protocol]: what a run's update law does beyond the paper's (docs/model.md, "Protocols"):
//
//   the law: first order (the paper's, x(k+1) = x(k) + a(k) u(k)), or second order (a double
//     integrator per coordinate: x(k+1) = x(k) + T v(k), v(k+1) = v(k) + T a(k) u(k), with u the
//     neighbours' position and, weighted by the damping γ, velocity differences);
//   saturation (max_step > 0): each agent's change per step, x_i(k+1) - x_i(k) (second order: the
//     velocity's, v_i(k+1) - v_i(k)), clamped to ±max_step per coordinate (the robots' speed limit
//     in the protocol's terms). An agent whose change is within the limit keeps the law's bits;
//   leader-following (leader = i): agent i's state is the reference r(k) at every step, k = 0
//     included, and it never updates from its neighbours; the others run the law. Second order:
//     its velocity is the reference's forward difference (r(k+1) - r(k)) / T.
//
//   event-triggered sending (trigger = event): agent i broadcasts x_i(k) at k = 0 and whenever
//     max_c |x_ic(k) - x̂_ic| > threshold(k), x̂_i its last broadcast; between broadcasts it sends
//     nothing, and a neighbour uses x̂_j as of step k - d. The own term (own_term): "state", the
//     default, is the neighbor law's x_i(k), its true state, so on an undirected graph the mean
//     drifts by what the neighbours have not heard (docs/model.md); "broadcast" is x̂_i(k), what
//     the neighbours last heard, so the updates sum to zero at d = 0. Under the uniform delay the
//     full law's own term is x̂_i(k - d) either way (its updates sum to zero for every d); on a
//     per-link network it is x_i at the held message's send step, and "broadcast" is refused.
//
// Saturation and the leader act on the row the law has just written, so every law, graph, gain and
// network keeps them; the trigger changes what the neighbours hear (under the uniform delay a
// history of x̂; on a per-link network, messages only from the agents that broadcast).

#include <cstdint>
#include <string_view>
#include <vector>

namespace vipro::core {

enum class ReferenceKind { constant, ramp, sine, waypoints };

// the leader's reference r(k), one value per state coordinate (D)
struct Reference {
  ReferenceKind kind = ReferenceKind::constant;
  std::vector<double> value;                 // constant                                   (D)
  std::vector<double> start, slope;          // ramp: start + slope · k                    (D)
  std::vector<double> offset, amplitude;     // sine: offset + amplitude · sin(2π k / period) (D)
  double period = 100.0;                     // sine, steps
  struct Waypoint {
    std::int64_t step = 0;
    std::vector<double> value;               // (D)
  };
  std::vector<Waypoint> waypoints;           // piecewise constant from each step on; the first at 0

  double at(std::int64_t k, std::int32_t c) const;
  // a message for a definition that does not fit D coordinates, empty when it does
  std::string_view problem(std::int32_t dimensions) const;
};

// when an agent sends: every step (periodic, the paper's), or when its state has moved from what
// it last broadcast by more than threshold(k) = c0 + c1 exp(-α k) (event)
enum class Trigger { periodic, event };

enum class Law { first_order, second_order };

// event-triggered sending: the own term of the neighbor law, x_i(k) (state) or x̂_i(k) (broadcast)
enum class OwnTerm { state, broadcast };

struct ProtocolDef {
  Law law = Law::first_order;
  double dt = 1.0;       // second order: T, the integration step (per protocol step)
  double damping = 1.0;  // second order: γ, the weight of the velocity differences
  double max_step = 0.0;  // > 0: saturation
  std::int32_t leader = -1;  // >= 0: that agent follows `reference`
  Reference reference;
  Trigger trigger = Trigger::periodic;
  double threshold = 0.0;              // c0 >= 0
  double threshold_decay_start = 0.0;  // c1 >= 0
  double threshold_decay_rate = 0.0;   // α >= 0, per step
  OwnTerm own_term = OwnTerm::state;

  // state rows per coordinate: x only (1), or x and v (2)
  std::int32_t order() const { return law == Law::second_order ? 2 : 1; }
  // the leader's velocity at step k (second order)
  double reference_velocity(std::int64_t k, std::int32_t c) const {
    return (reference.at(k + 1, c) - reference.at(k, c)) / dt;
  }

  bool event_triggered() const { return trigger == Trigger::event; }
  bool own_broadcast() const { return event_triggered() && own_term == OwnTerm::broadcast; }
  double event_threshold(std::int64_t k) const;

  bool saturated() const { return max_step > 0.0; }
  bool led() const { return leader >= 0; }
  bool active() const { return saturated() || led(); }
};

}  // namespace vipro::core
