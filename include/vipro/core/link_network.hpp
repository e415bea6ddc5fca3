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
//             jitter_max + 1 arrivals in one 64-bit word (src/core/exchange/window_dispatch.hpp), 3.6-7x faster.
// exchange_kind() is the rule between them; it depends on the network alone, never on which
// outputs are asked for. A third, disk, serves topology "disk", whose links are not fixed: each
// step the radio says which pairs are in reach (LinkGate::reach), and the links a receiver holds
// are rewritten when those change (LinkState::dynamic). A message trace is an observer every
// implementation feeds.

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "vipro/core/graph.hpp"
#include "vipro/core/history.hpp"
#include "vipro/core/network.hpp"

namespace vipro::core {

// topology "disk": the receivers would hold more links than NetworkDef::max_links allows (the
// agents gathered within range of one another); the message says what to change
class LinkLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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

// topology "disk": a pair within the radio's range at a send step; carried: whether that step's
// message from `from` reaches `to` (line of sight, fading)
struct Reach {
  std::int32_t to = 0, from = 0;
  bool carried = false;
};

// Decides, before the sends of each step, which links carry that step's message (the radio of
// network.hpp's RadioDef). Not owned by the state; must outlive it.
class LinkGate {
 public:
  virtual ~LinkGate() = default;
  // carried[e] = 1 where the message of step k on link e reaches its receiver, 0 where it does not;
  // history holds row k (the values being sent)
  virtual void carry(std::int64_t k, const History& history, std::span<std::uint8_t> carried) = 0;
  // topology "disk": every pair within range at step k, sorted by receiver then sender
  virtual void reach(std::int64_t k, const History& history, std::vector<Reach>& pairs) = 0;
};

// topology "disk": the counter-based draws of the pair `from` -> `to` are keyed by this number, the
// pair's index in the receiver-major list of every ordered pair
inline std::uint64_t pair_link(std::int32_t to, std::int32_t from, std::int32_t agents) {
  return static_cast<std::uint64_t>(to) * static_cast<std::uint64_t>(agents - 1) + static_cast<std::uint64_t>(from) -
         (from > to ? 1u : 0u);
}

struct LinkState {
  std::int32_t dimensions = 1;
  std::vector<std::int32_t> receiver;     // of each link; the sender is graph.neighbours()[e]   (E)
  std::vector<double> held;               // the value used, coordinate-major                (D x E)
  std::vector<double> held_own;           // the receiver's own value at that send step       (D x E)
                                          // (a disk keeps it only under LinkModel::keep_own: else empty)
  std::vector<std::int64_t> held_sent;    // the held value's send step                           (E)
  std::vector<std::int64_t> age_sum;      // Σ over steps of k - held_sent                        (E)
  std::vector<std::int64_t> age_max;      //                                                     (E)
  std::vector<std::int64_t> lost;         // messages lost                                        (E)
  std::vector<std::int64_t> down;         // steps the link did not exist (switching topologies)  (E)
  std::vector<std::int64_t> unsent;       // steps its sender did not broadcast (event-triggered) (E)
  std::int64_t exchanges = 0;             // steps exchanged
  std::int64_t messages_sent = 0, messages_lost = 0;
  std::int64_t messages_blocked = 0;      // of the lost, those the radio did not carry
  const std::uint8_t* up = nullptr;       // the schedule's links at this step; null: all
  std::vector<std::uint8_t> carried;      // the radio's verdict for this step's messages (all 1 without) (E)
  // event-triggered sending: who broadcasts at this step (a link carries a message only from a
  // sender that does; the others send nothing, which is neither sent nor lost); null: everyone (N)
  const std::uint8_t* broadcasting = nullptr;
  // NetworkDef::loss_adjustable: each link's loss rate now, in place of the model's; NaN: the
  // model's (empty otherwise)                                                             (E)
  std::vector<double> loss_now;
  std::vector<std::int64_t> last_heard;   // the step a message last arrived on the link (0 at first)   (E)
  std::vector<std::uint8_t> alive;        // link_timeout: the links the receiver still counts         (E)

  // Topology "disk": the links come and go. They are the pairs the radio reaches at this step, or
  // with a message in flight, or heard within link_timeout + H steps; the exchange rewrites `rows`
  // and every per-link array above in a step where they change (E changes; rows_version counts
  // the rewrites), keeps no per-link counters (age_sum, age_max, lost, down stay empty) and sums
  // them instead. A link counts (alive) once a message has arrived on it, and until link_timeout
  // steps without one; at step 0 the pairs in reach count with x_j(0), as every link of a fixed
  // graph does.
  bool dynamic = false;
  std::vector<Reach> reach;               // this step's pairs in reach, from the gate
  std::int64_t age_total = 0;             // Σ over steps and counted links of k - held_sent
  std::int64_t link_steps = 0;            // Σ over steps of the links counted
  std::int64_t age_peak = 0;              // the largest of those ages
  std::int64_t rows_version = 0;          // counts the rewrites of the rows (a reader may cache by it)

  // every link starts out holding x_j(0); graph: the model's (kept by reference)
  LinkState(const Graph& graph, const History& history);
  std::size_t links() const { return receiver.size(); }
  // the links as CSR rows: the model's graph, or (dynamic) the links held now
  const Graph& graph() const { return dynamic ? rows_ : *graph_; }
  Graph& dynamic_rows() { return rows_; }
  std::span<const double> held_values(std::int32_t c) const {
    return std::span<const double>(held).subspan(static_cast<std::size_t>(c) * links(), links());
  }
  std::int64_t link_sent(std::size_t e) const { return exchanges - down[e] - unsent[e]; }
  // x(k) was replaced by measured values: links whose message of step k was delivered at once
  // (delay 0) hold the measured values
  void refresh_current(const History& history, std::int64_t k);

 private:
  const Graph* graph_;
  Graph rows_;
};

enum class ExchangeKind { general, windowed, disk };

// the windowed exchange applies without a schedule or link_timeout, with jitter_max <= 7, and with
// Gilbert–Elliott loss or a radio only while every link delay is at most 63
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

// kind must be general, or what exchange_kind() gives (std::invalid_argument otherwise); a disk
// graph always gets the disk exchange
std::unique_ptr<LinkExchange> make_exchange(ExchangeKind kind, const LinkModel& model);

}  // namespace vipro::core
