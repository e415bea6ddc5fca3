#pragma once
// Whether and when the agents agreed (docs/model.md, "Agreement").
//
// δ(k) = max_i x_i(k) - min_i x_i(k); the threshold is τ = tolerance · reference. Two verdicts, both
// always reported, never one in place of the other:
//   first-hit (the paper's): the first k >= 1 with δ(k) <= τ;
//   settled:                 the smallest k with δ(j) <= τ for every j from k to the last step.
// With delays δ oscillates, so the two can lie thousands of steps apart.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/metrics/verdict.hpp"

namespace vipro::metrics {

enum class Reference {
  mean,      // |mean x(0)|, the paper's "0.1 % of the ideal consensus value"
  spread,    // δ(0), the initial disagreement
  absolute,  // 1: tolerance is the threshold itself, in state units
};

std::string_view to_string(Reference r);

struct ConvergenceDef {
  double tolerance = 0.001;             // fraction of the reference; >= 0 (paper: 0.1 %)
  Reference reference = Reference::mean;
};

// τ for a run whose initial state has the given largest |mean| over coordinates and spread δ(0)
double threshold(const ConvergenceDef& def, double initial_mean_abs, double initial_disagreement);

// Online first-hit and settled verdicts: feed δ(k) for k = 0, 1, 2, ... in order. O(1) memory.
class Tracker {
 public:
  explicit Tracker(double threshold) : threshold_(threshold) {}

  void observe(std::int64_t k, double disagreement) {
    last_ = k;
    if (disagreement <= threshold_) {
      if (!first_hit_ && k >= 1) first_hit_ = k;
    } else {
      last_above_ = k;  // NaN lands here too
    }
  }

  double threshold() const { return threshold_; }
  std::optional<std::int64_t> first_hit() const { return first_hit_; }
  std::optional<std::int64_t> settled() const {
    if (last_ < 0 || last_above_ == last_) return std::nullopt;
    return last_above_ + 1;
  }

 private:
  double threshold_;
  std::int64_t last_ = -1;        // last k observed
  std::int64_t last_above_ = -1;  // last k with δ(k) > τ
  std::optional<std::int64_t> first_hit_;
};

// What the robots did (metrics.json "physics"), when the physics runs.
struct PhysicalSummary {
  double threshold = 0.0;            // τ + 2 position_tolerance / scale, in state units
  std::optional<std::int64_t> convergence_step;  // first k >= 1 with the robots' spread <= threshold
  std::optional<std::int64_t> settling_step;
  double final_disagreement = 0.0;   // spread of the robots' positions in state units at the end
  double tracking_rms = 0.0;         // m, |robot - target| over robots and steps k >= 1
  double tracking_max = 0.0;         // m
  std::int64_t robot_contacts = 0;   // collisions begun between robots
  std::int64_t wall_contacts = 0;    // collisions begun with the arena walls
  double max_wheel_force = 0.0;      // N
  std::vector<double> path_length;   // m per robot
  // s per robot: the first row of the last stretch it spent at its target (its last [[robot]] goal),
  // to the end; none when it was not at its target at the end
  std::vector<std::optional<double>> arrival_time;
  // over the rows: the smallest centre distance between two robots (infinite for one robot), that
  // minus the chassis' bounding diameter, and the smallest centre distance to a wall or obstacle
  // minus the chassis' reach (sim/clearance.hpp)
  double min_robot_distance = 0.0, min_robot_clearance = 0.0, min_wall_clearance = 0.0;
  double robot_time = 0.0;           // s
  // where the robots ended (verdict.hpp, ArrivalTracker)
  PhysicalVerdict verdict = PhysicalVerdict::settled;
  double at_target = 0.0;            // m: a robot this close to its target is at it
  double stuck_time = 0.0;           // s without approaching its target that makes a robot stuck
  std::vector<std::int32_t> not_at_target, stuck;  // robot numbers; stuck: at the end of the run
  std::int64_t stuck_episodes = 0;                  // times a robot became stuck over the run (may recover)
  std::vector<double> final_distance;               // m per robot, to its target at the end
  // robots.controller = "navigate": what the navigator did (navigation/navigator.hpp)
  struct Navigation {
    std::int64_t plans = 0;         // paths planned
    std::int64_t failed_plans = 0;  // of them, with no free way (the robot then heads straight on)
    std::int64_t avoiding = 0;      // robot-periods in which ORCA overrode the go-to law
  };
  std::optional<Navigation> navigation;

  bool all_arrived() const {
    for (const auto& t : arrival_time)
      if (!t) return false;
    return true;
  }
  // the last robot's arrival; none when one never arrived
  std::optional<double> settling_time() const {
    double last = 0.0;
    for (const auto& t : arrival_time) {
      if (!t) return std::nullopt;
      last = std::fmax(last, *t);
    }
    return last;
  }
  // the smaller of the robots' and the walls' clearance, m
  double min_clearance() const { return std::fmin(min_robot_clearance, min_wall_clearance); }
};

// What a per-link network did (metrics.json "network"): the age of information the agents used
// and the messages lost. Per-link arrays only for graphs of at most 1000 links.
struct NetworkSummary {
  std::int64_t messages = 0, lost = 0;
  double loss_rate = 0.0;
  double mean_age = 0.0;       // steps, over links and steps
  std::int64_t max_age = 0;
  // per link, for up to 1000 fixed links (none on a disk): who to whom, and its figures
  struct Link {
    std::int32_t from = 0, to = 0;
    double mean_age = 0.0;     // steps, of the value the receiver used, over the run
    std::int64_t max_age = 0;
    double loss_rate = 0.0;    // of the messages sent on it
  };
  std::vector<Link> links;
  std::optional<std::int64_t> radio_blocked;          // with a radio: of the lost, those it did not carry
  // with a radio or link_timeout: the graph of mutual working links over the run
  // (core/connectivity.hpp), every network.connectivity_every steps; λ₂ at the measured steps
  // that are multiples of output.every (and of K/500)
  struct Connectivity {
    std::int64_t every = 1;                         // network.connectivity_every
    std::optional<double> min_lambda2;              // none computed: more than core::lambda2_max_agents
    std::int64_t lambda2_unresolved = 0;            // measurements whose Lanczos did not converge
    double connected_fraction = 0.0;                  // of the steps measured, those with one component
    std::optional<std::int64_t> first_disconnection;  // the first step measured with more than one
    std::int32_t max_components = 1;
  };
  std::optional<Connectivity> connectivity;
};

// [protocol] leader: how the others follow the reference. The tracking error e(k) is
// max_i |x_i(k) - r(k)|, the largest coordinate difference in 2-D.
struct LeaderSummary {
  std::int32_t agent = 0;
  std::optional<std::int64_t> first_within;  // the first step with e(k) <= τ
  double final_mean_error = 0.0;             // the mean of e(k) over the last 10 % of the steps run
  double max_error = 0.0;                    // after step 0
};

// [protocol] trigger = "event": what sending only on events saved
struct TriggerSummary {
  std::int64_t broadcasts = 0;        // over steps 0..K, all N at step 0
  std::int64_t messages = 0;          // broadcasts times the sender's links
  std::int64_t periodic_messages = 0; // what sending every step would have sent: (K + 1) E
  double saved_fraction = 0.0;        // 1 - messages / periodic_messages, over the whole run
  // up to the settling step S (none: the run did not settle): 1 - messages(0..S) / ((S + 1) E).
  // After settling the agents barely move and stop broadcasting, which sending every step does
  // not, so saved_fraction grows with the run's length; this one does not
  std::optional<std::int64_t> messages_until_settled;
  std::optional<double> saved_until_settled;
  double mean_interval = 0.0;         // steps between an agent's broadcasts (after step 0)
  std::int64_t max_interval = 0;
};

// protocol.law = "second-order": the velocities at the end (δ and the verdict judge the positions)
struct VelocitySummary {
  double final_spread = 0.0;            // largest per-coordinate max_i v_i - min_i v_i at K
  std::vector<double> final_mean;       // mean v(K) per coordinate                        (D)
};

// Why a run ended: it ran every step, its state stopped being finite, or it was stopped before its
// last step (a Python Simulation summarised, or finished, part-way)
enum class RunEnd { completed, diverged, stopped };
std::string_view to_string(RunEnd e);

// Everything metrics.json reports about the consensus of one run.
// a run split over MPI ranks (src/distributed, docs/distributed.md): its halo traffic
struct SplitSummary {
  int ranks = 1;
  std::int32_t batch = 1;          // steps of halo values per exchange
  std::int64_t exchanges = 0;      // halo exchanges over the run (every rank takes part in each)
  std::int64_t messages = 0;       // per exchange, over all ranks: one per neighbour rank
  std::int64_t bytes = 0;          // per exchange, over all ranks: the values those messages carry
  std::string partition = "index"; // the order the agents were cut into blocks along (network.partition)
  std::optional<std::int64_t> bandwidth;    // a fixed graph: the largest distance in that order of two linked agents
  std::optional<std::int64_t> halo_agents;  // a fixed graph: Σ over the ranks of the other blocks' agents each hears
};

struct Summary {
  std::string scene;
  std::int32_t agents = 0;
  std::int32_t dimensions = 1;
  // the fewest and most steps a message took to arrive: the links' base delays, plus the jitter;
  // one number when every message took the same (the uniform delay d)
  std::int32_t delay_min = 0;
  std::int32_t delay_max = 0;
  bool uniform_delay() const { return delay_min == delay_max; }
  std::int64_t steps = 0;          // steps requested
  std::int64_t steps_run = 0;      // steps completed (fewer when the state diverged)
  double tolerance = 0.0;
  Reference reference = Reference::mean;
  double threshold = 0.0;          // τ
  double initial_disagreement = 0.0;
  std::vector<double> initial_mean;     // mean x(0) per coordinate           (D)
  std::vector<double> consensus_value;  // mean of the final state per coordinate (D)
  double drift = 0.0;              // largest |mean x(K) - mean x(0)| over coordinates
  std::vector<double> coordinate_drift;  // |mean x_c(K) - mean x_c(0)| per coordinate (D)
  double final_disagreement = 0.0;
  std::optional<std::int64_t> convergence_step;  // first-hit
  std::optional<std::int64_t> settling_step;     // settled
  bool diverged = false;
  std::optional<std::int64_t> divergence_step;   // first k whose state was not finite
  RunEnd end = RunEnd::completed;
  Verdict verdict = Verdict::settled;            // verdict.hpp
  std::optional<double> growth_rate;             // per step, of δ's envelope at the end (inf: from 0)
  std::int64_t growth_window = 0;                // steps per window of that measurement

  std::optional<PhysicalSummary> physics;
  std::optional<NetworkSummary> network;
  std::optional<LeaderSummary> leader;
  std::optional<TriggerSummary> trigger;
  std::optional<VelocitySummary> velocities;
  std::optional<SplitSummary> split;  // over MPI ranks only

  bool converged() const { return convergence_step.has_value(); }
  bool settled() const { return settling_step.has_value(); }
};

// [expect]: any subset; checked by `vipro check` and reported by `vipro run`.
struct ExpectDef {
  std::optional<bool> converged;               // a first-hit exists
  std::optional<std::int64_t> within;          // first-hit step <= within
  std::optional<std::int64_t> later_than;      // first-hit step > later_than
  std::optional<bool> settled;                 // a settling step exists
  std::optional<std::int64_t> settled_within;  // settling step <= settled_within
  std::optional<bool> diverged;                // the state stopped being finite
  std::optional<Verdict> verdict;              // the run's verdict (an expected failure passes)
  std::optional<double> final_disagreement_below;  // δ(K) < this
  std::optional<double> max_drift;             // |mean x(K) - mean x(0)| <= this
  std::optional<double> consensus_value;       // |consensus value - this| <= consensus_tolerance
  double consensus_tolerance = 1e-9;
  // the robots (need physics.enabled): physical agreement, collisions, tracking
  std::optional<bool> physical_converged;      // the robots' spread hits the physical threshold
  std::optional<std::int64_t> physical_within; // ... by this step
  std::optional<bool> physical_settled;
  std::optional<std::int64_t> max_collisions;  // robot-robot plus robot-wall contacts <= this
  std::optional<std::int64_t> max_robot_contacts;  // robot-robot contacts <= this
  std::optional<std::int64_t> max_wall_contacts;   // robot-wall contacts <= this
  std::optional<bool> all_arrived;             // every robot at its target at the end (arrival_time)
  std::optional<double> min_clearance_above;   // m: min_clearance (robots and walls) above this
  std::optional<double> tracking_max_below;    // m: the largest |robot - target| below this
  std::optional<PhysicalVerdict> physical_verdict;  // where the robots ended
  // the communication graph (needs network.radio or network.link_timeout)
  std::optional<bool> stays_connected;         // one component at every step
  std::optional<double> min_lambda2_above;     // λ₂ above this at every step it was computed
  // a leader ([protocol] leader): the others' tracking error
  std::optional<std::int64_t> reference_within;     // e(k) <= τ first by this step
  std::optional<double> reference_error_below;      // its mean over the last 10 % below this
  // event-triggered sending ([protocol] trigger = "event")
  std::optional<double> saved_above;                // the fraction of messages saved above this
  std::string claim;                           // the claim in words, shown by `vipro check`

  bool needs_physics() const {
    return physical_converged || physical_within || physical_settled || max_collisions || tracking_max_below ||
           physical_verdict || max_robot_contacts || max_wall_contacts || all_arrived || min_clearance_above;
  }
};

struct Check {
  std::string key;       // "within"
  std::string expected;  // "first-hit <= 900"
  std::string actual;    // "first-hit 800"
  bool pass = false;     // it was checked and held
  bool checked = true;   // false: it could not be checked (physical expectations in a run without
                         // robots); such a check does not pass, and so neither does its run
};

std::vector<Check> evaluate(const ExpectDef& expect, const Summary& summary);

// A run judged against its scene's expectations: the one pass/fail that vipro run, check and sweep
// all report. It passes when every check holds and its verdict is not a failure (unstable,
// diverged), unless the scene expects that verdict (`[expect] verdict = "unstable"`; a divergence
// also by `[expect] diverged = true`). A check that could not be checked is no pass: the run
// does not pass then, though nothing failed (`unchecked`).
struct Judgement {
  std::vector<Check> checks;
  bool failed_unexpectedly = false;  // unstable or diverged, and not expected
  bool unchecked = false;            // some expectation could not be checked (physics off)
  bool failed = false;               // a check that ran did not hold, or failed_unexpectedly
  bool pass = true;                  // every expectation checked, and none failed
};
Judgement judge(const ExpectDef& expect, const Summary& summary);

std::string format_step(const std::optional<std::int64_t>& step);  // "800" or "none"

}  // namespace vipro::metrics
