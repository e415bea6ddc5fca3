#include "vipro/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "link_watch.hpp"
#include "reference_watch.hpp"
#include "radio.hpp"
#include "robots.hpp"

namespace vipro::sim {

using detail::means;
using detail::Robots;

bool irregular(const scene::Model& model) {
  const core::NetworkDef& net = model.consensus.def().network;
  const bool noisy = model.physics.enabled && model.physics.coupling == physics::Coupling::feedback && model.physics.sensing.any();
  // a leader's reference is an input: its tracking error may rise to the lag a moving reference
  // keeps (from below, 0.24 % across the windows of the ramp example), which is not a growing mode
  return noisy || net.radio.on || net.link_timeout >= 0 || !net.schedule.empty() || model.consensus.def().protocol.led();
}

double threshold(const scene::Model& model) {
  double mean_abs = 0.0;
  for (double m : means(model.consensus, nullptr)) mean_abs = std::fmax(mean_abs, std::fabs(m));
  return metrics::threshold(model.convergence, mean_abs, model.consensus.initial_disagreement());
}

// Everything one run holds between its steps, in the order it is built: the robots before the
// state (the radio places the step-0 messages by them), the radio, the state, the watches.
struct Stepper::Impl {
  Impl(const scene::Model& m, std::span<StepObserver* const> obs)
      : model(m), observers(obs.begin(), obs.end()), threshold(sim::threshold(m)), tracker(threshold),
        envelope(m.steps, m.consensus.def().network.history_depth(m.consensus.delay())),
        state(make_state()) {
    const core::Consensus& cons = model.consensus;
    if (cons.def().network.radio.on || cons.def().network.link_timeout >= 0) watch.emplace(model);
    if (cons.def().protocol.led()) leader.emplace(cons, model.steps, threshold);
    observe();
  }

  core::ConsensusState make_state() {
    const core::Consensus& cons = model.consensus;
    core::ConsensusState::Options options;
    for (StepObserver* o : observers)  // the message trace: one observer at most (messages.csv)
      if (core::MessageObserver* m = o->messages()) options.trace = m;
    if (model.physics.enabled) robots.emplace(model, threshold);
    if (cons.def().network.radio.on) {
      radio.emplace(model, options.trace);
      if (robots) radio->watch(robots->samples());
      options.gate = &*radio;
      if (options.trace) options.trace = &*radio;  // it adds the positions, then passes each message on
    }
    return core::ConsensusState(cons, options);
  }

  // row k to the metrics and the observers
  void observe() {
    // what the verdict judges: δ(k), or with a leader the tracking error e(k) (agreement is then
    // agreement with the reference; a moving one keeps δ at the lag, which is not instability)
    const double judged = leader ? leader->observe(state) : state.disagreement();
    tracker.observe(state.step(), judged);
    note_settling_candidate(judged);
    envelope.observe(state.step(), judged);
    if (robots) robots->observe(state.step());
    const core::Connectivity* links = watch ? watch->observe(state.step(), *state.links()) : nullptr;
    const StepView view{state, robots ? robots->samples() : std::span<const physics::RobotSample>{},
                        robots ? static_cast<double>(state.step()) * model.physics.period : 0.0,
                        robots ? &robots->targets() : nullptr, robots ? &robots->world() : nullptr, links};
    for (StepObserver* o : observers) o->on_step(view);
  }

  bool advance() {
    if (finished()) return false;
    core::step(model.consensus, state);
    if (state.finite() && robots) robots->advance(state);
    if (!state.finite()) {  // the law, or in feedback coupling a non-finite measurement
      divergence_step = state.step();
      return false;
    }
    observe();
    return true;
  }

  bool finished() const { return divergence_step.has_value() || state.step() >= model.steps; }

  // event-triggered sending: the messages sent up to each step that may turn out to be the settling
  // step (the first at or below τ after one above it; the tracker's settled() is the last of them)
  void note_settling_candidate(double judged) {
    if (!(judged <= threshold)) {
      above_threshold = true;
      return;
    }
    if (!above_threshold) return;
    above_threshold = false;
    if (const auto t = state.trigger_counts()) messages_at_candidate = {state.step(), t->messages};
  }

  metrics::Summary summary() const;

  const scene::Model& model;
  std::vector<StepObserver*> observers;
  double threshold;
  metrics::Tracker tracker;
  metrics::Envelope envelope;
  std::optional<Robots> robots;
  std::optional<Radio> radio;
  core::ConsensusState state;
  std::optional<LinkWatch> watch;
  std::optional<ReferenceWatch> leader;
  std::optional<std::int64_t> divergence_step;
  bool above_threshold = true;  // the last row judged was above τ (true before row 0: it may settle at 0)
  std::optional<std::pair<std::int64_t, std::int64_t>> messages_at_candidate;  // step, messages 0..step
  bool told = false;  // the observers have had on_finish
};

metrics::Summary Stepper::Impl::summary() const {
  const core::Consensus& cons = model.consensus;
  metrics::Summary s;
  s.scene = model.name;
  s.agents = cons.agents();
  s.dimensions = cons.dimensions();
  s.delay = cons.delay();
  s.steps = model.steps;
  s.tolerance = model.convergence.tolerance;
  s.reference = model.convergence.reference;
  s.initial_disagreement = cons.initial_disagreement();
  s.initial_mean = means(cons, nullptr);
  s.threshold = threshold;
  s.diverged = divergence_step.has_value();
  s.divergence_step = divergence_step;
  s.steps_run = s.diverged ? *s.divergence_step - 1 : state.step();
  s.convergence_step = tracker.first_hit();
  s.settling_step = s.diverged ? std::nullopt : tracker.settled();
  if (s.diverged) {
    s.final_disagreement = std::numeric_limits<double>::quiet_NaN();
  } else {
    s.final_disagreement = state.disagreement();
    s.consensus_value = means(cons, &state);
    for (std::size_t c = 0; c < s.consensus_value.size(); ++c) {
      s.coordinate_drift.push_back(std::fabs(s.consensus_value[c] - s.initial_mean[c]));
      s.drift = std::fmax(s.drift, s.coordinate_drift.back());
    }
  }
  s.end = s.diverged ? metrics::RunEnd::diverged
          : state.step() < model.steps ? metrics::RunEnd::stopped
                                       : metrics::RunEnd::completed;
  s.growth_window = envelope.window();
  if (!s.diverged) s.growth_rate = envelope.growth_rate();
  double scale = std::fmax(s.initial_disagreement, s.threshold);
  for (double m : s.initial_mean) scale = std::fmax(scale, std::fabs(m));
  s.verdict = metrics::classify({.diverged = s.diverged,
                                 .first_hit = s.convergence_step.has_value(),
                                 .settled = s.settling_step.has_value(),
                                 .initial_disagreement = leader ? leader->initial_error() : s.initial_disagreement,
                                 .final_disagreement = leader ? leader->last_error() : s.final_disagreement,
                                 .scale = scale,
                                 .early = envelope.early(),
                                 .late = envelope.late(),
                                 .measured = envelope.window() > 0,
                                 .irregular = irregular(model)});
  if (robots) s.physics = robots->summary(s.end != metrics::RunEnd::completed);
  if (leader) s.leader = leader->summary();
  if (const auto t = state.trigger_counts()) {
    metrics::TriggerSummary ts;
    ts.broadcasts = t->broadcasts;
    ts.messages = t->messages;
    ts.periodic_messages = (state.step() + 1) * cons.graph().edge_count();
    ts.saved_fraction = ts.periodic_messages > 0 ? 1.0 - static_cast<double>(ts.messages) / static_cast<double>(ts.periodic_messages) : 0.0;
    ts.mean_interval = t->intervals > 0 ? static_cast<double>(t->interval_sum) / static_cast<double>(t->intervals) : 0.0;
    ts.max_interval = t->interval_max;
    if (s.settling_step && messages_at_candidate && messages_at_candidate->first == *s.settling_step) {
      const std::int64_t periodic = (*s.settling_step + 1) * cons.graph().edge_count();
      ts.messages_until_settled = messages_at_candidate->second;
      ts.saved_until_settled =
          periodic > 0 ? 1.0 - static_cast<double>(messages_at_candidate->second) / static_cast<double>(periodic) : 0.0;
    }
    s.trigger = ts;
  }
  if (cons.order() == 2) {
    metrics::VelocitySummary v;
    v.final_spread = state.velocity_disagreement();
    for (std::int32_t c = 0; c < cons.dimensions(); ++c) {
      const auto row = state.velocity(c);
      double sum = 0.0;
      for (double x : row) sum += x;
      v.final_mean.push_back(sum / static_cast<double>(row.size()));
    }
    s.velocities = std::move(v);
  }
  if (cons.def().network.active()) {
    metrics::NetworkSummary n;
    const core::LinkState& l = *state.links();
    n.messages = l.messages_sent;
    n.lost = l.messages_lost;
    n.loss_rate = n.messages > 0 ? static_cast<double>(n.lost) / static_cast<double>(n.messages) : 0.0;
    const double steps = static_cast<double>(std::max<std::int64_t>(1, s.steps_run));
    if (l.dynamic) {  // a disk: the age of what the counted links held, over every step
      n.max_age = l.age_peak;
      n.mean_age = l.link_steps == 0 ? 0.0 : static_cast<double>(l.age_total) / static_cast<double>(l.link_steps);
    } else {
      double total = 0.0;
      for (std::size_t e = 0; e < l.links(); ++e) {
        total += static_cast<double>(l.age_sum[e]);
        n.max_age = std::max(n.max_age, l.age_max[e]);
      }
      n.mean_age = l.links() == 0 ? 0.0 : total / (steps * static_cast<double>(l.links()));
    }
    if (cons.def().network.radio.on) n.radio_blocked = l.messages_blocked;
    if (watch) n.connectivity = watch->summary();
    if (!l.dynamic && l.links() <= 1000)  // a disk's links come and go: no figures per link
      for (std::size_t e = 0; e < l.links(); ++e) {
        const auto sent = l.link_sent(e);
        n.links.push_back({.from = cons.graph().neighbours()[e],
                           .to = l.receiver[e],
                           .mean_age = static_cast<double>(l.age_sum[e]) / steps,
                           .max_age = l.age_max[e],
                           .loss_rate = sent > 0 ? static_cast<double>(l.lost[e]) / static_cast<double>(sent) : 0.0});
      }
    s.network = n;
  }
  return s;
}

Stepper::Stepper(const scene::Model& model, std::span<StepObserver* const> observers)
    : impl_(std::make_unique<Impl>(model, observers)) {}
Stepper::Stepper(Stepper&&) noexcept = default;
Stepper& Stepper::operator=(Stepper&&) noexcept = default;
Stepper::~Stepper() = default;

std::int64_t Stepper::step() const { return impl_->state.step(); }
bool Stepper::finished() const { return impl_->finished(); }
bool Stepper::advance() { return impl_->advance(); }
const core::ConsensusState& Stepper::state() const { return impl_->state; }
std::span<const physics::RobotSample> Stepper::robots() const {
  return impl_->robots ? impl_->robots->samples() : std::span<const physics::RobotSample>{};
}
const scene::Model& Stepper::model() const { return impl_->model; }

namespace {

// a point Box2D can hold: finite, and within the scene's bound on coordinates (past it single
// precision loses centimetres; past 3.4e38 it is infinite, which Box2D asserts on)
bool within_plane(physics::Vec2 p) { return std::fabs(p.x) <= 1e6 && std::fabs(p.y) <= 1e6; }

}  // namespace

void Stepper::set_state(std::span<const double> values) {
  const core::Consensus& cons = impl_->model.consensus;
  const auto expected = static_cast<std::size_t>(cons.agents()) * static_cast<std::size_t>(cons.dimensions());
  if (values.size() != expected)
    throw std::invalid_argument("set_state: " + std::to_string(expected) + " values expected (agents x dimensions, "
                                "coordinate-major), got " + std::to_string(values.size()));
  for (std::size_t k = 0; k < values.size(); ++k)  // a NaN would pass every comparison of the metrics
    if (!std::isfinite(values[k]))
      throw std::invalid_argument("set_state: value " + std::to_string(k) + " (coordinate-major) is not a finite number");
  if (impl_->finished() && impl_->divergence_step) throw std::logic_error("set_state: the run has diverged");
  core::overwrite_current(cons, impl_->state, values);
}

void Stepper::place_robot(std::int32_t i, const physics::Pose& pose) {
  if (!impl_->robots) throw std::logic_error("place_robot: the scene has no robots (physics.enabled = false)");
  if (i < 0 || i >= impl_->model.consensus.agents()) throw std::invalid_argument("place_robot: no robot " + std::to_string(i));
  if (!within_plane({pose.x, pose.y}) || !std::isfinite(pose.theta))
    throw std::invalid_argument("place_robot: x and y must be finite and within ±1e6 m, theta finite");
  impl_->robots->world().place(i, pose);
}

void Stepper::hold_target(std::int32_t i, std::optional<physics::Vec2> target) {
  if (!impl_->robots) throw std::logic_error("hold_target: the scene has no robots (physics.enabled = false)");
  if (i < 0 || i >= impl_->model.consensus.agents()) throw std::invalid_argument("hold_target: no robot " + std::to_string(i));
  if (target && !within_plane(*target))
    throw std::invalid_argument("hold_target: the target's x and y must be finite and within ±1e6 m");
  impl_->robots->hold_target(i, target);
}

void Stepper::set_link_loss(std::int32_t from, std::int32_t to, double rate) {
  impl_->state.set_link_loss(from, to, rate);
}

metrics::Summary Stepper::summary() const { return impl_->summary(); }

metrics::Summary Stepper::finish() {
  metrics::Summary s = impl_->summary();
  if (!impl_->told)
    for (StepObserver* o : impl_->observers) o->on_finish(s);
  impl_->told = true;
  return s;
}

metrics::Summary run(const scene::Model& model, std::span<StepObserver* const> observers) {
  Stepper run(model, observers);
  while (run.advance()) {
  }
  return run.finish();
}


}  // namespace vipro::sim
