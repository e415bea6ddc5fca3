// The disk exchange (topology "disk"): no fixed links. Each step the radio lists the pairs within
// its range (LinkGate::reach); the links a receiver holds are those pairs, the ones with a message
// in flight and the ones heard lately, rewritten each step by one merge of the old rows with the
// new pairs, so a step costs the links near each agent, never all N² pairs.
//
// Every draw is keyed by pair_link(to, from, N), the pair's index among all ordered pairs, so a
// disk gives the bits of a complete graph whose every link the same radio decides (tested).
// Messages in flight wait in one list per arrival step (H + 1 lists); deliveries look their link
// up in the receiver's row (senders ascending).
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "counter.hpp"
#include "link_exchanges.hpp"

namespace vipro::core::detail {

namespace {

constexpr std::int64_t never = std::numeric_limits<std::int64_t>::min() / 4;  // not heard yet

struct InFlight {
  std::int32_t to, from;
  std::int64_t sent;
  std::int64_t link;     // its index in the rows of ...
  std::int64_t version;  // ... this rows_version: while the rows stay, no search
};

// one link's fields, for the merge: where they come from (an old link, or none)
struct LinkFields {
  std::int32_t to, from;
  std::int64_t old;  // index in the old arrays, -1 for a pair new to the rows
  bool in_reach, carried;
};

class DiskExchange final : public LinkExchange {
 public:
  explicit DiskExchange(const LinkModel& m)
      : window_(static_cast<std::int64_t>(m.network.history_depth(m.base_delay)) + 1),
        agents_(m.graph.agents()),
        arrivals_(static_cast<std::size_t>(window_)) {}
  ExchangeKind kind() const override { return ExchangeKind::disk; }
  void exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) override;

 private:
  void merge(const LinkModel& m, const History& h, std::int64_t k, LinkState& l);
  void rewrite(const History& h, std::int64_t k, LinkState& l);
  void send(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace);
  void deliver(const History& h, std::int64_t k, LinkState& l, MessageObserver* trace);
  void count(const NetworkDef& net, std::int64_t k, LinkState& l);
  std::int64_t find(const LinkState& l, std::int32_t to, std::int32_t from) const;
  void hold(const History& h, LinkState& l, std::size_t e, std::int64_t sent) const;

  std::int64_t window_;  // H + 1
  std::int32_t agents_;
  std::vector<std::vector<InFlight>> arrivals_;  // by arrival step mod (H + 1)
  std::vector<std::int64_t> last_arrival_;       // per link: the latest arrival scheduled (fifo)   (E)
  std::vector<LinkFields> next_;                 // the merge's result
  std::vector<std::int64_t> offsets_;
  std::vector<std::int32_t> senders_;
  // the new per-link arrays, swapped with LinkState's
  std::vector<std::int32_t> receiver_;
  std::vector<double> held_, held_own_;
  std::vector<std::int64_t> held_sent_, last_heard_, last_arrival_next_;
  std::vector<std::uint8_t> carried_, alive_;
  std::vector<std::uint8_t> in_reach_;           // per link: within range this step       (E)
};

// The rows of step k: the old links still worth keeping, merged with this step's pairs in reach,
// both in (receiver, sender) order. A link is kept while it is in reach, has a message in flight,
// or was heard within link_timeout + H steps: after that, whatever is still to arrive on it is
// fresher than what it held, so dropping it changes nothing.
void DiskExchange::merge(const LinkModel& m, const History& h, std::int64_t k, LinkState& l) {
  const Graph& rows = l.graph();
  const std::int64_t keep_for = static_cast<std::int64_t>(m.network.link_timeout) + window_ - 1;
  next_.clear();
  bool changed = false;  // a link dropped or a pair new to the rows
  std::size_t r = 0;
  const std::vector<Reach>& reach = l.reach;
  for (std::int32_t i = 0; i < agents_; ++i) {
    std::int64_t e = rows.offsets()[static_cast<std::size_t>(i)];
    const std::int64_t end = rows.offsets()[static_cast<std::size_t>(i) + 1];
    while (e < end || (r < reach.size() && reach[r].to == i)) {
      const bool from_old = e < end && (r >= reach.size() || reach[r].to != i ||
                                        rows.neighbours()[static_cast<std::size_t>(e)] <= reach[r].from);
      if (from_old) {
        const auto u = static_cast<std::size_t>(e);
        const std::int32_t j = rows.neighbours()[u];
        const bool in_reach = r < reach.size() && reach[r].to == i && reach[r].from == j;
        const bool carried = in_reach && reach[r].carried;
        if (in_reach) ++r;
        if (in_reach || k - l.last_heard[u] <= keep_for || last_arrival_[u] >= k) next_.push_back({i, j, e, in_reach, carried});
        else changed = true;
        ++e;
      } else {
        next_.push_back({i, reach[r].from, -1, true, reach[r].carried});
        changed = true;
        ++r;
      }
    }
  }
  if (static_cast<std::int64_t>(next_.size()) > m.network.max_links)
    throw LinkLimit("topology disk: at step " + std::to_string(k) + " the receivers would hold " +
                    std::to_string(next_.size()) + " links, more than memory_limit_gib allows (" +
                    std::to_string(m.network.max_links) + "): the agents gathered within range of one another. "
                    "Shorten network.radio.range, spread the robots' formation, or raise memory_limit_gib");
  if (changed || k == 0) {
    rewrite(h, k, l);
    return;
  }
  // the same links as last step (robots that move little): only this step's flags change, and
  // nothing per link need move
  in_reach_.resize(next_.size());
  for (std::size_t e = 0; e < next_.size(); ++e) l.carried[e] = next_[e].carried ? 1 : 0, in_reach_[e] = next_[e].in_reach ? 1 : 0;
}

// every per-link array laid out by the merged rows
void DiskExchange::rewrite(const History& h, std::int64_t k, LinkState& l) {
  const std::size_t e_count = next_.size(), old_count = l.links();
  const auto dims = static_cast<std::size_t>(l.dimensions);
  offsets_.assign(static_cast<std::size_t>(agents_) + 1, 0);
  senders_.resize(e_count), receiver_.resize(e_count);
  held_.resize(dims * e_count), held_own_.resize(dims * e_count);
  held_sent_.resize(e_count), last_heard_.resize(e_count), last_arrival_next_.resize(e_count);
  carried_.resize(e_count), alive_.resize(e_count), in_reach_.resize(e_count);
  for (std::size_t e = 0; e < e_count; ++e) {
    const LinkFields& f = next_[e];
    ++offsets_[static_cast<std::size_t>(f.to) + 1];
    senders_[e] = f.from, receiver_[e] = f.to, carried_[e] = f.carried ? 1 : 0, in_reach_[e] = f.in_reach ? 1 : 0;
    if (f.old >= 0) {
      const auto o = static_cast<std::size_t>(f.old);
      for (std::size_t c = 0; c < dims; ++c) {
        held_[c * e_count + e] = l.held[c * old_count + o];
        held_own_[c * e_count + e] = l.held_own[c * old_count + o];
      }
      held_sent_[e] = l.held_sent[o], last_heard_[e] = l.last_heard[o], last_arrival_next_[e] = last_arrival_[o];
    } else {  // new to the rows: nothing heard yet, except at step 0, where x_j(0) stands for the past
              // of the pairs the radio carries (as the general exchange starts its links)
      for (std::size_t c = 0; c < dims; ++c) {
        held_[c * e_count + e] = h.initial()[static_cast<std::int64_t>(c) * h.stride() + f.from];
        held_own_[c * e_count + e] = h.initial()[static_cast<std::int64_t>(c) * h.stride() + f.to];
      }
      held_sent_[e] = k == 0 ? 0 : -1;
      last_heard_[e] = k == 0 && f.carried ? 0 : never;
      last_arrival_next_[e] = -1;
    }
  }
  for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
  l.dynamic_rows().assign_rows(offsets_, senders_);
  ++l.rows_version;
  l.receiver.swap(receiver_), l.held.swap(held_), l.held_own.swap(held_own_), l.held_sent.swap(held_sent_);
  l.last_heard.swap(last_heard_), l.carried.swap(carried_), l.alive.swap(alive_);
  last_arrival_.swap(last_arrival_next_);
}

std::int64_t DiskExchange::find(const LinkState& l, std::int32_t to, std::int32_t from) const {
  const Graph& rows = l.graph();
  const auto row = rows.neighbours(to);
  const auto it = std::lower_bound(row.begin(), row.end(), from);
  return it != row.end() && *it == from ? rows.offsets()[static_cast<std::size_t>(to)] + (it - row.begin()) : -1;
}

void DiskExchange::hold(const History& h, LinkState& l, std::size_t e, std::int64_t sent) const {
  const std::size_t e_count = l.links();
  l.held_sent[e] = sent;
  const double* r = h.row(sent);
  const std::int32_t from = l.graph().neighbours()[e], to = l.receiver[e];
  for (std::int32_t c = 0; c < l.dimensions; ++c) {
    l.held[static_cast<std::size_t>(c) * e_count + e] = r[c * h.stride() + from];
    l.held_own[static_cast<std::size_t>(c) * e_count + e] = r[c * h.stride() + to];
  }
}

// this step's message on every pair in reach: blocked by the radio, lost, or put on its arrival
// step's list (the same draws, loss then jitter, as the general exchange)
void DiskExchange::send(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const NetworkDef& net = m.network;
  const std::uint64_t key = step_key(net.seed, static_cast<std::uint64_t>(k), stream_message);
  const double* row = h.row(k);
  const std::span<const std::int32_t> senders = l.graph().neighbours();
  std::int64_t sent = 0, lost = 0;
  for (std::size_t e = 0; e < l.links(); ++e) {
    const std::int32_t to = l.receiver[e], from = senders[e];
    if (!in_reach_[e]) continue;  // out of range: no message at all
    const bool carried = l.carried[e] != 0;
    ++sent;
    const std::uint64_t bits = mix_bits(key, pair_link(to, from, agents_));
    const bool dropped = net.loss_model == LossModel::bernoulli && loss_uniform(bits) < net.loss;
    if (dropped || !carried) {
      ++lost;
      if (!carried) ++l.messages_blocked;
      if (trace) trace->on_message({k, -1, from, to, row[from], false});
      continue;
    }
    const std::int64_t d = m.base_delay + jitter_steps(net, jitter_uniform(bits));
    std::int64_t arrival = k + d;
    if (net.delivery == Delivery::fifo) arrival = std::max(arrival, last_arrival_[e]);
    last_arrival_[e] = arrival;
    arrivals_[static_cast<std::size_t>(arrival % window_)].push_back({to, from, k, static_cast<std::int64_t>(e), l.rows_version});
  }
  l.messages_sent += sent;
  l.messages_lost += lost;
}

// what arrives at k; the receiver keeps the freshest. Two that land together: the older is traced
// as not used, as the general exchange does
void DiskExchange::deliver(const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  std::vector<InFlight>& due = arrivals_[static_cast<std::size_t>(k % window_)];
  for (const InFlight& f : due) {
    const std::int64_t found = f.version == l.rows_version ? f.link : find(l, f.to, f.from);
    if (found < 0) throw std::logic_error("disk exchange: a message arrived on a link it had dropped");  // merge() keeps them
    const auto e = static_cast<std::size_t>(found);
    l.last_heard[e] = k;
    if (f.sent >= l.held_sent[e]) hold(h, l, e, f.sent);
  }
  if (trace)
    for (const InFlight& f : due) {
      const auto e = static_cast<std::size_t>(f.version == l.rows_version ? f.link : find(l, f.to, f.from));
      trace->on_message({f.sent, k, f.from, f.to, h.row(f.sent)[f.from], l.held_sent[e] == f.sent});
    }
  due.clear();
}

// which links count (heard within link_timeout), and the age of what they hold
void DiskExchange::count(const NetworkDef& net, std::int64_t k, LinkState& l) {
  for (std::size_t e = 0; e < l.links(); ++e) {
    const bool alive = k - l.last_heard[e] <= net.link_timeout;
    l.alive[e] = alive ? 1 : 0;
    if (!alive) continue;
    const std::int64_t age = k - l.held_sent[e];
    l.age_total += age;
    l.age_peak = std::max(l.age_peak, age);
    ++l.link_steps;
  }
  l.up = l.alive.data();
  ++l.exchanges;
}

void DiskExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  merge(m, h, k, l);
  send(m, h, k, l, trace);
  deliver(h, k, l, trace);
  count(m.network, k, l);
}

}  // namespace

std::unique_ptr<LinkExchange> make_disk_exchange(const LinkModel& model) {
  return std::make_unique<DiskExchange>(model);
}

}  // namespace vipro::core::detail
