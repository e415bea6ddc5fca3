// The paper's two update laws behind the protocol seam, and the CSR kernels for any graph.
#include "vipro/core/protocol.hpp"

#include "deliveries.hpp"
#include "kernels.hpp"
#include "row_range.hpp"

#include <type_traits>

namespace vipro::core {

std::string_view to_string(UpdateRule r) { return r == UpdateRule::neighbor ? "neighbor" : "full"; }

namespace {

using detail::AgentGain;
using detail::LaneRange;
using detail::LinkDelivery;
using detail::ScalarGain;
using detail::UniformDelivery;
using detail::lanes;

// Any graph: CSR rows, weights a_ij. The full law subtracts the receiver's own value as of the held
// message (x_i(k - d)); the neighbor law its current one. (The neighbor law with own_term =
// "broadcast" runs as R = full over a delivery whose own row is x̂(k): the same arithmetic.)
template <UpdateRule R, class Delivery, class Gain>
detail::Range csr_kernel(const Graph& g, const double* cur, const Delivery& held, double* out, Gain a) {
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const double* w = g.weights().data();
  const std::int32_t n = g.agents();
  LaneRange lr;
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int64_t b = off[i], e = off[i + 1];
    double v = cur[i];
    auto self = [&](std::int64_t k) {
      if constexpr (R == UpdateRule::neighbor) return cur[i];
      else return held.own(k, i);
    };
    if constexpr (Delivery::masked) {  // links may be down: the sum of those up, none if all are down
      bool any = false;
      double acc = 0.0;
      for (std::int64_t k = b; k < e; ++k) {
        if (!held.link_up(k)) continue;
        const double term = w[k] * (held.neighbour(k, nb[k]) - self(k));
        acc = any ? acc + term : term;  // the first term alone, as the plain sum starts
        any = true;
      }
      if (any) v = cur[i] + a(i) * acc;
    } else if (b < e) {
      double acc = w[b] * (held.neighbour(b, nb[b]) - self(b));
      for (std::int64_t k = b + 1; k < e; ++k) acc += w[k] * (held.neighbour(k, nb[k]) - self(k));
      v = cur[i] + a(i) * acc;
    }
    out[i] = v;
    lr.add(i % lanes, v);
  }
  return lr.fold();
}

// The ring over a per-link network, neighbor law, one gain: agent i holds held[2i] from i-1 and
// held[2i+1] from i+1 (the ring's CSR order); the same arithmetic as csr_kernel, in blocks.
detail::Range ring_held_kernel(const double* cur, const double* held, double* out, std::int64_t n, double a) {
  LaneRange lr;
  std::int64_t i = 0;
  for (; i + lanes <= n; i += lanes)
    for (int j = 0; j < lanes; ++j) {
      const std::int64_t q = i + j;
      const double c = cur[q];
      const double v = c + a * ((held[2 * q] - c) + (held[2 * q + 1] - c));
      out[q] = v;
      lr.add(j, v);
    }
  for (; i < n; ++i) {
    const double c = cur[i];
    const double v = c + a * ((held[2 * i] - c) + (held[2 * i + 1] - c));
    out[i] = v;
    lr.add(0, v);
  }
  return lr.fold();
}

// The paper's laws: the neighbor law and the full law differ only in whose delayed value is
// subtracted, so one template serves both. Its kernels are static members, so that the one the
// constructor picks is what Protocol::advance calls.
template <UpdateRule R>
class LinearConsensus final : public Protocol {
 public:
  LinearConsensus(const Graph& g, const ProtocolInputs& in)
      : Protocol(choose(g, in)), ring_(detail::ring_kernel(detail::best_isa(), R)) {}
  UpdateRule rule() const override { return R; }
  // the ring's vector kernel writes over x(k - d); the per-link kernels read x(k) and the held
  // values only, so x(k+1) may take the slot of the row the exchange read last. The CSR kernel on
  // the uniform delay may not (it reads x_j(k - d) after writing x_i(k+1)).
  bool writes_in_place() const override {
    return kernel() != &csr_uniform<ScalarGain> && kernel() != &csr_uniform<AgentGain> &&
           kernel() != &csr_uniform_own<ScalarGain> && kernel() != &csr_uniform_own<AgentGain>;
  }

 private:
  template <class Gain>
  static RowRange csr_uniform(const Protocol&, const Graph& g, const Delivered& in, double* next) {
    return csr_kernel<R>(g, in.current, UniformDelivery{in.delayed, in.delayed}, next, detail::gain_of<Gain>(in))
        .row_range();
  }
  // the own term from Delivered::own: the full law's (x(k - d), the same as csr_uniform), or the
  // neighbor law's with own_term = "broadcast" (x̂(k))
  template <class Gain>
  static RowRange csr_uniform_own(const Protocol&, const Graph& g, const Delivered& in, double* next) {
    return csr_kernel<UpdateRule::full>(g, in.current, detail::uniform_delivery(in), next, detail::gain_of<Gain>(in))
        .row_range();
  }
  template <class Gain, bool Masked>
  static RowRange csr_links(const Protocol&, const Graph& g, const Delivered& in, double* next) {
    return csr_kernel<R>(g, in.current, LinkDelivery<Masked>{in.held, in.held_own, in.up}, next, detail::gain_of<Gain>(in))
        .row_range();
  }
  static RowRange ring_uniform(const Protocol& self, const Graph& g, const Delivered& in, double* next) {
    return static_cast<const LinearConsensus&>(self).ring_(in.current, in.delayed, next, g.agents(), in.gain);
  }
  static RowRange ring_links(const Protocol&, const Graph& g, const Delivered& in, double* next) {
    return ring_held_kernel(in.current, in.held, next, g.agents(), in.gain).row_range();
  }
  static Kernel choose(const Graph& g, const ProtocolInputs& in) {
    const bool ring = g.topology() == Topology::ring && g.unit_weights();
    if (in.per_link) {
      if (in.per_agent_gain) return in.switching ? &csr_links<AgentGain, true> : &csr_links<AgentGain, false>;
      if (R == UpdateRule::neighbor && ring && !in.switching) return &ring_links;
      return in.switching ? &csr_links<ScalarGain, true> : &csr_links<ScalarGain, false>;
    }
    if (R == UpdateRule::neighbor && in.own_broadcast)
      return in.per_agent_gain ? &csr_uniform_own<AgentGain> : &csr_uniform_own<ScalarGain>;
    if (in.per_agent_gain) return &csr_uniform<AgentGain>;
    if (ring) return &ring_uniform;
    return &csr_uniform<ScalarGain>;
  }

  detail::RingKernel ring_;  // the widest vectors this processor has
};

}  // namespace

std::unique_ptr<const Protocol> make_protocol(UpdateRule rule, const Graph& graph, const ProtocolInputs& inputs) {
  if (rule == UpdateRule::neighbor) return std::make_unique<LinearConsensus<UpdateRule::neighbor>>(graph, inputs);
  return std::make_unique<LinearConsensus<UpdateRule::full>>(graph, inputs);
}

}  // namespace vipro::core
