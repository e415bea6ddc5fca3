// The model's validation and the step: the history, the link network, the gains and the protocol
// put together. The update laws are in protocol.cpp, the kernels in ring_kernel.cpp and
// protocol.cpp, the exchanges in exchange/.
#include "vipro/core/consensus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "agent_gains.hpp"
#include "broadcasts.hpp"
#include "row_range.hpp"
#include "vipro/core/large_pages.hpp"
#include "vipro/core/trigger_rules.hpp"

namespace vipro::core {

namespace {

void validate_network(const ConsensusDef& def) {
  const NetworkDef& net = def.network;
  const auto links = static_cast<std::size_t>(def.graph.edge_count());
  if (!net.link_delay.empty() && net.link_delay.size() != links)
    throw std::invalid_argument("network: one delay per link expected");
  if (!net.link_loss.empty() && net.link_loss.size() != links)
    throw std::invalid_argument("network: one loss rate per link expected");
  for (std::int32_t d : net.link_delay)
    if (d < 0) throw std::invalid_argument("network: link delays must be >= 0");
  if (net.jitter_max < 0) throw std::invalid_argument("network.jitter_max must be >= 0");
  auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };  // false for NaN too
  for (double p : {net.jitter_p, net.loss, net.ge_good_to_bad, net.ge_bad_to_good, net.ge_loss_good, net.ge_loss_bad})
    if (!probability(p)) throw std::invalid_argument("network: probabilities must be in [0, 1]");
  for (double p : net.link_loss)
    if (!probability(p)) throw std::invalid_argument("network: probabilities must be in [0, 1]");
  for (const NetworkDef::Phase& p : net.schedule)
    if (p.links.size() != links) throw std::invalid_argument("network.schedule: one entry per link expected");
  if (def.graph.topology() == Topology::disk) {  // its links come and go: nothing per link is fixed
    if (!net.link_delay.empty() || !net.link_loss.empty() || !net.schedule.empty() ||
        net.loss_model == LossModel::gilbert_elliott)
      throw std::invalid_argument("topology disk: no per-link delays, losses, schedule or Gilbert-Elliott chains");
    if (!net.radio.on || net.link_timeout < 0)
      throw std::invalid_argument("topology disk needs a radio and a link_timeout");
  }
}

void validate_protocol(const ConsensusDef& def) {
  const ProtocolDef& p = def.protocol;
  if (!def.initial_velocity.empty()) {
    if (p.order() != 2) throw std::invalid_argument("initial velocities are for a second-order law");
    if (def.initial_velocity.size() != def.initial.size())
      throw std::invalid_argument("initial velocities: one per agent and coordinate expected");
    for (double v : def.initial_velocity)
      if (!std::isfinite(v)) throw std::invalid_argument("initial velocities must be finite");
  }
  if (!(p.max_step >= 0.0) || !std::isfinite(p.max_step)) throw std::invalid_argument("protocol.max_step must be >= 0");
  if (const auto broken = broken_trigger_rule(def)) throw std::invalid_argument(broken->message);
  if (!p.led()) return;
  if (p.leader >= def.graph.agents()) throw std::invalid_argument("protocol.leader: no such agent");
  if (const std::string_view why = p.reference.problem(def.dimensions); !why.empty())
    throw std::invalid_argument("protocol.reference: " + std::string(why));
}

// clamps next - current to ±limit; true when any value changed
bool saturate(double limit, const double* current, double* next, std::int32_t n) {
  bool changed = false;
  for (std::int32_t i = 0; i < n; ++i) {
    const double change = next[i] - current[i];
    if (change > limit) next[i] = current[i] + limit, changed = true;
    else if (change < -limit) next[i] = current[i] - limit, changed = true;
  }
  return changed;
}

// The rows of coordinate c the law wrote, x(k+1) and (second order) v(k+1).
struct Rows {
  const double* current;  // x_c(k)
  double* next;           // x_c(k+1)
  const double* current_v = nullptr;  // v_c(k)
  double* next_v = nullptr;           // v_c(k+1)
};

// What [protocol] does to the rows the law wrote: saturation (of x's change, or second order of
// v's: x(k+1) = x(k) + T v(k) is already within T times the previous limit), then the leader on
// its reference. Returns x's range again when x changed.
RowRange finish_row(const ProtocolDef& p, std::int64_t next_step, std::int32_t c, const Rows& rows, std::int32_t n,
                    RowRange range) {
  const bool second = rows.next_v != nullptr;
  double* next = rows.next;
  bool changed = false;
  if (p.saturated()) {
    if (second) saturate(p.max_step, rows.current_v, rows.next_v, n);
    else changed = saturate(p.max_step, rows.current, next, n);
  }
  if (p.led()) {
    next[p.leader] = p.reference.at(next_step, c), changed = true;
    if (second) rows.next_v[p.leader] = p.reference_velocity(next_step, c);
  }
  if (!changed) return range;
  RowRange r{next[0], next[0], true};
  for (std::int32_t i = 0; i < n; ++i) {
    r.finite = r.finite && std::isfinite(next[i]);
    r.lo = next[i] < r.lo ? next[i] : r.lo;
    r.hi = next[i] > r.hi ? next[i] : r.hi;
  }
  return r;
}

// Where x(k+1) goes when the law cannot write over x(k - H): a spare row that then takes that slot,
// or, under a per-link network, one slot more in the ring. The windowed exchange reads rows by
// slot from one block (History::base), so there they must never move; x(k+1) then overwrites
// x(k - H - 1), which no message can come from.
bool spare_row_apart(const Consensus& m) { return m.spare_row() && !m.def().network.active(); }
std::int32_t history_slots_depth(const Consensus& m) {
  return m.history_depth() + (m.spare_row() && m.def().network.active() ? 1 : 0);
}

ProtocolInputs protocol_inputs(const ConsensusDef& def) {
  return {.per_link = def.network.active(),
          .per_agent_gain = def.gain.per_agent(),
          .switching = !def.network.schedule.empty() || def.network.link_timeout >= 0,
          .own_broadcast = def.protocol.own_broadcast() && def.rule == UpdateRule::neighbor};
}

}  // namespace

Consensus::Consensus(ConsensusDef def) : def_(std::move(def)) {
  const std::int32_t n = def_.graph.agents();
  if (n < 2) throw std::invalid_argument("the network needs at least 2 agents");
  if (def_.delay < 0) throw std::invalid_argument("network.delay must be >= 0");
  if (def_.dimensions < 1 || def_.dimensions > max_dimensions)
    throw std::invalid_argument("network.dimensions must be 1 or 2");
  def_.gain.validate();
  const auto dims = static_cast<std::size_t>(def_.dimensions);
  if (def_.initial.size() != static_cast<std::size_t>(n) * dims)
    throw std::invalid_argument("initial state has " + std::to_string(def_.initial.size()) +
                                " values, expected agents x dimensions = " +
                                std::to_string(static_cast<std::size_t>(n) * dims));
  for (double v : def_.initial)
    if (!std::isfinite(v)) throw std::invalid_argument("initial states must be finite");
  validate_protocol(def_);
  const bool second = def_.protocol.order() == 2;
  if (second && def_.initial_velocity.empty()) def_.initial_velocity.assign(def_.initial.size(), 0.0);
  if (def_.protocol.led())  // the leader's state is r(k) from k = 0 on
    for (std::size_t c = 0; c < dims; ++c) {
      const std::size_t at = static_cast<std::size_t>(def_.protocol.leader) * dims + c;
      def_.initial[at] = def_.protocol.reference.at(0, static_cast<std::int32_t>(c));
      if (second) def_.initial_velocity[at] = def_.protocol.reference_velocity(0, static_cast<std::int32_t>(c));
    }
  reserve_on_huge_pages(initial_by_coordinate_, def_.initial.size() * static_cast<std::size_t>(def_.protocol.order()));
  initial_by_coordinate_.resize(def_.initial.size() * static_cast<std::size_t>(def_.protocol.order()));
  const std::size_t block = def_.initial.size();  // v(0) follows x(0)
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    for (std::size_t c = 0; c < dims; ++c) {
      initial_by_coordinate_[c * static_cast<std::size_t>(n) + i] = def_.initial[i * dims + c];
      if (second) initial_by_coordinate_[block + c * static_cast<std::size_t>(n) + i] = def_.initial_velocity[i * dims + c];
    }
  // events on a per-link network: the links carry only what is broadcast (the general exchange)
  if (def_.network.active()) def_.network.event_triggered = def_.protocol.event_triggered();
  if (def_.network.active()) validate_network(def_);
  history_depth_ = def_.network.history_depth(def_.delay);
  initial_disagreement_ = disagreement(initial(), n, def_.dimensions);
  if (!std::isfinite(initial_disagreement_))
    throw std::invalid_argument("the initial spread overflows a double");
  if (def_.law) protocol_ = def_.law(def_.graph, protocol_inputs(def_));
  else if (second)
    protocol_ = make_second_order(def_.rule, def_.graph, protocol_inputs(def_), {def_.protocol.dt, def_.protocol.damping});
  else protocol_ = make_protocol(def_.rule, def_.graph, protocol_inputs(def_));
  if (!protocol_) throw std::invalid_argument("the law's factory made no protocol");
  if (protocol_->order() != def_.protocol.order())
    throw std::invalid_argument("the law's order (" + std::to_string(protocol_->order()) + ") is not protocol.law's (" +
                                std::to_string(def_.protocol.order()) + ")");
}

std::span<const double> Consensus::initial(std::int32_t c) const {
  const auto n = static_cast<std::size_t>(agents());
  return std::span<const double>(initial_by_coordinate_).subspan(static_cast<std::size_t>(c) * n, n);
}

std::int64_t Consensus::history_bytes() const {
  return History::bytes(agents(), state_rows(), history_depth(), spare_row());
}

double disagreement(std::span<const double> x, std::int32_t agents, std::int32_t dimensions) {
  double worst = 0.0;
  for (std::int32_t c = 0; c < dimensions; ++c) {
    detail::LaneRange lr;
    const double* v = x.data() + static_cast<std::ptrdiff_t>(c) * agents;
    for (std::int32_t i = 0; i < agents; ++i) lr.add(i % detail::lanes, v[i]);
    const detail::Range r = lr.fold();
    const double spread = r.bad == 0.0 ? r.hi - r.lo : std::numeric_limits<double>::quiet_NaN();
    if (!(spread <= worst)) worst = spread;  // NaN wins
  }
  return worst;
}

ConsensusState::ConsensusState(const Consensus& model, Options options)
    : positions_(model.dimensions()),
      disagreement_(model.initial_disagreement()),
      history_(model.agents(), model.state_rows(), history_slots_depth(model), spare_row_apart(model),
               model.initial_rows(), /*huge_pages=*/!model.def().network.active()) {
  gain_ = model.def().gain.at(disagreement_, model.initial_disagreement());
  if (model.def().network.active()) {
    links_ = std::make_unique<LinkState>(model.graph(), history_);
    exchange_ = make_exchange(options.exchange.value_or(core::exchange_kind(model.def().network, model.delay())),
                              model.link_model());
    trace_ = options.trace;
    gate_ = options.gate;
    if (links_->dynamic && gate_ == nullptr)
      throw std::invalid_argument("topology disk: who hears whom comes from a radio (ConsensusState::Options::gate)");
  }
  if (model.def().gain.per_agent()) gains_ = std::make_unique<detail::AgentGains>(model.agents());
  if (model.def().protocol.event_triggered()) {
    std::vector<std::int64_t> out_links(static_cast<std::size_t>(model.agents()), 0);
    for (std::int32_t j : model.graph().neighbours()) ++out_links[static_cast<std::size_t>(j)];
    broadcasts_ = std::make_unique<detail::Broadcasts>(model.agents(), model.dimensions(), model.state_rows(),
                                                       model.history_depth(), model.initial_rows(), std::move(out_links));
  }
  plain_ = !links_ && !gains_ && !broadcasts_ && model.order() == 1 && !model.def().protocol.active();
  prepare(model);
  if (gains_) {
    gains_->keep_initial_spread();  // s_i(0)
    // the step-0 exchange and gains once more, now with s_i(0) known. (The exchange running twice at
    // step 0 with per-agent gains on a network is how vipro has always run; kept for bit-identical
    // outputs, and noted on the architecture issue.) A disk's exchange sends each step's messages
    // as it runs, so a second run would send step 0's twice and land the first at once, from a
    // row before 0 (it crashed): it runs once, and only the gains are made again.
    if (links_ && links_->dynamic) update_gains(model);
    else prepare(model);
  }
}

ConsensusState::ConsensusState(ConsensusState&&) noexcept = default;
ConsensusState::~ConsensusState() = default;

std::span<const double> ConsensusState::x(std::int32_t c) const {
  return {history_.newest() + c * history_.stride(), static_cast<std::size_t>(history_.agents())};
}

std::span<const double> ConsensusState::delayed(std::int32_t c) const {
  if (links_) throw std::logic_error("delayed(): the network is per link; read what each link holds in links()");
  // the uniform delay: H = d
  const History& heard = broadcasts_ ? broadcasts_->sent() : history_;
  return {heard.oldest() + c * heard.stride(), static_cast<std::size_t>(history_.agents())};
}

std::span<const double> ConsensusState::velocity(std::int32_t c) const {
  if (history_.dimensions() == positions_) throw std::logic_error("velocity(): the law is first order");
  return x(positions_ + c);
}

std::span<const double> ConsensusState::delayed_velocity(std::int32_t c) const {
  if (history_.dimensions() == positions_) throw std::logic_error("delayed_velocity(): the law is first order");
  return delayed(positions_ + c);
}

double ConsensusState::velocity_disagreement() const {
  if (history_.dimensions() == positions_) return 0.0;
  double worst = 0.0;
  for (std::int32_t c = 0; c < positions_; ++c) {
    const double spread = core::disagreement(velocity(c), history_.agents(), 1);
    if (!(spread <= worst)) worst = spread;
  }
  return worst;
}

void ConsensusState::set_link_loss(std::int32_t from, std::int32_t to, double rate) {
  if (!links_ || links_->dynamic || exchange_kind() != ExchangeKind::general)
    throw std::logic_error("set_link_loss: build the model with network.loss_adjustable (a fixed topology)");
  if (!(rate >= 0.0 && rate <= 1.0)) throw std::invalid_argument("set_link_loss: a rate in [0, 1]");
  const Graph& g = links_->graph();
  if (to < 0 || to >= g.agents()) throw std::invalid_argument("set_link_loss: no agent " + std::to_string(to));
  const auto row = g.neighbours(to);
  const auto at = std::find(row.begin(), row.end(), from);
  if (at == row.end())
    throw std::invalid_argument("set_link_loss: no link " + std::to_string(from) + " -> " + std::to_string(to));
  if (links_->loss_now.empty()) links_->loss_now.assign(links_->links(), std::numeric_limits<double>::quiet_NaN());
  links_->loss_now[static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(to)] + (at - row.begin()))] = rate;
}

std::optional<TriggerCounts> ConsensusState::trigger_counts() const {
  if (!broadcasts_) return std::nullopt;
  return TriggerCounts{broadcasts_->broadcasts(), broadcasts_->messages(), broadcasts_->intervals(),
                       broadcasts_->interval_sum(), broadcasts_->interval_max()};
}

std::span<const std::uint8_t> ConsensusState::broadcast_now() const {
  return broadcasts_ ? std::span<const std::uint8_t>(broadcasts_->now()) : std::span<const std::uint8_t>{};
}

std::span<const double> ConsensusState::agent_gains() const {
  return gains_ ? gains_->gains() : std::span<const double>{};
}

ExchangeKind ConsensusState::exchange_kind() const { return exchange_ ? exchange_->kind() : ExchangeKind::general; }

void ConsensusState::prepare(const Consensus& model) {
  if (broadcasts_) broadcasts_->decide(model.def().protocol, history_, step_);
  if (broadcasts_ && links_) links_->broadcasting = broadcasts_->now().data();
  if (gate_ && links_->dynamic) gate_->reach(step_, history_, links_->reach);
  else if (gate_) gate_->carry(step_, history_, links_->carried);
  if (exchange_) exchange_->exchange(model.link_model(), history_, step_, *links_, trace_);
  if (gains_) update_gains(model);
}

void ConsensusState::update_gains(const Consensus& model) {
  gain_ = gains_->update(model.def().gain, links_ ? links_->graph() : model.graph(), history_, model.dimensions(), step_,
                         model.delay(), links_.get());
}

void step(const Consensus& model, ConsensusState& s) {
  if (s.plain_) return step_plain(model, s);  // prepare() has nothing to do for it
  step_rows(model, s);
  s.prepare_next(model);
}

// The paper's runs: at N = 6 the general loop's assembly of what a step may read (the per-link
// values, the velocities, the broadcasts, the saturation) was more than the law's arithmetic
// (callgrind: 200 instructions a step against the kernel's 129; docs/speed-history.md)
void ConsensusState::close_step(const Consensus& model, bool finite, double worst_spread) {
  history_.advance();
  ++step_;
  finite_ = finite;
  disagreement_ = finite ? worst_spread : std::numeric_limits<double>::quiet_NaN();
  gain_ = model.def().gain.at(disagreement_, model.initial_disagreement());
}

void step_plain(const Consensus& model, ConsensusState& s) {
  if (!s.plain_) throw std::logic_error("step_plain: the state is not plain (a network, per-agent gains, events, "
                                        "a second-order law, saturation or a leader)");
  if (!s.finite_) return;
  History& h = s.history_;
  const double* current = h.newest();
  const double* delayed = h.oldest();  // x(k - d), x(0) while k < d
  double* out = h.next();
  Delivered in;
  in.gain = s.gain_;
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < model.dimensions(); ++c) {
    const std::ptrdiff_t o = c * h.stride();
    in.current = current + o;
    in.delayed = delayed + o;
    in.own = delayed + o;
    const RowRange r = model.protocol().advance(model.graph(), in, out + o);
    const double spread = r.hi - r.lo;
    finite = finite && r.finite && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  s.close_step(model, finite, worst);
}

void step_rows(const Consensus& model, ConsensusState& s) {
  if (!s.finite_) return;
  History& h = s.history_;
  double* out = h.next();  // the slot of x(k - H), or the spare row
  const double* current = h.newest();
  // x(k - d): under the uniform delay H = d; with event-triggered sending, x̂(k - d)
  const double* delayed = s.broadcasts_ ? s.broadcasts_->sent().oldest() : h.oldest();
  // the own term's row: the full law's x(k - d) (x̂(k - d)); the neighbor law reads it only with
  // own_term = "broadcast", and then it is x̂(k)
  const bool own_now = s.broadcasts_ && model.def().protocol.own_broadcast() && model.def().rule == UpdateRule::neighbor;
  const double* own = own_now ? s.broadcasts_->sent().newest() : delayed;
  Delivered in;
  in.gain = s.gain_;
  if (s.gains_) in.gains = s.gains_->gains().data();
  const std::size_t links = s.links_ ? s.links_->links() : 0;
  if (s.links_) in.up = s.links_->up;
  const Graph& graph = s.links_ ? s.links_->graph() : model.graph();  // a disk's links change each step
  // what coordinate row c delivers: x_c for c < D, v_c at c = D + c (second order)
  auto deliver = [&](Delivered& d, std::int32_t c) {
    const std::ptrdiff_t o = c * h.stride();
    d.current = current + o;
    if (s.links_) {
      d.held = s.links_->held.data() + static_cast<std::size_t>(c) * links;
      if (!s.links_->held_own.empty())  // a disk keeps it only for the law that reads it
        d.held_own = s.links_->held_own.data() + static_cast<std::size_t>(c) * links;
    } else {
      d.delayed = delayed + o;
      d.own = own + o;
    }
  };
  const std::int32_t positions = model.dimensions();
  const bool second = model.order() == 2;
  Delivered velocity;
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < positions; ++c) {
    const std::ptrdiff_t o = c * h.stride(), ov = (positions + c) * h.stride();
    deliver(in, c);
    if (second) {
      deliver(velocity, positions + c);
      in.velocity = &velocity;
      in.next_velocity = out + ov;
    }
    RowRange r = model.protocol().advance(graph, in, out + o);
    if (model.def().protocol.active()) {
      const Rows rows = second ? Rows{current + o, out + o, current + ov, out + ov} : Rows{current + o, out + o};
      r = finish_row(model.def().protocol, s.step_ + 1, c, rows, h.agents(), r);
    }
    const double spread = r.hi - r.lo;
    finite = finite && r.finite && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  s.close_step(model, finite, worst);
}

void overwrite_current(const Consensus& model, ConsensusState& s, std::span<const double> values) {
  History& h = s.history_;
  const std::int32_t n = h.agents();
  double* row = h.row(s.step_);
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < model.dimensions(); ++c) {  // positions only: a second-order law keeps v
    const auto block = values.subspan(static_cast<std::size_t>(c) * static_cast<std::size_t>(n), static_cast<std::size_t>(n));
    std::copy(block.begin(), block.end(), row + c * h.stride());
    const double spread = disagreement(block, n, 1);
    finite = finite && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  s.finite_ = finite;
  s.disagreement_ = finite ? worst : std::numeric_limits<double>::quiet_NaN();
  s.gain_ = model.def().gain.at(s.disagreement_, model.initial_disagreement());
  if (s.links_) s.links_->refresh_current(h, s.step_);  // values delivered at once (delay 0)
  if (s.gains_ && finite) s.update_gains(model);  // from the measured state
}

}  // namespace vipro::core
