// The general exchange: every network (schedules, any jitter, any delay), a calendar of arrivals
// per link. The windowed exchange must give its bits (tests/core/test_network.cpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "../counter.hpp"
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

// One step k of the general exchange: each link on its own, the message of step k goes out, then
// whatever arrives at k comes in.
class GeneralStep {
 public:
  GeneralStep(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace,
              std::int64_t window, std::int32_t* calendar, std::int64_t* last_arrival, std::uint8_t* bad)
      : net_(m.network), base_delay_(m.base_delay), h_(h), k_(k), l_(l), trace_(trace), window_(window),
        k_slot_(k % window), row_slot_(k % h.slots()), from_(m.graph.neighbours().data()), to_(l.receiver.data()), links_(l.links()),
        calendar_(calendar), last_arrival_(last_arrival), bad_(bad),
        message_key_(step_key(m.network.seed, static_cast<std::uint64_t>(k), stream_message)),
        state_key_(step_key(m.network.seed, static_cast<std::uint64_t>(k), stream_state)) {}

  void run() {
    if (k_ == 0) start_unheard();
    l_.up = nullptr;  // the phase of the schedule in force at step k
    for (const NetworkDef::Phase& p : net_.schedule)
      if (p.step <= k_) l_.up = p.links.data();
    for (std::size_t e = 0; e < links_; ++e) {
      key_of(e);
      if (l_.up && !l_.up[e]) {
        down(e);
        continue;
      }
      send(e);
      deliver(e);
      const std::int64_t age = k_ - l_.held_sent[e];
      l_.age_sum[e] += age;
      l_.age_max[e] = std::max(l_.age_max[e], age);
    }
    ++l_.exchanges;
    l_.messages_sent += static_cast<std::int64_t>(links_) - down_here_ - unsent_here_;
    l_.messages_lost += lost_here_;
    if (net_.link_timeout >= 0) drop_silent();
  }

 private:
  // link_timeout: a link silent for longer than the timeout drops out of the receiver's sum (on
  // top of the schedule's links)
  void drop_silent() {
    for (std::size_t e = 0; e < links_; ++e)
      l_.alive[e] = (l_.up == nullptr || l_.up[e]) && k_ - l_.last_heard[e] <= net_.link_timeout ? 1 : 0;
    l_.up = l_.alive.data();
  }
  // the whole graph's index of link e (NetworkDef::link_keys), for its draws: the links come in
  // order, so the run in force only moves forward
  void key_of(std::size_t e) {
    const std::vector<LinkKeyRun>& runs = net_.link_keys;
    if (runs.empty()) {
      key_ = e;
      return;
    }
    while (run_ + 1 < runs.size() && runs[run_ + 1].first <= e) ++run_;
    key_ = runs[run_].key + (e - runs[run_].first);
  }
  // at step 0 a receiver counts x_j(0) from the neighbours its radio reaches; the others count
  // once heard (without a radio every link carries, and all count from the start)
  void start_unheard() {
    for (std::size_t e = 0; e < links_; ++e)
      if (!l_.carried[e]) l_.last_heard[e] = std::numeric_limits<std::int64_t>::min() / 4;
  }
  // row of step `sent` (sent >= k - H): ring slot by subtraction, no division. The history's ring
  // may hold one slot more than the calendar's H + 1 (consensus.cpp: when x(k+1) needs its own)
  const double* row_of(std::int64_t sent) const {
    if (sent < 0) return h_.initial();
    std::int64_t slot = row_slot_ - (k_ - sent);
    if (slot < 0) slot += h_.slots();
    return h_.slot_row(slot);
  }
  std::int32_t& calendar(std::size_t e, std::int64_t slot) const {
    return calendar_[e * static_cast<std::size_t>(window_) + static_cast<std::size_t>(slot)];
  }
  void tell(std::int64_t sent, std::int64_t arrival, std::size_t e, double value, bool used) const {
    if (trace_) trace_->on_message({sent, arrival, from_[e], to_[e], value, used});
  }
  // link e now holds the message sent at `sent`
  void hold(std::size_t e, std::int64_t sent) {
    l_.held_sent[e] = sent;
    const double* r = row_of(sent);
    for (std::int32_t c = 0; c < l_.dimensions; ++c) {
      l_.held[c * links_ + e] = r[c * h_.stride() + from_[e]];
      l_.held_own[c * links_ + e] = r[c * h_.stride() + to_[e]];
    }
  }
  // a broken link carries nothing; what was in flight still lands
  void down(std::size_t e) {
    std::int32_t& here = calendar(e, k_slot_);
    if (here >= 0) l_.last_heard[e] = k_;
    if (here >= 0 && here >= l_.held_sent[e]) hold(e, here);
    here = -1;
    ++l_.down[e];
    ++down_here_;
  }
  // whether the message sent now on link e is lost (the Gilbert–Elliott chain moves first)
  bool lost(std::size_t e, double u_loss) {
    if (!l_.loss_now.empty() && !std::isnan(l_.loss_now[e])) return u_loss < l_.loss_now[e];  // set during the run
    if (net_.loss_model == LossModel::bernoulli) return u_loss < (net_.link_loss.empty() ? net_.loss : net_.link_loss[e]);
    if (net_.loss_model != LossModel::gilbert_elliott) return false;
    const double flip = jitter_uniform(mix_bits(state_key_, key_));
    bad_[e] = bad_[e] ? (flip < net_.ge_bad_to_good ? 0 : 1) : (flip < net_.ge_good_to_bad ? 1 : 0);
    return u_loss < (bad_[e] ? net_.ge_loss_bad : net_.ge_loss_good);
  }
  // the message's delay: the link's base delay plus its jitter
  std::int64_t delay(std::size_t e, double u_jitter) const {
    const std::int64_t d = net_.link_delay.empty() ? base_delay_ : net_.link_delay[e];
    return d + jitter_steps(net_, u_jitter);
  }
  // the message of step k on link e: lost, or put in the calendar at its arrival step
  void send(std::size_t e) {
    const std::uint64_t bits = mix_bits(message_key_, key_);  // one draw decides loss and jitter (counter.hpp)
    const bool dropped = lost(e, loss_uniform(bits));     // the chain moves whatever the radio does
    if (l_.broadcasting && !l_.broadcasting[from_[e]]) {   // the sender is silent: no message at all
      ++l_.unsent[e];
      ++unsent_here_;
      return;
    }
    const bool blocked = l_.carried[e] == 0;
    if (dropped || blocked) {
      ++l_.lost[e];
      ++lost_here_;
      if (blocked) ++l_.messages_blocked;
      tell(k_, -1, e, h_.row(k_)[from_[e]], false);
      return;
    }
    std::int64_t arrival = k_ + delay(e, jitter_uniform(bits));
    if (net_.delivery == Delivery::fifo) arrival = std::max(arrival, last_arrival_[e]);
    last_arrival_[e] = arrival;
    std::int64_t slot_index = k_slot_ + (arrival - k_);
    if (slot_index >= window_) slot_index -= window_;
    std::int32_t& slot = calendar(e, slot_index);
    if (slot >= 0) tell(slot, arrival, e, row_of(slot)[from_[e]], false);  // two land on one step: the older is superseded
    slot = static_cast<std::int32_t>(k_);  // sends come in step order: this one is the freshest
  }
  // what arrives at k on link e; the receiver keeps it if it is fresher than what it holds
  void deliver(std::size_t e) {
    std::int32_t& here = calendar(e, k_slot_);
    if (here < 0) return;
    const std::int64_t sent = here;
    here = -1;
    l_.last_heard[e] = k_;
    const bool fresher = sent >= l_.held_sent[e];
    if (fresher) hold(e, sent);
    tell(sent, k_, e, row_of(sent)[from_[e]], fresher);
  }

  const NetworkDef& net_;
  std::int32_t base_delay_;
  const History& h_;
  std::int64_t k_;
  LinkState& l_;
  MessageObserver* trace_;
  std::int64_t window_, k_slot_, row_slot_;
  const std::int32_t *from_, *to_;
  std::size_t links_;
  std::int32_t* calendar_;
  std::int64_t* last_arrival_;
  std::uint8_t* bad_;
  std::uint64_t message_key_, state_key_;
  std::int64_t lost_here_ = 0, down_here_ = 0, unsent_here_ = 0;
  std::size_t run_ = 0;     // key_of's run
  std::uint64_t key_ = 0;   // the draws' key of the link in hand
};

void GeneralExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  GeneralStep(m, h, k, l, trace, window_, calendar_.data(), last_arrival_.data(), bad_.data()).run();
}

}  // namespace

std::unique_ptr<LinkExchange> make_general_exchange(const LinkModel& model) {
  return std::make_unique<GeneralExchange>(model);
}

}  // namespace vipro::core::detail
