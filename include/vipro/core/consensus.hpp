#pragma once
// The discrete-time consensus protocol with communication delays (docs/model.md).
//
// Model / state split as in MuJoCo: `Consensus` is immutable once built and validated; it picks
// the update law (protocol.hpp) and the history depth once. `ConsensusState` holds everything that
// changes and is advanced by `step(model, state)`, which allocates nothing. It is made of three
// parts with seams of their own: the delay history (history.hpp), the link network when links are
// not all alike (link_network.hpp), and the per-agent gains.
//
// While k - d < 0 every agent uses the initial state x(0) ("the robot agent assumes the initial
// state of its neighbour"). Each of the D state coordinates runs the same protocol. A second-order
// law keeps a velocity per coordinate as well: the history then holds 2D coordinate rows, x's D
// first and v's D after them, and whatever carries x (delays, exchanges, losses) carries v.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "vipro/core/gain.hpp"
#include "vipro/core/graph.hpp"
#include "vipro/core/history.hpp"
#include "vipro/core/link_network.hpp"
#include "vipro/core/network.hpp"
#include "vipro/core/protocol.hpp"
#include "vipro/core/protocol_def.hpp"

namespace vipro::core {

namespace detail {
class AgentGains;
class Broadcasts;
}

// event-triggered sending: what the agents broadcast (protocol.trigger = "event")
struct TriggerCounts {
  std::int64_t broadcasts = 0;     // steps 0..k, every agent's broadcasts (all N at step 0)
  std::int64_t messages = 0;       // a broadcast is a message on each of the sender's links
  std::int64_t intervals = 0;      // gaps between an agent's consecutive broadcasts
  std::int64_t interval_sum = 0, interval_max = 0;  // steps
};

struct ConsensusDef {
  Graph graph;                          // who hears whom, with weights a_ij
  std::int32_t delay = 50;              // d, steps, uniform over links, >= 0
  UpdateRule rule = UpdateRule::neighbor;
  GainDef gain;                         // a(k)
  std::int32_t dimensions = 1;          // D, state coordinates per agent: 1 or 2
  std::vector<double> initial;          // x(0), agent-major: initial[i * D + c]   (N*D)
  std::vector<double> initial_velocity; // second order: v(0), agent-major; empty: 0    (N*D)
  NetworkDef network;                   // per-link delays, jitter, loss; inactive: the uniform delay
  ProtocolDef protocol;                 // saturation, a leader (none: the law alone)
  LawFactory law;                       // a law of one's own (docs/extending.md); null: `rule`'s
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
  std::int32_t order() const { return def_.protocol.order(); }       // 1: x; 2: x and v
  std::int32_t state_rows() const { return dimensions() * order(); }  // coordinate rows per step
  std::int32_t delay() const { return def_.delay; }
  // H: the oldest step a message can come from, k - H (network.hpp's history_depth)
  std::int32_t history_depth() const { return history_depth_; }
  // x_c(0) for coordinate c, coordinate-major                                    (N)
  std::span<const double> initial(std::int32_t c) const;
  std::span<const double> initial() const {                                   // (D x N)
    return std::span<const double>(initial_by_coordinate_).first(def_.initial.size());
  }
  std::span<const double> initial_rows() const { return initial_by_coordinate_; }  // x(0), v(0)  (rows x N)
  double initial_disagreement() const { return initial_disagreement_; }  // δ(0)
  const Protocol& protocol() const { return *protocol_; }
  // the link network's view of the model (when the network is active)
  LinkModel link_model() const { return {def_.graph, def_.network, def_.delay, def_.rule == UpdateRule::full}; }
  // bytes the state's delay history takes (History::bytes for this model)
  std::int64_t history_bytes() const;
  // whether x(k+1) needs a row of its own: the law cannot write over the row it reads, or the
  // saturation compares x(k+1) with x(k), which an in-place law overwrites when H = 0
  bool spare_row() const { return !protocol_->writes_in_place() || def_.protocol.saturated(); }

 private:
  ConsensusDef def_;
  std::vector<double> initial_by_coordinate_;  // x(0) then, second order, v(0)   (rows x N)
  double initial_disagreement_ = 0.0;
  std::int32_t history_depth_ = 0;
  std::shared_ptr<const Protocol> protocol_;  // shared: the model is copied, the law never changes
};

// Largest per-coordinate spread max_i x_i - min_i x_i over D coordinates stored one after another.
double disagreement(std::span<const double> coordinate_major, std::int32_t agents,
                    std::int32_t dimensions);

// Everything that changes during a run.
class ConsensusState {
 public:
  // How a state runs, beyond the model: which link exchange (by default what exchange_kind()
  // picks; ExchangeKind::general forces the general one, so tests can hold the two against each
  // other) and who is told of every message's fate (null: nobody; not owned, must outlive the state).
  struct Options {
    std::optional<ExchangeKind> exchange = std::nullopt;
    MessageObserver* trace = nullptr;
    LinkGate* gate = nullptr;  // the radio: asked before every step's sends (null: every link carries)
  };
  // allocates the whole delay history once
  explicit ConsensusState(const Consensus& model) : ConsensusState(model, Options{}) {}
  ConsensusState(const Consensus& model, Options options);
  ConsensusState(const ConsensusState&) = delete;
  ConsensusState& operator=(const ConsensusState&) = delete;
  ConsensusState(ConsensusState&&) noexcept;
  ~ConsensusState();

  std::int64_t step() const { return step_; }                 // k
  std::span<const double> x(std::int32_t c) const;            // x_c(k)              (N)
  // x_c(k - d), x_c(0) while k < d: what every neighbour holds under the uniform delay (with
  // event-triggered sending, x̂_c(k - d), the values last broadcast). Under a per-link network each
  // link holds its own value: read links() (std::logic_error here)
  std::span<const double> delayed(std::int32_t c) const;
  double disagreement() const { return disagreement_; }       // δ(k)
  // second order: v_c(k) and, as delayed(), v_c(k - d)                               (N)
  std::span<const double> velocity(std::int32_t c) const;
  std::span<const double> delayed_velocity(std::int32_t c) const;
  // second order: the largest per-coordinate spread of the velocities (0 for first order)
  double velocity_disagreement() const;
  double gain() const { return gain_; }                       // a(k), used by the update k -> k+1
                                                              // (local, age: the mean over agents)
  std::span<const double> agent_gains() const;                // a_i(k) (local, age)    (N)
  bool finite() const { return finite_; }                     // false once a value is inf or NaN
  const History& history() const { return history_; }

  // the per-link network (when the model's network is active; null otherwise)
  const LinkState* links() const { return links_.get(); }
  ExchangeKind exchange_kind() const;                         // which implementation runs
  // event-triggered sending: the counts so far, and who broadcast at step k (empty without)
  std::optional<TriggerCounts> trigger_counts() const;
  std::span<const std::uint8_t> broadcast_now() const;
  std::int64_t messages_sent() const { return links_ ? links_->messages_sent : 0; }
  // the loss rate of link from -> to from the next step's message on (a model built with
  // network.loss_adjustable; std::invalid_argument for no such link or a rate outside [0, 1],
  // std::logic_error otherwise). Bernoulli: one draw per message, the same draw as before.
  void set_link_loss(std::int32_t from, std::int32_t to, double rate);
  std::int64_t messages_lost() const { return links_ ? links_->messages_lost : 0; }

  // Hooks for a run split over processes (src/distributed), where this state holds one block of
  // agents and a halo of other blocks' boundary agents. halo_row(k): row k of the history, to write
  // the halo agents' values received from their owners (k within the last H + 1 steps).
  // adopt_disagreement: δ(k) of the whole run, reduced over the blocks, and a(k) from it and the
  // whole run's δ(0), in place of this block's own.
  double* halo_row(std::int64_t k) { return history_.row(k); }
  void adopt_disagreement(const Consensus& model, double disagreement, double initial_disagreement) {
    disagreement_ = disagreement;
    gain_ = model.def().gain.at(disagreement, initial_disagreement);
  }
  // step_rows() and then, once every block's row is known to be finite, prepare_next(): what
  // step() does in one, split so that a block whose own row is finite does not send (and count)
  // the messages of a step at which another block diverged; the single process sends none then
  void prepare_next(const Consensus& model) {
    if (finite_) prepare(model);
  }

 private:
  friend void step(const Consensus& model, ConsensusState& state);
  friend void step_rows(const Consensus& model, ConsensusState& state);
  friend void step_plain(const Consensus& model, ConsensusState& state);
  friend void overwrite_current(const Consensus& model, ConsensusState& state, std::span<const double> values);
  // once row k is complete: the network's sends and deliveries of step k, then the per-agent gains
  // from what each agent holds at k (so observers of row k see a(k))
  void prepare(const Consensus& model);
  void update_gains(const Consensus& model);
  // once the step's rows are written: row k + 1 becomes x(k), with its δ (NaN when some row is
  // not finite) and the gain a(k + 1) from it
  void close_step(const Consensus& model, bool finite, double worst_spread);

  std::int64_t step_ = 0;
  std::int32_t positions_ = 1;  // D: the history's first D coordinate rows are x, any after them v
  double disagreement_ = 0.0;
  double gain_ = 0.0;
  bool finite_ = true;
  // the first-order law on the uniform delay alone: no per-link network, per-agent gains, events,
  // saturation or leader. Its step reads x(k) and x(k - d) and nothing else, and prepare() has
  // nothing to do (step_plain)
  bool plain_ = false;
  History history_;
  std::unique_ptr<LinkState> links_;         // per-link network; null under the uniform delay
  std::unique_ptr<LinkExchange> exchange_;
  std::unique_ptr<detail::AgentGains> gains_;  // local and age gains; null otherwise
  std::unique_ptr<detail::Broadcasts> broadcasts_;  // event-triggered sending; null otherwise
  MessageObserver* trace_ = nullptr;
  LinkGate* gate_ = nullptr;
};

// Replaces x(k) by measured values (feedback coupling: what the agents broadcast and use is where
// the robots really are), then recomputes δ(k) and a(k). `values` is coordinate-major (D x N); a
// second-order law keeps its velocities.
// Later steps hear these values after the delay, like any other row.
void overwrite_current(const Consensus& model, ConsensusState& state, std::span<const double> values);

// Advances x(k) to x(k+1), computing δ(k+1) in the same pass and then a(k+1).
// Once the state is not finite, the step does nothing more.
void step(const Consensus& model, ConsensusState& state);
// step() without the network's sends and deliveries of the new row (ConsensusState::prepare_next)
void step_rows(const Consensus& model, ConsensusState& state);
// step_rows() of a plain state (ConsensusState::plain_), which step() takes for one: the same
// arithmetic without assembling what such a state does not read. Exposed for the test that holds
// it against the general path (tests/core); a state that is not plain is a std::logic_error.
void step_plain(const Consensus& model, ConsensusState& state);

}  // namespace vipro::core
