// The windowed exchange behind the LinkExchange seam: keeps the per-link words the kernels of
// exchange.cpp need and fills their parameters each step.
#include "counter.hpp"
#include "exchange.hpp"
#include "link_exchanges.hpp"

namespace vipro::core::detail {

namespace {

class WindowedExchange final : public LinkExchange {
 public:
  explicit WindowedExchange(const LinkModel& m) {
    const auto e = static_cast<std::size_t>(m.graph.edge_count());
    queue_.assign(e, 0);
    if (m.network.loss_model == LossModel::gilbert_elliott) chain_.assign(e, 0);  // every link starts good
    for (double p : m.network.link_loss) loss_threshold_.push_back(loss_threshold(p));
    if (m.network.jitter == Jitter::geometric)  // the general loop's tails: p, p*p, ... by products
      for (double tail = m.network.jitter_p; geometric_tail_.size() < static_cast<std::size_t>(m.network.jitter_max);
           tail *= m.network.jitter_p)
        geometric_tail_.push_back(tail);
  }
  ExchangeKind kind() const override { return ExchangeKind::windowed; }
  void exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& links, MessageObserver* trace) override;

 private:
  std::vector<std::uint64_t> queue_;     // the next jitter_max + 1 steps' arrivals, a byte each   (E)
  std::vector<std::uint64_t> chain_;     // Gilbert–Elliott: the last 64 states per link            (E)
  std::vector<double> loss_threshold_;   // per-link loss rate * 2^26                               (E)
  std::vector<double> geometric_tail_;   // geometric jitter: p^(m+1), m < jitter_max
};

void WindowedExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const NetworkDef& net = m.network;
  WindowStep p;
  p.seed = net.seed;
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
  const WindowLinks w{queue_.data(), l.held_sent.data(), l.held.data(), m.keep_own ? l.held_own.data() : nullptr,
                      l.age_sum.data(), l.age_max.data(), l.lost.data(), chain_.empty() ? nullptr : chain_.data()};
  l.messages_lost += trace ? window_exchange_traced(p, w, *trace) : window_exchange(window_best_isa(), p, w);
  l.messages_sent += static_cast<std::int64_t>(p.links);
  ++l.exchanges;
}

}  // namespace

std::unique_ptr<LinkExchange> make_windowed_exchange(const LinkModel& model) {
  return std::make_unique<WindowedExchange>(model);
}

}  // namespace vipro::core::detail
