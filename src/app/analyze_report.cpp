// The numbers of `vipro analyze`, in the order they are computed; the words are analyze_format.cpp's.
#include <tuple>
#include <cmath>

#include "analyze_report.hpp"
#include "commands.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::app {

namespace {

// the measured run asks the stop check every 256 steps: from Python (analyze_json) it is the only
// way a Ctrl-C reaches a run of 10^9 steps
class StopBetweenSteps final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView& v) override {
    if (v.consensus.step() % 256 == 0) stop::throw_if_requested();
  }
};

// what the linear analysis leaves out of the scene, in words
std::vector<std::string> ignored_by_analysis(const scene::Model& m) {
  const core::ConsensusDef& def = m.consensus.def();
  const core::NetworkDef& net = def.network;
  std::vector<std::string> out;
  if (def.gain.mode != core::GainMode::constant)
    out.push_back("the " + std::string(core::to_string(def.gain.mode)) +
                  " gain (not linear: analysed at the constant gains a = min and a = max)");
  if (net.loss_model != core::LossModel::none)
    out.push_back("message loss (" + describe_loss(m) + "): the analysis assumes every message arrives");
  if (net.jitter != core::Jitter::none)
    out.push_back("delay jitter (up to " + std::to_string(net.jitter_max) + " extra steps): analysed at the base delays");
  if (!net.schedule.empty())
    out.push_back("switching links (network.schedule): analysed on the union of every phase's links");
  if (def.protocol.saturated())
    out.push_back("the saturation (protocol.max_step, not linear): analysed without it");
  if (def.protocol.event_triggered())
    out.push_back("event-triggered sending (protocol.trigger): analysed as if every agent sent every step");
  if (def.protocol.led())
    out.push_back("the leader (protocol.leader): analysed as if it ran the law with the others");
  if (net.radio.on)
    out.push_back("the radio ([network.radio]): analysed as if every message were in reach");
  if (net.link_timeout >= 0)
    out.push_back("silent neighbours dropping out (network.link_timeout): analysed as if every neighbour always counted");
  return out;
}

// ρ and the slowest mode at gain a; with predict, the settling step from the initial state too
GainReport at_gain(const scene::Model& m, const analysis::LinearModel& linear, const analysis::Spectrum& spec,
                   double a, bool predict, const std::function<void(const std::string&)>& stage) {
  stage("ρ and the slowest mode at a = " + report_number(a));
  GainReport g;
  g.gain = a;
  g.radius = analysis::spectral_radius(linear, spec, a);
  const double tau = sim::threshold(m);
  g.predicted_steps = analysis::predicted_steps(g.radius.rho, m.consensus.initial_disagreement(), tau);
  g.slowest_mode = analysis::slowest_mode(linear, a, spec).description;
  if (!predict) return g;
  stage("the settling step from the initial state's modes");
  g.settling = analysis::predict_settling(linear, spec, a, m.consensus.initial(), m.consensus.dimensions(), tau);
  return g;
}

}  // namespace

AnalyzeReport analyse(const scene::Model& m, const std::function<void(const std::string&)>& stage) {
  AnalyzeReport r;
  const core::Graph& g = m.consensus.graph();
  const core::UpdateRule rule = m.consensus.def().rule;
  const std::int32_t d = m.consensus.delay();
  const core::GainDef& gain = m.consensus.def().gain;
  r.scene = m.name;
  r.network = describe_network(m);
  r.agents = m.consensus.agents();
  r.topology = m.topology_label;
  r.neighbor = rule == core::UpdateRule::neighbor;
  r.delay = d;
  std::tie(r.delay_min, r.delay_max) = m.consensus.def().network.delay_range(d);
  r.spectrum = analysis::laplacian_spectrum(g);
  const analysis::Spectrum& spec = r.spectrum;
  const analysis::LinearModel linear{&g, rule, d, m.consensus.def().network.link_delay};
  r.per_link_delays = !linear.link_delay.empty();
  r.threshold = sim::threshold(m);
  r.initial_disagreement = m.consensus.initial_disagreement();
  stage("the run itself (" + std::to_string(m.steps) + " steps)");
  StopBetweenSteps stop_check;  // vipro.analyze's Ctrl-C (the command line ends at once)
  sim::StepObserver* observers[] = {&stop_check};
  const metrics::Summary measured = sim::run(m, observers);
  r.convergence_step = measured.convergence_step;
  r.settling_step = measured.settling_step;
  r.verdict = measured.verdict;
  r.ignored = ignored_by_analysis(m);

  r.closed_form = rule == core::UpdateRule::full && spec.symmetric && !r.per_link_delays;
  r.convexity = analysis::convexity_bound(g);
  r.search_upper = r.neighbor ? r.convexity
                              : (r.closed_form ? analysis::critical_gain_full(spec.lambda_max, d) : r.convexity);
  stage("the best constant gain (80 gains, then a golden-section search)");
  r.best = analysis::best_constant_gain(linear, spec, r.search_upper);
  stage("the stability limit (bisection on ρ = 1)");
  if (r.closed_form) r.limit.gain = analysis::critical_gain_full(spec.lambda_max, d), r.limit.method = "closed form";
  else if (r.best.radius.rho < 1.0) r.limit = analysis::critical_gain(linear, spec, r.best.gain);
  else r.limit.resolved = !std::isnan(r.best.radius.rho);  // no stable gain to start from

  if (gain.mode == core::GainMode::constant) {
    r.constant = at_gain(m, linear, spec, gain.value, true, stage);
  } else {
    r.at_max = at_gain(m, linear, spec, gain.max, false, stage);
    r.at_min = at_gain(m, linear, spec, gain.min, false, stage);
  }
  r.best_predicted_steps = analysis::predicted_steps(r.best.radius.rho, r.initial_disagreement, r.threshold);
  return r;
}

}  // namespace vipro::app
