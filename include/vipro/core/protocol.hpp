#pragma once
// The protocol seam: the update law, from what an agent has at step k (its own state, the values
// delivered to it, its gain) to its next state. The paper's two laws are its implementations
// (docs/model.md, "The update laws"):
//
//   neighbor (the paper's):  x_i(k+1) = x_i(k) + a(k) Σ_j a_ij (x_j(k-d) - x_i(k))
//   full (classic variant):  x_i(k+1) = x_i(k) + a(k) Σ_j a_ij (x_j(k-d) - x_i(k-d))
//
// and the second-order law (second_order.cpp), a double integrator per coordinate:
//
//   u_i(k) = Σ_j a_ij [(x_j(k-d) - x_i(k)) + γ (v_j(k-d) - v_i(k))]   (full: x_i(k-d), v_i(k-d))
//   x_i(k+1) = x_i(k) + T v_i(k),   v_i(k+1) = v_i(k) + (T a(k)) u_i(k)
//
// A protocol is chosen once, when the model is built (make_protocol); it picks its kernel then too
// (the ring's vector kernel, the held-value ring kernel or the CSR kernel, with one gain or one per
// agent), so a step never branches on the law. docs/design.md says how to add one.

#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>

#include "vipro/core/graph.hpp"

namespace vipro::core {

enum class UpdateRule { neighbor, full };
std::string_view to_string(UpdateRule r);

// the range of a row just written, for δ: lo and hi over the agents; finite false once a value is
// inf or NaN
struct RowRange {
  double lo, hi;
  bool finite;
};

// What one coordinate's update reads. Under the uniform delay the neighbours' values are the row
// x(k - d); under a per-link network each link holds its own (link_network.hpp).
struct Delivered {
  const double* current = nullptr;   // x(k)                                                     (N)
  const double* delayed = nullptr;   // uniform delay: x(k - d); null under a per-link network   (N)
  // uniform delay: the row the own term is read from, when the law reads one: x(k - d) (x̂(k - d)
  // with event-triggered sending) for the full law, x̂(k) for the neighbor law with
  // [protocol] own_term = "broadcast". Null: `delayed`                                         (N)
  const double* own = nullptr;
  const double* held = nullptr;      // per-link network: the value link e holds                  (E)
  const double* held_own = nullptr;  // per-link network: the receiver's own value at that send   (E)
  const std::uint8_t* up = nullptr;  // switching topologies: 1 for the links that exist now; null: all (E)
  double gain = 0.0;                 // a(k), when gains is null
  const double* gains = nullptr;     // a_i(k), one per agent (local and age gains)              (N)
  // second-order laws: what is delivered of the velocity coordinate that goes with this position
  // coordinate (current, delayed, held, held_own as above; up, gain and gains unused), and where
  // v(k+1) goes. Null for first-order laws.
  const Delivered* velocity = nullptr;
  double* next_velocity = nullptr;                                                            // (N)
};

// How the model feeds a protocol, known when it is built.
struct ProtocolInputs {
  bool per_link = false;     // a per-link network delivers the values (held), not the row x(k - d)
  bool per_agent_gain = false;
  bool switching = false;    // links go up and down ([[network.schedule]])
  // the neighbor law's own term is the agent's last broadcast x̂_i(k) (Delivered::own), not x_i(k):
  // event-triggered sending with [protocol] own_term = "broadcast", under the uniform delay
  bool own_broadcast = false;
};

class Protocol {
 public:
  virtual ~Protocol() = default;
  virtual UpdateRule rule() const = 0;
  // 1: the state is x; 2: x and v, and advance() writes v(k+1) to Delivered::next_velocity too
  virtual std::int32_t order() const { return 1; }
  // whether x(k+1) may be written over the row x(k - d) it reads (then the history needs no spare row)
  virtual bool writes_in_place() const = 0;
  // x(k+1) of one coordinate into `next` (N); returns its range. graph: the model's, the one the
  // protocol was made for. Not virtual: the implementation chose its kernel when it was made, so a
  // step costs one indirect call per coordinate (BM_Step/6 measured the difference: ~2 ns a step).
  RowRange advance(const Graph& graph, const Delivered& in, double* next) const { return kernel_(*this, graph, in, next); }

 protected:
  using Kernel = RowRange (*)(const Protocol& self, const Graph& graph, const Delivered& in, double* next);
  explicit Protocol(Kernel chosen) : kernel_(chosen) {}
  Kernel kernel() const { return kernel_; }

 private:
  Kernel kernel_;
};

std::unique_ptr<const Protocol> make_protocol(UpdateRule rule, const Graph& graph, const ProtocolInputs& inputs);

// the second-order law with integration step T = dt and damping γ (both finite, dt > 0)
struct SecondOrderDef {
  double dt = 1.0;
  double damping = 1.0;
};
std::unique_ptr<const Protocol> make_second_order(UpdateRule rule, const Graph& graph, const ProtocolInputs& inputs,
                                                  SecondOrderDef def);

// A law of one's own, outside the built-in ones (docs/extending.md): called once, when the model is
// built, with what make_protocol gets. Null: make_protocol with the scene's rule.
using LawFactory = std::function<std::unique_ptr<const Protocol>(const Graph& graph, const ProtocolInputs& inputs)>;

}  // namespace vipro::core
