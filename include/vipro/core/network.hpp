#pragma once
// What each agent holds of each neighbour when links are not all alike (issue: network realism).
//
// Every step k, each agent sends x(k) on each of its links. A message on link e (receiver i,
// sender j) may be lost; otherwise it arrives after base_e + jitter steps (at most max_delay).
// The receiver keeps, per link, the value of the message it uses:
//   latest: the freshest message received (a late, older one is discarded);
//   fifo:   messages are delivered in send order (a fresh one waits behind a slow older one).
// On loss the receiver keeps what it last received (x_j(0) until the first arrival), so the value
// used is always one that was really sent, and its age k - send step is known.
// All draws are counter-based (seed, link, step): the same run whatever the evaluation order.
//
// With equal delays, no jitter and no loss this is exactly the uniform delay (tested byte for byte),
// and the uniform case never goes through it.
//
// Two implementations, one result (tested bit for bit, counters included): the general loop keeps a
// calendar of arrivals per link (H + 1 send steps) and handles everything; the windowed exchange
// (src/core/exchange.hpp) reads each message's fate when it can first arrive and keeps a link's next
// jitter_max + 1 arrivals in one 64-bit word. The windowed one runs whenever the network has no
// trace and no schedule, jitter_max <= 7, and, with Gilbert–Elliott loss, no link delay above 63
// (ConsensusState::windowed_exchange() tells).

#include <cstdint>
#include <span>
#include <vector>

namespace vipro::core {

enum class Jitter { none, uniform, geometric };
enum class Delivery { latest, fifo };
enum class LossModel { none, bernoulli, gilbert_elliott };

struct NetworkDef {
  std::vector<std::int32_t> link_delay;  // base delay per CSR link (receiver-major); empty: uniform
  Jitter jitter = Jitter::none;
  std::int32_t jitter_max = 0;           // extra steps at most (uniform: 0..jitter_max)
  double jitter_p = 0.5;                 // geometric: P(one more step), truncated at jitter_max
  Delivery delivery = Delivery::latest;
  LossModel loss_model = LossModel::none;
  double loss = 0.0;                     // bernoulli: P(a message is lost)
  std::vector<double> link_loss;         // bernoulli per link (overrides `loss`); empty: none
  double ge_good_to_bad = 0.01;          // Gilbert–Elliott: P(good -> bad) per message
  double ge_bad_to_good = 0.2;           //                  P(bad -> good) per message
  double ge_loss_good = 0.0;             //                  loss rate in the good state
  double ge_loss_bad = 0.5;              //                  loss rate in the bad state
  std::uint64_t seed = 0;
  bool trace = false;                    // record every message (messages.csv)
  // switching topologies: from `step` on, the links whose mask entry is 1 exist (the graph is the
  // union of every phase's links); the first phase starts at step 0
  struct Phase {
    std::int64_t step = 0;
    std::vector<std::uint8_t> links;     // per CSR link of the union graph                  (E)
  };
  std::vector<Phase> schedule;

  // true when a run needs the per-link machinery (otherwise: the uniform delay)
  bool active() const {
    return !link_delay.empty() || jitter != Jitter::none || loss_model != LossModel::none || !schedule.empty();
  }
  // stationary loss rate of the Gilbert–Elliott chain
  double ge_stationary_loss() const {
    const double bad = ge_good_to_bad / (ge_good_to_bad + ge_bad_to_good);
    return (1.0 - bad) * ge_loss_good + bad * ge_loss_bad;
  }
};

// one message, for the trace: arrival is -1 when it was lost
struct MessageEvent {
  std::int64_t sent = 0;
  std::int64_t arrival = -1;
  std::int32_t from = 0, to = 0;
  double value = 0.0;  // coordinate 0
  bool used = true;    // false: arrived after a fresher one (latest) and was discarded
};

// counter-based draws from (seed, link, step, stream): 64 random bits, or a double in [0, 1)
std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t link, std::uint64_t step, std::uint64_t stream);
double counter_uniform(std::uint64_t seed, std::uint64_t link, std::uint64_t step, std::uint64_t stream);

}  // namespace vipro::core
