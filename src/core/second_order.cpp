// The second-order law (protocol.hpp): a double integrator per coordinate, driven by the
// neighbours' position and velocity differences,
//
//   u_i(k) = Σ_j a_ij [(x_j(k-d) - s_i) + γ (v_j(k-d) - w_i)]
//   x_i(k+1) = x_i(k) + T v_i(k),   v_i(k+1) = v_i(k) + (T a(k)) u_i(k)
//
// with (s_i, w_i) = (x_i(k), v_i(k)) for the neighbor model and (x_i(k-d), v_i(k-d)) for the full
// model. The history keeps v as D more coordinate rows after x's, so every exchange delivers the
// velocities with the positions, over the same links, delays and losses.
//
// Under the uniform delay the CSR kernel reads x(k - d) of the neighbours after writing x_i(k+1),
// so x(k+1) takes a row of its own; the ring kernel and, under a per-link network, the kernels that
// read agent i's own x_i(k), v_i(k) and the links' held values only write in place. The ring has a kernel of its own (the same arithmetic in the same
// order as the CSR kernel with unit weights, so the two agree bit for bit; second_order_ring.cpp);
// BM_SecondOrderStep measures it against the first-order ring.
#include <cmath>
#include <type_traits>

#include "deliveries.hpp"
#include "kernels.hpp"
#include "second_order_ring.hpp"
#include "row_range.hpp"
#include "vipro/core/protocol.hpp"

namespace vipro::core {

namespace {

using detail::AgentGain;
using detail::LaneRange;
using detail::LinkDelivery;
using detail::ScalarGain;
using detail::UniformDelivery;
using detail::lanes;

// One coordinate over any graph. Positions and velocities come through their own deliveries (the
// same links: the velocity's values sit in the same slots one block of rows further on).
template <UpdateRule R, class Delivery, class Gain>
detail::Range csr_second_order(const Graph& g, const double* x, const double* v, const Delivery& xd,
                               const Delivery& vd, double* x_next, double* v_next, Gain a, double dt,
                               double damping) {
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const double* w = g.weights().data();
  const std::int32_t n = g.agents();
  LaneRange lr;
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int64_t b = off[i], e = off[i + 1];
    auto term = [&](std::int64_t k) {
      double sx, sv;
      if constexpr (R == UpdateRule::neighbor) sx = x[i], sv = v[i];
      else sx = xd.own(k, i), sv = vd.own(k, i);
      return w[k] * ((xd.neighbour(k, nb[k]) - sx) + damping * (vd.neighbour(k, nb[k]) - sv));
    };
    double vn = v[i];
    if constexpr (Delivery::masked) {  // links may be down: the sum of those up, none if all are down
      bool any = false;
      double acc = 0.0;
      for (std::int64_t k = b; k < e; ++k) {
        if (!xd.link_up(k)) continue;
        const double t = term(k);
        acc = any ? acc + t : t;
        any = true;
      }
      if (any) vn = v[i] + (dt * a(i)) * acc;
    } else if (b < e) {
      double acc = term(b);
      for (std::int64_t k = b + 1; k < e; ++k) acc += term(k);
      vn = v[i] + (dt * a(i)) * acc;
    }
    const double xn = x[i] + dt * v[i];
    x_next[i] = xn;
    v_next[i] = vn;
    lr.add(i % lanes, xn);
    lr.bad[i % lanes] += vn - vn;  // a velocity gone inf or NaN ends the run now, not a step later
  }
  return lr.fold();
}

template <UpdateRule R>
class SecondOrder final : public Protocol {
 public:
  SecondOrder(const Graph& g, const ProtocolInputs& in, SecondOrderDef def)
      : Protocol(choose(g, in)), def_(def), ring_(detail::second_order_ring_kernel(detail::best_isa())) {}
  UpdateRule rule() const override { return R; }
  std::int32_t order() const override { return 2; }
  bool writes_in_place() const override {
    return kernel() != &csr_uniform<ScalarGain> && kernel() != &csr_uniform<AgentGain> &&
           kernel() != &csr_uniform_own<ScalarGain> && kernel() != &csr_uniform_own<AgentGain>;
  }

 private:
  static const SecondOrderDef& def_of(const Protocol& self) { return static_cast<const SecondOrder&>(self).def_; }

  template <class Gain>
  static RowRange csr_uniform(const Protocol& self, const Graph& g, const Delivered& in, double* next) {
    const Delivered& v = *in.velocity;
    return csr_second_order<R>(g, in.current, v.current, UniformDelivery{in.delayed, in.delayed},
                               UniformDelivery{v.delayed, v.delayed}, next, in.next_velocity, detail::gain_of<Gain>(in),
                               def_of(self).dt, def_of(self).damping)
        .row_range();
  }
  // the neighbor law with own_term = "broadcast": the full law's arithmetic with x̂_i(k), v̂_i(k) as
  // the own terms (Delivered::own)
  template <class Gain>
  static RowRange csr_uniform_own(const Protocol& self, const Graph& g, const Delivered& in, double* next) {
    const Delivered& v = *in.velocity;
    return csr_second_order<UpdateRule::full>(g, in.current, v.current, detail::uniform_delivery(in),
                                              detail::uniform_delivery(v), next, in.next_velocity,
                                              detail::gain_of<Gain>(in), def_of(self).dt, def_of(self).damping)
        .row_range();
  }
  template <class Gain, bool Masked>
  static RowRange csr_links(const Protocol& self, const Graph& g, const Delivered& in, double* next) {
    const Delivered& v = *in.velocity;
    return csr_second_order<R>(g, in.current, v.current, LinkDelivery<Masked>{in.held, in.held_own, in.up},
                               LinkDelivery<Masked>{v.held, v.held_own, in.up}, next, in.next_velocity,
                               detail::gain_of<Gain>(in), def_of(self).dt, def_of(self).damping)
        .row_range();
  }
  static RowRange ring_uniform(const Protocol& self, const Graph& g, const Delivered& in, double* next) {
    const SecondOrderDef& d = def_of(self);
    const Delivered& v = *in.velocity;
    return static_cast<const SecondOrder&>(self).ring_(
        {in.current, v.current, in.delayed, v.delayed, next, in.next_velocity, g.agents(), d.dt * in.gain, d.dt, d.damping});
  }
  static Kernel choose(const Graph& g, const ProtocolInputs& in) {
    const bool ring = g.topology() == Topology::ring && g.unit_weights() && g.agents() >= 3;
    if (in.per_link) {
      if (in.per_agent_gain) return in.switching ? &csr_links<AgentGain, true> : &csr_links<AgentGain, false>;
      return in.switching ? &csr_links<ScalarGain, true> : &csr_links<ScalarGain, false>;
    }
    if (R == UpdateRule::neighbor && in.own_broadcast)
      return in.per_agent_gain ? &csr_uniform_own<AgentGain> : &csr_uniform_own<ScalarGain>;
    if (in.per_agent_gain) return &csr_uniform<AgentGain>;
    if (ring && R == UpdateRule::neighbor) return &ring_uniform;
    return &csr_uniform<ScalarGain>;
  }

  SecondOrderDef def_;
  detail::SecondOrderRingKernel ring_;  // the widest vectors this processor has
};

}  // namespace

std::unique_ptr<const Protocol> make_second_order(UpdateRule rule, const Graph& graph, const ProtocolInputs& inputs,
                                                  SecondOrderDef def) {
  if (!(def.dt > 0.0) || !std::isfinite(def.dt) || !std::isfinite(def.damping) || def.damping < 0.0)
    throw std::invalid_argument("protocol: dt must be > 0 and damping >= 0, both finite");
  if (rule == UpdateRule::neighbor) return std::make_unique<SecondOrder<UpdateRule::neighbor>>(graph, inputs, def);
  return std::make_unique<SecondOrder<UpdateRule::full>>(graph, inputs, def);
}

}  // namespace vipro::core
