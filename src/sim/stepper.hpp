#pragma once
// Internal to sim: everything one run holds between its steps (Stepper::Impl). The step loop is in
// simulation.cpp, the run's summary in summary.cpp.

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "link_watch.hpp"
#include "radio.hpp"
#include "reference_watch.hpp"
#include "robots.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::sim {

// Built in the order of its members: the robots before the state (the radio places the step-0
// messages by them), the radio, the state, the watches.
struct Stepper::Impl {
  Impl(const scene::Model& m, std::span<StepObserver* const> obs);

  core::ConsensusState make_state();
  // row k to the metrics and the observers
  void observe();
  bool advance();
  bool finished() const { return divergence_step.has_value() || state.step() >= model.steps; }
  // event-triggered sending: the messages sent up to each step that may turn out to be the settling
  // step (the first at or below τ after one above it; the tracker's settled() is the last of them)
  void note_settling_candidate(double judged);
  // the agents' agreement δ(k) against τ, as StepView::live shows it
  const metrics::Tracker& agreement_tracker() const { return agreement ? *agreement : tracker; }

  // the summary of rows 0..k (summary.cpp)
  metrics::Summary summary() const;

  const scene::Model& model;
  std::vector<StepObserver*> observers;
  double threshold;
  metrics::Tracker tracker;  // what the verdict judges: δ(k), or with a leader its tracking error
  std::optional<metrics::Tracker> agreement;  // with a leader only: δ(k), which `tracker` is otherwise
  metrics::Envelope envelope;
  std::optional<detail::Robots> robots;
  std::optional<Radio> radio;
  core::ConsensusState state;
  std::optional<LinkWatch> watch;
  std::optional<ReferenceWatch> leader;
  std::optional<std::int64_t> divergence_step;
  bool above_threshold = true;  // the last row judged was above τ (true before row 0: it may settle at 0)
  std::optional<std::pair<std::int64_t, std::int64_t>> messages_at_candidate;  // step, messages 0..step
  bool told = false;  // the observers have had on_finish
  // without robots or a link watch the view of every row is the same (the state, the agreement
  // tracker): made once, instead of once a step (observe())
  std::optional<StepView> fixed_view;
};

}  // namespace vipro::sim
