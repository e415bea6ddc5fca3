#pragma once
// The link network: what each receiver holds of each neighbour when links are not all alike
// (network.hpp says what the model is), and the exchange that moves messages along the links.
//
// LinkState is what every exchange keeps and what the rest of vipro reads (the kernels, the gains,
// the frames, the metrics): per CSR link e (receiver-major), the value the receiver holds, the step
// it was sent at, and counters. LinkExchange is the seam: one step of sends and deliveries. Two
// implementations give the same bits (tested, counters included):
//   general:  a calendar of arrivals per link (H + 1 send steps); handles every network;
//   windowed: reads each message's fate when it can first arrive and keeps a link's next
//             jitter_max + 1 arrivals in one 64-bit word (src/core/exchange.hpp), 3.6-7x faster.
// exchange_kind() is the rule between them; it depends on the network alone, never on which
// outputs are asked for. A message trace is an observer that either implementation feeds.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vipro/core/graph.hpp"
#include "vipro/core/history.hpp"
#include "vipro/core/network.hpp"

namespace vipro::core {

// one message, for the trace: arrival is -1 when it was lost
struct MessageEvent {
  std::int64_t sent = 0;
  std::int64_t arrival = -1;
  std::int32_t from = 0, to = 0;
  double value = 0.0;  // coordinate 0
  bool used = true;    // false: arrived after a fresher one (latest) and was discarded
  // with a radio: where sender and receiver were at the send step (m)
  bool placed = false;
  double from_x = 0.0, from_y = 0.0, to_x = 0.0, to_y = 0.0;
};

// Receives every message's fate during the exchange (messages.csv is one).
class MessageObserver {
 public:
  virtual ~MessageObserver() = default;
  virtual void on_message(const MessageEvent& event) = 0;
};

// Decides, before the sends of each step, which links carry that step's message (the radio of
// network.hpp's RadioDef). Not owned by the state; must outlive it.
class LinkGate {
 public:
  virtual ~LinkGate() = default;
  // carried[e] = 1 where the message of step k on link e reaches its receiver, 0 where it does not;
  // history holds row k (the values being sent)
  virtual void carry(std::int64_t k, const History& history, std::span<std::uint8_t> carried) = 0;
};

struct LinkState {
  std::int32_t dimensions = 1;
  std::vector<std::int32_t> receiver;     // of each link; the sender is graph.neighbours()[e]   (E)
  std::vector<double> held;               // the value used, coordinate-major                (D x E)
  std::vector<double> held_own;           // the receiver's own value at that send step       (D x E)
  std::vector<std::int64_t> held_sent;    // the held value's send step                           (E)
  std::vector<std::int64_t> age_sum;      // Σ over steps of k - held_sent                        (E)
  std::vector<std::int64_t> age_max;      //                                                     (E)
  std::vector<std::int64_t> lost;         // messages lost                                        (E)
  std::vector<std::int64_t> down;         // steps the link did not exist (switching topologies)  (E)
  std::int64_t exchanges = 0;             // steps exchanged
  std::int64_t messages_sent = 0, messages_lost = 0;
  std::int64_t messages_blocked = 0;      // of the lost, those the radio did not carry
  const std::uint8_t* up = nullptr;       // the schedule's links at this step; null: all
  std::vector<std::uint8_t> carried;      // the radio's verdict for this step's messages (all 1 without) (E)
  std::vector<std::int64_t> last_heard;   // the step a message last arrived on the link (0 at first)   (E)
  std::vector<std::uint8_t> alive;        // link_timeout: the links the receiver still counts         (E)

  // every link starts out holding x_j(0)
  LinkState(const Graph& graph, const History& history);
  std::size_t links() const { return receiver.size(); }
  std::span<const double> held_values(std::int32_t c) const {
    return std::span<const double>(held).subspan(static_cast<std::size_t>(c) * links(), links());
  }
  std::int64_t link_sent(std::size_t e) const { return exchanges - down[e]; }
  // x(k) was replaced by measured values: links whose message of step k was delivered at once
  // (delay 0) hold the measured values
  void refresh_current(const Graph& graph, const History& history, std::int64_t k);
};

enum class ExchangeKind { general, windowed };

// the windowed exchange applies without a schedule, with jitter_max <= 7, and with Gilbert–Elliott
// loss only while every link delay is at most 63
ExchangeKind exchange_kind(const NetworkDef& network, std::int32_t base_delay);

// what an exchange needs of the model
struct LinkModel {
  const Graph& graph;
  const NetworkDef& network;
  std::int32_t base_delay;   // the delay of links without one of their own
  bool keep_own;             // the full law reads held_own
};

class LinkExchange {
 public:
  virtual ~LinkExchange() = default;
  virtual ExchangeKind kind() const = 0;
  // step k, once row k of the history is complete: the message of step k goes out on every link,
  // and whatever arrives at k comes in. model: the one the exchange was made for; trace: null, or
  // told of every message's fate.
  virtual void exchange(const LinkModel& model, const History& history, std::int64_t k, LinkState& links,
                        MessageObserver* trace) = 0;
};

// kind must be general, or what exchange_kind() gives (std::invalid_argument otherwise)
std::unique_ptr<LinkExchange> make_exchange(ExchangeKind kind, const LinkModel& model);

}  // namespace vipro::core
