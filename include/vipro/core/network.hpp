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
// The exchange that implements it is in link_network.hpp.

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "vipro/core/counter_rng.hpp"
#include "vipro/core/link_key.hpp"

namespace vipro::core {

enum class Jitter { none, uniform, geometric };
enum class Delivery { latest, fifo };
enum class LossModel { none, bernoulli, gilbert_elliott };

// A radio on the links ([network.radio]): whether a message reaches its receiver depends on where
// the two are when it is sent. core only carries the definition and asks a LinkGate
// (link_network.hpp) which messages get through; the simulation, which knows the positions,
// answers. Every condition below must hold:
//   distance <= range;
//   line_of_sight: the straight path crosses no obstacle (robots_block: nor another robot's
//     chassis, where the robots stand at the send step);
//   path loss (when `path_loss`): received power
//     Pr = tx_power_dbm - (path_loss_db_at_1m + 10 path_loss_exponent log10(d / 1 m) + X
//          + wall_attenuation_db · walls crossed),  X ~ N(0, shadowing_db²) per message,
//     at least sensitivity_dbm.
// These combine with the network's delays, jitter and losses: a message the radio carries may
// still be lost by them.
struct RadioDef {
  bool on = false;
  double range = 1e300;                // m
  bool line_of_sight = false;
  bool robots_block = false;           // line_of_sight: the other robots' chassis block too
  bool path_loss = false;
  double tx_power_dbm = 0.0;
  double path_loss_db_at_1m = 40.0;
  double path_loss_exponent = 2.5;
  double shadowing_db = 0.0;
  double sensitivity_dbm = -90.0;
  double wall_attenuation_db = 0.0;    // per obstacle the path crosses
};

// network.connectivity_every's default: every step for up to this many agents (where λ₂ is
// measured too, core::lambda2_max_agents), every 10 steps beyond (BM_SwarmProcess: a measurement
// of the mutual links and their components costs 0.6 of a disk swarm's step)
inline constexpr std::int32_t connectivity_dense_agents = 5000;
inline constexpr std::int64_t connectivity_sparse_every = 10;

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
  // switching topologies: from `step` on, the links whose mask entry is 1 exist (the graph is the
  // union of every phase's links); the first phase starts at step 0
  struct Phase {
    std::int64_t step = 0;
    std::vector<std::uint8_t> links;     // per CSR link of the union graph                  (E)
  };
  std::vector<Phase> schedule;
  RadioDef radio;
  // What a receiver does with a neighbour it has not heard from: keep using the last value received
  // (-1, the default), or, after link_timeout steps without any message arriving on the link, drop
  // the neighbour from its sum until one arrives again (the law over the neighbours it hears)
  std::int32_t link_timeout = -1;
  // with a radio or link_timeout: the steps between two measurements of the working links'
  // connectivity (components, λ₂; sim's link watch, not the core), k = 0, K and every multiple.
  // Default (scene key network.connectivity_every): every step up to connectivity_dense_agents,
  // every connectivity_sparse_every steps beyond, where a measurement costs as much as the step
  std::int64_t connectivity_every = 1;
  // topology "disk": the most links the receivers may hold at once (the scene's memory_limit_gib
  // sets it); a run whose agents gather until they hold more stops with core::LinkLimit
  std::int64_t max_links = std::numeric_limits<std::int64_t>::max();
  // set by the model from protocol.trigger: the sends follow the broadcasts (the general exchange)
  bool event_triggered = false;

  // true when a run needs the per-link machinery (otherwise: the uniform delay)
  // a link's loss may be changed during the run (ConsensusState::set_link_loss, the Python
  // Simulation's adjustable_loss): the per-link machinery runs even when every link is alike
  bool loss_adjustable = false;
  // the split run over MPI ranks (src/distributed): a rank's model holds only its block's links,
  // numbered from 0, while a message's draws are keyed by its link's index in the whole graph, so
  // that every rank draws what the single process draws (both fixed-graph exchanges read it; the
  // disk exchange keys by pair_link instead). The block's rows are each a run of the whole graph's
  // links; rows whose links follow each other in the whole graph share one run (an index block:
  // one run; a block of a reordered graph: about one per row). Empty: link e is keyed e.
  std::vector<LinkKeyRun> link_keys;

  bool active() const {
    return !link_delay.empty() || jitter != Jitter::none || loss_model != LossModel::none || !schedule.empty() ||
           radio.on || link_timeout >= 0 || loss_adjustable;
  }
  // the longest base delay of any link (base_delay for links without one of their own)
  std::int32_t longest_delay(std::int32_t base_delay) const {
    std::int32_t top = link_delay.empty() ? base_delay : 0;
    for (std::int32_t d : link_delay) top = d > top ? d : top;
    return top;
  }
  // H, the history depth: the oldest step a message can come from, k - H (the longest link delay
  // plus jitter_max); the uniform delay itself when the network is inactive
  std::int32_t history_depth(std::int32_t base_delay) const {
    if (!active()) return base_delay;
    return longest_delay(base_delay) + (jitter == Jitter::none ? 0 : jitter_max);
  }
  // the fewest and most steps a message may take: the links' base delays (base_delay for a network
  // without per-link delays), plus 0 .. jitter_max with jitter
  std::pair<std::int32_t, std::int32_t> delay_range(std::int32_t base_delay) const;
  // the delays in words for summaries and frames: "50", "15..24" (per-link), "+j5" with jitter
  std::string delay_label(std::int32_t base_delay) const;
  // stationary loss rate of the Gilbert–Elliott chain
  double ge_stationary_loss() const {
    const double bad = ge_good_to_bad / (ge_good_to_bad + ge_bad_to_good);
    return (1.0 - bad) * ge_loss_good + bad * ge_loss_bad;
  }
};

}  // namespace vipro::core
