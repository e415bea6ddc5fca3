#include "vipro/sim/simulation.hpp"

#include <cmath>
#include <limits>

namespace vipro::sim {

namespace {

std::vector<double> means(const core::Consensus& model, const core::ConsensusState* state) {
  std::vector<double> out;
  for (std::int32_t c = 0; c < model.dimensions(); ++c) {
    auto x = state ? state->x(c) : model.initial(c);
    double s = 0.0;
    for (double v : x) s += v;
    out.push_back(s / static_cast<double>(x.size()));
  }
  return out;
}

}  // namespace

metrics::Summary run(const scene::Model& model, std::span<StepObserver* const> observers) {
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
  double mean_abs = 0.0;
  for (double m : s.initial_mean) mean_abs = std::fmax(mean_abs, std::fabs(m));
  s.threshold = metrics::threshold(model.convergence, mean_abs, s.initial_disagreement);

  metrics::Tracker tracker(s.threshold);
  core::ConsensusState state(cons);
  for (;;) {
    tracker.observe(state.step(), state.disagreement());
    for (StepObserver* o : observers) o->on_step(state);
    if (state.step() == model.steps) break;
    core::step(cons, state);
    if (!state.finite()) {
      s.diverged = true;
      s.divergence_step = state.step();
      break;
    }
  }

  s.steps_run = s.diverged ? *s.divergence_step - 1 : state.step();
  s.convergence_step = tracker.first_hit();
  s.settling_step = s.diverged ? std::nullopt : tracker.settled();
  if (s.diverged) {
    s.final_disagreement = std::numeric_limits<double>::quiet_NaN();
  } else {
    s.final_disagreement = state.disagreement();
    s.consensus_value = means(cons, &state);
    for (std::size_t c = 0; c < s.consensus_value.size(); ++c)
      s.drift = std::fmax(s.drift, std::fabs(s.consensus_value[c] - s.initial_mean[c]));
  }
  for (StepObserver* o : observers) o->on_finish(s);
  return s;
}

}  // namespace vipro::sim
