// Warnings for event-triggered sending whose threshold cannot save messages: it decays faster than
// the states converge, or it starts below their rounding. Either way the agents' changes soon
// exceed it and they broadcast (nearly) every step until they agree, which a run's
// saved_fraction, counting the steps after agreement, hides.
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "sections.hpp"
#include "vipro/analysis/spectrum.hpp"

namespace vipro::scene::detail {

namespace {

// the lifted matrices the warning may build: larger models get no rate (a load must stay quick: a
// sweep loads its scene once per run)
constexpr double largest_lifted_rows = 500.0;
constexpr std::int32_t largest_spectrum = 500;

// −ln ρ of the periodic law at the gain it has near agreement (constant: a; adaptive: a_min),
// none when the analysis does not model the run or it would be slow
std::optional<double> predicted_rate(const core::ConsensusDef& def) {
  if (def.protocol.law != core::Law::first_order || def.gain.per_agent() || def.law) return std::nullopt;
  const core::Graph& g = def.graph;
  if (g.agents() > largest_spectrum) return std::nullopt;
  std::int32_t longest = def.delay;
  for (std::int32_t d : def.network.link_delay) longest = d > longest ? d : longest;
  const analysis::Spectrum spec = analysis::laplacian_spectrum(g);
  const bool modes = spec.regular && spec.symmetric && def.network.link_delay.empty();
  if (!modes && static_cast<double>(g.agents()) * (longest + 1.0) > largest_lifted_rows) return std::nullopt;
  const double a = def.gain.mode == core::GainMode::constant ? def.gain.value : def.gain.min;
  const analysis::LinearModel linear{&g, def.rule, def.delay, def.network.link_delay};
  const double rho = analysis::spectral_radius(linear, spec, a).rho;
  if (!(rho > 0.0 && rho < 1.0)) return std::nullopt;  // no convergence to compare with
  return -std::log(rho);
}

}  // namespace

std::vector<std::string> trigger_warnings(const core::ConsensusDef& def) {
  std::vector<std::string> out;
  const core::ProtocolDef& p = def.protocol;
  if (!p.event_triggered()) return out;
  char buf[400];
  double largest = 0.0;
  for (double v : def.initial) largest = std::fmax(largest, std::fabs(v));
  const double rounding = DBL_EPSILON * largest;  // one unit of rounding of the largest initial state
  const double start = p.threshold + p.threshold_decay_start;
  if (start <= rounding) {
    std::snprintf(buf, sizeof buf,
                  "protocol: the event threshold c0 + c1 = %.3g is not above the states' rounding (%.3g): every agent "
                  "whose state changes broadcasts, as if it sent every step",
                  start, rounding);
    out.emplace_back(buf);
  }
  if (p.threshold_decay_rate > 0.0)
    if (const std::optional<double> rate = predicted_rate(def); rate && p.threshold_decay_rate > *rate) {
      std::snprintf(buf, sizeof buf,
                    "protocol: the event threshold decays at α = %.3g per step, faster than the states converge "
                    "(−ln ρ = %.3g per step, the periodic law's): the threshold soon falls below the agents' "
                    "changes and they broadcast nearly every step",
                    p.threshold_decay_rate, *rate);
      out.emplace_back(buf);
    }
  return out;
}

}  // namespace vipro::scene::detail
