#pragma once
// One run of a scene: the consensus loop, the robots (when [physics] is on), the online metrics,
// and the observers that record it.
//
// per consensus step k:   observers see row k  ->  consensus x(k) -> x(k+1)  ->  mapping to targets
//                         -> physics: substeps of (controller, wheel forces, Box2D)  ->  feedback
//                         coupling: x(k+1) replaced by the robots' measured positions

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "vipro/core/connectivity.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/metrics/verdict.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/robot.hpp"
#include "vipro/physics/world.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::sim {

// What the run has measured over rows 0..k, computed once a step by the Stepper: observers read it
// here instead of measuring it again. Valid during on_step only.
struct LiveMetrics {
  // δ(j) against τ for j = 0..k (never null): first_hit() and settled() so far. With a leader the
  // verdict judges the tracking error instead; this stays the agents' agreement, which frames show.
  const metrics::Tracker* agreement = nullptr;
  // with physics only: who is at its target or stuck so far
  const metrics::ArrivalTracker* arrival = nullptr;
  // with physics only: the robots' true positions in state units, coordinate-major (D x N), their
  // spread (what the physical verdict observes) and each robot's |pose - target| in m (N)
  std::span<const double> positions;
  double physical_disagreement = 0.0;
  std::span<const double> tracking;
};

// Row k of a run, as observers see it. consensus.step() == k; consensus.gain() is a(k), the gain of
// the update k -> k+1; consensus.disagreement() is δ(k). robots is empty without physics; with it,
// robots[i] is robot i at time k · period, with the target of x(k); targets maps states to targets
// with the formation slots as assigned now, and world has the navigator's routes.
struct StepView {
  const core::ConsensusState& consensus;
  std::span<const physics::RobotSample> robots;
  double time = 0.0;  // s of robot time: k · period
  const physics::TargetMap* targets = nullptr;  // with physics only
  const physics::World* world = nullptr;        // with physics only
  // with a radio or link_timeout: the graph of mutual working links at k (its lambda2 NaN on the
  // steps it is not computed)
  const core::Connectivity* connectivity = nullptr;
  LiveMetrics live;
};

// Sees every row k = 0, 1, ..., K of a run, in order. A diverging run stops at the last finite row.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const StepView& view) = 0;
  virtual void on_finish(const metrics::Summary& /*summary*/) {}
  // an observer that also wants every message's fate on a per-link network (messages.csv)
  virtual core::MessageObserver* messages() { return nullptr; }
};

// whether δ may wander without growing (sensing noise in feedback coupling, links that come and
// go, a leader's reference): see metrics::VerdictInputs::irregular
bool irregular(const scene::Model& model);

// τ of a run: tolerance times |mean x(0)|, δ(0) or 1 (the largest |mean| over coordinates)
double threshold(const scene::Model& model);

// What a step loop measured of the consensus, for its summary. The Stepper and the split run over
// MPI ranks (src/distributed) measure in their own ways but make their summaries here, so that a
// rule of the verdict, the drift or the run's end cannot differ between them.
struct ConsensusMeasures {
  const metrics::Tracker& tracker;
  const metrics::Envelope& envelope;
  double threshold = 0.0;                          // τ
  std::int64_t last_step = 0;                       // the step the run reached
  std::optional<std::int64_t> divergence_step;      // the first step that was not finite
  std::vector<double> initial_mean;                 // of x(0), per coordinate, summed in index order
  std::vector<double> final_mean;                   // of x(K), the same; unused when it diverged
  double final_disagreement = 0.0;                  // δ(K); unused when it diverged
  std::optional<double> leader_initial_error, leader_last_error;  // a leader's e(0), e(K): δ's part in the verdict
};
// The summary's consensus part: everything but physics, leader, trigger, velocities and network.
metrics::Summary consensus_summary(const scene::Model& model, const ConsensusMeasures& m);

// What a fixed graph's per-link network did (metrics.json "network", less the radio's and the
// link watch's parts), from its links' counters: the Stepper reads them from its LinkState, the
// split run gathers them from the ranks. The per-link spans are in the graph's CSR order, and
// given only for graphs of at most metrics' 1000 links.
struct FixedLinkCounts {
  std::int64_t links = 0;
  std::int64_t messages = 0, lost = 0;
  double age_total = 0.0;  // Σ over links, in CSR order, of each link's Σ of ages (as a double)
  std::int64_t max_age = 0;
  std::span<const std::int32_t> from = {}, to = {};
  std::span<const std::int64_t> age_sum = {}, age_max = {}, lost_per_link = {}, sent_per_link = {};
};
inline constexpr std::int64_t listed_links_max = 1000;
metrics::NetworkSummary fixed_link_summary(const FixedLinkCounts& c, std::int64_t steps_run);

// One run, a step at a time (what `run` loops over, and what the Python package's Simulation
// drives): built, it has shown row 0 to the observers; each advance() computes x(k+1), moves the
// robots a period, and shows row k+1. The model and the observers must outlive it.
class Stepper {
 public:
  explicit Stepper(const scene::Model& model, std::span<StepObserver* const> observers = {});
  Stepper(Stepper&&) noexcept;
  Stepper& operator=(Stepper&&) noexcept;
  ~Stepper();

  std::int64_t step() const;  // k, the row the observers saw last
  // true once k = model.steps or the state stopped being finite
  bool finished() const;
  // one step; false (and nothing done) once finished, or when this step made the state non-finite
  bool advance();
  const core::ConsensusState& state() const;
  std::span<const physics::RobotSample> robots() const;  // empty without physics
  const scene::Model& model() const;
  // replaces x(k) (coordinate-major, D x N), as feedback coupling does with the measured poses:
  // the agents use it now and their neighbours hear it after the delay
  void set_state(std::span<const double> values);
  // robot i moved to `pose`, at rest (what the robots' metrics and the next period start from)
  void place_robot(std::int32_t i, const physics::Pose& pose);
  // robot i driven to `target` (m) instead of where its state maps, until released with nullopt
  void hold_target(std::int32_t i, std::optional<physics::Vec2> target);
  // the loss rate of link from -> to from the next step on (a model with network.loss_adjustable:
  // core::ConsensusState::set_link_loss)
  void set_link_loss(std::int32_t from, std::int32_t to, double rate);
  // the summary of rows 0..k (the run so far)
  metrics::Summary summary() const;
  // the summary, and each observer's on_finish (once)
  metrics::Summary finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs model.steps consensus steps (fewer if the state diverges), with the robots when
// model.physics.enabled. Allocates everything up front, then nothing inside the loop.
metrics::Summary run(const scene::Model& model, std::span<StepObserver* const> observers = {});

}  // namespace vipro::sim
