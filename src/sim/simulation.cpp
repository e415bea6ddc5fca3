#include "vipro/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "stepper.hpp"

namespace vipro::sim {

using detail::means;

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

Stepper::Impl::Impl(const scene::Model& m, std::span<StepObserver* const> obs)
    : model(m), observers(obs.begin(), obs.end()), threshold(sim::threshold(m)), tracker(threshold),
      envelope(m.steps, m.consensus.def().network.history_depth(m.consensus.delay())),
      state(make_state()) {
  const core::Consensus& cons = model.consensus;
  if (cons.def().network.radio.on || cons.def().network.link_timeout >= 0) watch.emplace(model);
  if (cons.def().protocol.led()) {
    leader.emplace(cons, model.steps, threshold);
    agreement.emplace(threshold);
  }
  if (!robots && !watch)
    fixed_view.emplace(StepView{.consensus = state,
                                .robots = {},
                                .time = 0.0,
                                .targets = nullptr,
                                .world = nullptr,
                                .connectivity = nullptr,
                                .live = LiveMetrics{.agreement = &agreement_tracker(),
                                                    .arrival = nullptr,
                                                    .positions = {},
                                                    .physical_disagreement = 0.0,
                                                    .tracking = {}}});
  observe();
}

core::ConsensusState Stepper::Impl::make_state() {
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

void Stepper::Impl::observe() {
  // what the verdict judges: δ(k), or with a leader the tracking error e(k) (agreement is then
  // agreement with the reference; a moving one keeps δ at the lag, which is not instability)
  const double judged = leader ? leader->observe(state) : state.disagreement();
  tracker.observe(state.step(), judged);
  if (agreement) agreement->observe(state.step(), state.disagreement());
  note_settling_candidate(judged);
  envelope.observe(state.step(), judged);
  if (fixed_view) {
    for (StepObserver* o : observers) o->on_step(*fixed_view);
    return;
  }
  if (robots) robots->observe(state.step());
  const core::Connectivity* links = watch ? watch->observe(state.step(), *state.links()) : nullptr;
  LiveMetrics live = robots ? robots->live() : LiveMetrics{};
  live.agreement = &agreement_tracker();
  const StepView view{.consensus = state,
                      .robots = robots ? robots->samples() : std::span<const physics::RobotSample>{},
                      .time = robots ? static_cast<double>(state.step()) * model.physics.period : 0.0,
                      .targets = robots ? &robots->targets() : nullptr,
                      .world = robots ? &robots->world() : nullptr,
                      .connectivity = links,
                      .live = live};
  for (StepObserver* o : observers) o->on_step(view);
}

bool Stepper::Impl::advance() {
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

void Stepper::Impl::note_settling_candidate(double judged) {
  if (!(judged <= threshold)) {
    above_threshold = true;
    return;
  }
  if (!above_threshold) return;
  above_threshold = false;
  if (const auto t = state.trigger_counts()) messages_at_candidate = {state.step(), t->messages};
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
