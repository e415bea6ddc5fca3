#pragma once
// The discrete-time consensus protocol with a uniform communication delay (DESIGN.md §1).
//
//   neighbor rule (the paper's):  x_i(k+1) = x_i(k) + a(k) Σ_j a_ij (x_j(k-d) - x_i(k))
//   full rule (classic variant):  x_i(k+1) = x_i(k) + a(k) Σ_j a_ij (x_j(k-d) - x_i(k-d))
//
// While k - d < 0 every agent uses the initial state x(0) ("the robot agent assumes the initial
// state of its neighbour"). Each of the D state coordinates runs the same protocol.
//
// Model / state split as in MuJoCo: `Consensus` is immutable once built and validated;
// `ConsensusState` holds everything that changes and is advanced by `step(model, state)`, which
// allocates nothing.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "vipro/core/gain.hpp"
#include "vipro/core/graph.hpp"
#include "vipro/core/network.hpp"

namespace vipro::core {

enum class UpdateRule { neighbor, full };

struct ConsensusDef {
  Graph graph;                          // who hears whom, with weights a_ij
  std::int32_t delay = 50;              // d, steps, uniform over links, >= 0
  UpdateRule rule = UpdateRule::neighbor;
  GainDef gain;                         // a(k)
  std::int32_t dimensions = 1;          // D, state coordinates per agent: 1 or 2
  std::vector<double> initial;          // x(0), agent-major: initial[i * D + c]   (N*D)
  NetworkDef network;                   // per-link delays, jitter, loss; inactive: the uniform delay
};

// The immutable model. Construction validates the definition once (std::invalid_argument).
class Consensus {
 public:
  static constexpr std::int32_t max_dimensions = 2;

  explicit Consensus(ConsensusDef def);

  const ConsensusDef& def() const { return def_; }
  const Graph& graph() const { return def_.graph; }
  std::int32_t agents() const { return def_.graph.agents(); }
  std::int32_t dimensions() const { return def_.dimensions; }
  std::int32_t delay() const { return def_.delay; }
  // the oldest step a message can come from: max link delay + jitter_max (= delay when uniform)
  std::int32_t history_delay() const { return history_delay_; }
  // x_c(0) for coordinate c, coordinate-major                                    (N)
  std::span<const double> initial(std::int32_t c) const;
  double initial_disagreement() const { return initial_disagreement_; }  // δ(0)
  // bytes the state's delay history takes: H + 1 rows of N*D doubles (H + 2 without a per-link
  // network when the graph's kernel cannot write in place: every graph but the ring, or with
  // local or age gains)
  std::int64_t history_bytes() const;

 private:
  ConsensusDef def_;
  std::vector<double> initial_by_coordinate_;  // (D x N)
  double initial_disagreement_ = 0.0;
  std::int32_t history_delay_ = 0;
};

// Largest per-coordinate spread max_i x_i - min_i x_i over D coordinates stored one after another.
double disagreement(std::span<const double> coordinate_major, std::int32_t agents,
                    std::int32_t dimensions);

// Everything that changes during a run.
class ConsensusState {
 public:
  explicit ConsensusState(const Consensus& model);  // allocates the whole delay history once
  ConsensusState(const ConsensusState&) = delete;  // ring_ points into history_
  ConsensusState& operator=(const ConsensusState&) = delete;
  ConsensusState(ConsensusState&&) = default;  // vector moves keep the buffers

  std::int64_t step() const { return step_; }                 // k
  std::span<const double> x(std::int32_t c) const;            // x_c(k)              (N)
  std::span<const double> delayed(std::int32_t c) const;      // x_c(k - d), x_c(0) while k < d
  double disagreement() const { return disagreement_; }       // δ(k)
  double gain() const { return gain_; }                       // a(k), used by the update k -> k+1
                                                              // (local, age: the mean over agents)
  std::span<const double> agent_gains() const { return gains_; }  // a_i(k) (local, age)    (N)
  bool finite() const { return finite_; }                     // false once a value is inf or NaN

  // per-link network (when the model's network is active)
  bool windowed_exchange() const { return windowed_; }  // the fast implementation (network.hpp)
  std::int64_t messages_sent() const { return sent_; }
  std::int64_t messages_lost() const { return lost_; }
  std::span<const MessageEvent> events() const { return events_; }  // this step's, when tracing
  std::span<const std::int64_t> age_sum() const { return age_sum_; } // per link, over steps   (E)
  std::span<const std::int64_t> age_max() const { return age_max_; } // per link              (E)
  std::int64_t link_sent(std::size_t e) const { return exchanges_ - link_down_[e]; }
  std::span<const std::int64_t> link_lost() const { return link_lost_; }

 private:
  friend void step(const Consensus& model, ConsensusState& state);
  friend void overwrite_current(const Consensus& model, ConsensusState& state, std::span<const double> values);
  const double* row(std::int64_t k) const;
  double* row(std::int64_t k);

  std::int32_t agents_ = 0;
  std::int32_t dimensions_ = 1;
  std::int32_t delay_ = 0;
  std::int64_t step_ = 0;
  double disagreement_ = 0.0;
  double gain_ = 0.0;
  bool finite_ = true;
  // A row holds D coordinate blocks of `stride_` doubles (N rounded up to a 64-byte line, plus
  // row_padding), each block starting on a line: the kernels load whole aligned vectors.
  static constexpr std::int64_t row_padding = 8;
  std::int64_t stride_ = 0;
  std::vector<double> history_;  // storage of every row below, plus alignment slack
  std::vector<double*> ring_;    // row k of the history is ring_[k mod (d + 1)]           (d + 1)
  double* spare_ = nullptr;      // where x(k+1) is written when the kernel cannot work in place
  double* initial_ = nullptr;    // x(0), kept apart from the ring
  // once row k is complete: the network's sends and deliveries of step k, then the per-agent
  // gains from what each agent holds at k (so observers of row k see a(k))
  void prepare(const Consensus& model);
  void exchange(const Consensus& model);
  void exchange_windowed(const Consensus& model);  // the common case (src/core/exchange.hpp)
  bool windowed_ = false;               // the model's network fits the windowed exchange
  void compute_gains(const Consensus& model);
  std::vector<double> gains_;           // a_i(k), local and age gains                     (N)
  std::vector<double> initial_spread_;  // s_i(0)                                           (N)
  std::vector<double> seen_spread_;     // s_i(k)                                           (N)
  // network state, per CSR link e (receiver-major)                                        (E ...)
  std::vector<double> held_;            // the value used, coordinate-major               (D x E)
  std::vector<double> held_own_;        // the receiver's own value at that send step      (D x E)
  std::vector<std::int64_t> held_sent_; // its send step
  std::vector<std::int32_t> calendar_;  // general: send step arriving at t mod (H+1), -1 none (E x (H+1))
  std::vector<std::int64_t> last_arrival_;  // general, fifo
  std::vector<std::uint64_t> queue_;    // windowed: the next jitter_max + 1 steps' arrivals
  std::vector<std::uint64_t> chain_;    // windowed, Gilbert–Elliott: the last 64 states per link
  std::vector<double> loss_threshold_;  // windowed: per-link loss rate * 2^26
  std::vector<double> geometric_tail_;  // windowed, geometric jitter: p^(m+1), m < jitter_max
  std::vector<std::uint8_t> bad_;       // general, Gilbert–Elliott state
  std::vector<std::int32_t> receiver_;  // receiver of each link
  std::vector<std::int64_t> age_sum_;
  std::vector<std::int64_t> age_max_, link_down_, link_lost_;  // link_down_: steps a link was down
  std::int64_t exchanges_ = 0;          // steps exchanged
  std::vector<MessageEvent> events_;
  const std::uint8_t* link_up_ = nullptr;  // the schedule's links at this step; null: all
  std::int64_t sent_ = 0, lost_ = 0;
};

// Replaces x(k) by measured values (feedback coupling: what the agents broadcast and use is where
// the robots really are), then recomputes δ(k) and a(k). `values` is coordinate-major (D x N).
// Later steps hear these values after the delay, like any other row.
void overwrite_current(const Consensus& model, ConsensusState& state, std::span<const double> values);

// Advances x(k) to x(k+1), computing δ(k+1) in the same pass and then a(k+1).
// Once the state is not finite, the step does nothing more.
void step(const Consensus& model, ConsensusState& state);

}  // namespace vipro::core
