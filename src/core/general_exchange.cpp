// The general exchange: every network (schedules, any jitter, any delay), a calendar of arrivals
// per link. The windowed exchange must give its bits (tests/core/test_network.cpp).
#include <algorithm>

#include "counter.hpp"
#include "link_exchanges.hpp"

namespace vipro::core::detail {

namespace {

class GeneralExchange final : public LinkExchange {
 public:
  explicit GeneralExchange(const LinkModel& m)
      : window_(static_cast<std::int64_t>(m.network.history_depth(m.base_delay)) + 1) {
    const auto e = static_cast<std::size_t>(m.graph.edge_count());
    calendar_.assign(e * static_cast<std::size_t>(window_), -1);  // link-major: a link's window on one or two lines
    last_arrival_.assign(e, 0);
    bad_.assign(e, 0);
  }
  ExchangeKind kind() const override { return ExchangeKind::general; }
  void exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& links, MessageObserver* trace) override;

 private:
  std::int64_t window_;                    // H + 1
  std::vector<std::int32_t> calendar_;     // send step arriving at t mod (H+1), -1 none   (E x (H+1))
  std::vector<std::int64_t> last_arrival_; // fifo                                          (E)
  std::vector<std::uint8_t> bad_;          // Gilbert–Elliott state                         (E)
};

void GeneralExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const NetworkDef& net = m.network;
  const std::int32_t* from = m.graph.neighbours().data();
  const std::int32_t* to = l.receiver.data();
  const auto e_count = l.links();
  const std::int64_t window = window_;
  const std::int64_t k_slot = k % window;
  const double* now = h.row(k);
  const std::int64_t stride = h.stride();
  // row of step `sent` (sent >= k - H): ring slot by subtraction, no division
  auto row_of = [&](std::int64_t sent) -> const double* {
    if (sent < 0) return h.initial();
    std::int64_t slot = k_slot - (k - sent);
    if (slot < 0) slot += window;
    return h.slot_row(slot);
  };
  const bool uniform_jitter = net.jitter == Jitter::uniform, geometric = net.jitter == Jitter::geometric;
  const double jitter_span = static_cast<double>(net.jitter_max + 1);
  std::int32_t* cal = calendar_.data();
  std::int64_t lost_here = 0, down_here = 0;
  auto tell = [&](std::int64_t sent, std::int64_t arrival, std::size_t e, double value, bool used) {
    if (trace) trace->on_message({sent, arrival, from[e], to[e], value, used});
  };

  // link e now holds the message sent at `sent`
  auto hold = [&](std::size_t e, std::int64_t sent) {
    l.held_sent[e] = sent;
    const double* r = row_of(sent);
    for (std::int32_t c = 0; c < l.dimensions; ++c) {
      l.held[c * e_count + e] = r[c * stride + from[e]];
      l.held_own[c * e_count + e] = r[c * stride + to[e]];
    }
  };
  // the phase of the schedule in force at step k
  l.up = nullptr;
  for (const NetworkDef::Phase& p : net.schedule)
    if (p.step <= k) l.up = p.links.data();
  // each link on its own: the message of step k goes out, then whatever arrives at k comes in
  for (std::size_t e = 0; e < e_count; ++e) {
    if (l.up && !l.up[e]) {  // a broken link carries nothing; what was in flight still lands
      std::int32_t& here = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(k_slot)];
      if (here >= 0 && here >= l.held_sent[e]) hold(e, here);
      here = -1;
      ++l.down[e];
      ++down_here;
      continue;
    }
    // one draw decides loss and jitter (counter.hpp)
    const std::uint64_t bits = mix_bits(step_key(net.seed, static_cast<std::uint64_t>(k), stream_message), e);
    const double u_jitter = jitter_uniform(bits);
    const double u_loss = loss_uniform(bits);
    bool lost = false;
    if (net.loss_model == LossModel::bernoulli) {
      const double p = net.link_loss.empty() ? net.loss : net.link_loss[e];
      lost = u_loss < p;
    } else if (net.loss_model == LossModel::gilbert_elliott) {
      const double flip = jitter_uniform(mix_bits(step_key(net.seed, static_cast<std::uint64_t>(k), stream_state), e));
      bad_[e] = bad_[e] ? (flip < net.ge_bad_to_good ? 0 : 1) : (flip < net.ge_good_to_bad ? 1 : 0);
      lost = u_loss < (bad_[e] ? net.ge_loss_bad : net.ge_loss_good);
    }
    if (lost) {
      ++l.lost[e];
      ++lost_here;
      tell(k, -1, e, now[from[e]], false);
    } else {
      std::int64_t d = net.link_delay.empty() ? m.base_delay : net.link_delay[e];
      if (uniform_jitter) {
        d += static_cast<std::int64_t>(u_jitter * jitter_span);
      } else if (geometric) {  // P(extra = m) ∝ (1-p) p^m, truncated at jitter_max
        double tail = net.jitter_p;
        std::int64_t extra = 0;
        while (extra < net.jitter_max && u_jitter < tail) ++extra, tail *= net.jitter_p;
        d += extra;
      }
      std::int64_t arrival = k + d;
      if (net.delivery == Delivery::fifo) arrival = std::max(arrival, last_arrival_[e]);
      last_arrival_[e] = arrival;
      std::int64_t slot_index = k_slot + (arrival - k);
      if (slot_index >= window) slot_index -= window;
      std::int32_t& slot = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(slot_index)];
      if (slot >= 0)  // two messages land on one step: the older one is superseded
        tell(slot, arrival, e, row_of(slot)[from[e]], false);
      slot = static_cast<std::int32_t>(k);  // sends come in step order: this one is the freshest
    }
    // deliveries of step k
    std::int32_t& here = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(k_slot)];
    if (here >= 0) {
      const std::int64_t sent = here;
      here = -1;
      const bool fresher = sent >= l.held_sent[e];
      if (fresher) hold(e, sent);
      tell(sent, k, e, row_of(sent)[from[e]], fresher);
    }
    const std::int64_t age = k - l.held_sent[e];
    l.age_sum[e] += age;
    l.age_max[e] = std::max(l.age_max[e], age);
  }
  ++l.exchanges;
  l.messages_sent += static_cast<std::int64_t>(e_count) - down_here;
  l.messages_lost += lost_here;
}

}  // namespace

std::unique_ptr<LinkExchange> make_general_exchange(const LinkModel& model) {
  return std::make_unique<GeneralExchange>(model);
}

}  // namespace vipro::core::detail
