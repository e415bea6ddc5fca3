// The windowed exchange behind the LinkExchange seam: keeps the per-link words the kernels of
// window_dispatch.cpp need and fills their parameters each step.
#include "../counter.hpp"
#include "window_dispatch.hpp"
#include "link_exchanges.hpp"

namespace vipro::core::detail {

namespace {

class WindowedExchange final : public LinkExchange {
 public:
  explicit WindowedExchange(const LinkModel& m) {
    const auto e = static_cast<std::size_t>(m.graph.edge_count());
    queue_.assign(e, 0);
    if (m.network.loss_model == LossModel::gilbert_elliott) chain_.assign(e, 0);  // every link starts good
    if (m.network.radio.on) blocked_.assign(e, 0);
    for (double p : m.network.link_loss) loss_threshold_.push_back(loss_threshold(p));
    if (m.network.jitter == Jitter::geometric)  // the general loop's tails: p, p*p, ... by products
      for (double tail = m.network.jitter_p; geometric_tail_.size() < static_cast<std::size_t>(m.network.jitter_max);
           tail *= m.network.jitter_p)
        geometric_tail_.push_back(tail);
  }
  ExchangeKind kind() const override { return ExchangeKind::windowed; }
  void exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& links, MessageObserver* trace) override;

 private:
  std::int64_t shift_verdicts(const std::vector<std::uint8_t>& carried);

  std::vector<std::uint64_t> queue_;     // the next jitter_max + 1 steps' arrivals, a byte each   (E)
  std::vector<std::uint64_t> chain_;     // Gilbert–Elliott: the last 64 states per link            (E)
  std::vector<std::uint64_t> blocked_;   // a radio: the last 64 verdicts per link, 1 not carried   (E)
  std::vector<double> loss_threshold_;   // per-link loss rate * 2^26                               (E)
  std::vector<double> geometric_tail_;   // geometric jitter: p^(m+1), m < jitter_max
};

void WindowedExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const NetworkDef& net = m.network;
  WindowStep p;
  p.seed = net.seed;
  p.key_runs = net.link_keys.data();
  p.key_run_count = net.link_keys.size();
  p.k = k;
  p.base = m.base_delay;
  p.link_delay = net.link_delay.empty() ? nullptr : net.link_delay.data();
  p.lossy = net.loss_model != LossModel::none;
  p.loss_threshold = loss_threshold(net.loss);
  p.link_threshold = loss_threshold_.empty() ? nullptr : loss_threshold_.data();
  p.jitter_span = net.jitter == Jitter::none ? 1 : net.jitter_max + 1;
  p.geometric_tail = net.jitter == Jitter::geometric ? geometric_tail_.data() : nullptr;
  p.gilbert = net.loss_model == LossModel::gilbert_elliott;
  p.good_to_bad = net.ge_good_to_bad;
  p.bad_to_good = net.ge_bad_to_good;
  p.threshold_good = loss_threshold(net.ge_loss_good);
  p.threshold_bad = loss_threshold(net.ge_loss_bad);
  p.fifo = net.delivery == Delivery::fifo;
  p.history = h.base();  // no spare row under a network: the rows never move
  p.row_size = h.row_size();
  p.window = h.slots();  // H + 1, or H + 2 when x(k+1) needs a slot of its own (consensus.cpp)
  p.dimensions = l.dimensions;
  p.stride = h.stride();
  p.links = l.links();
  p.from = m.graph.neighbours().data();
  p.to = l.receiver.data();
  if (!blocked_.empty()) l.messages_blocked += shift_verdicts(l.carried);
  const WindowLinks w{queue_.data(),   l.held_sent.data(), l.held.data(), m.keep_own ? l.held_own.data() : nullptr,
                      l.age_sum.data(), l.age_max.data(),   l.lost.data(), chain_.empty() ? nullptr : chain_.data(),
                      blocked_.empty() ? nullptr : blocked_.data()};
  l.messages_lost += trace ? window_exchange_traced(p, w, *trace) : window_exchange(best_isa(), p, w);
  l.messages_sent += static_cast<std::int64_t>(p.links);
  ++l.exchanges;
}

// the radio's verdicts of this step become bit 0 of each link's word; returns the messages it
// blocks (counted among the lost by the loop, as the general exchange does)
std::int64_t WindowedExchange::shift_verdicts(const std::vector<std::uint8_t>& carried) {
  std::int64_t blocked = 0;
  for (std::size_t e = 0; e < blocked_.size(); ++e) {
    const std::uint64_t not_carried = carried[e] ? 0 : 1;
    blocked_[e] = blocked_[e] << 1 | not_carried;
    blocked += static_cast<std::int64_t>(not_carried);
  }
  return blocked;
}

}  // namespace

std::unique_ptr<LinkExchange> make_windowed_exchange(const LinkModel& model) {
  return std::make_unique<WindowedExchange>(model);
}

}  // namespace vipro::core::detail
