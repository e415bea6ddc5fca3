#include <algorithm>
#include <string>
#include <cstdio>

#include "commands.hpp"

namespace vipro::app {

std::string describe_gain(const scene::Model& m) {
  const core::GainDef& g = m.consensus.def().gain;
  char buf[96];
  if (g.mode == core::GainMode::constant)
    std::snprintf(buf, sizeof buf, "constant %g", g.value);
  else
    std::snprintf(buf, sizeof buf, "%s [%g, %g]", std::string(core::to_string(g.mode)).c_str(), g.min, g.max);
  return buf;
}

std::string describe_delay(const scene::Model& m) {
  return m.consensus.def().network.delay_label(m.consensus.delay());
}

std::string describe_loss(const scene::Model& m) {
  const core::NetworkDef& net = m.consensus.def().network;
  char buf[96];
  switch (net.loss_model) {
    case core::LossModel::none: return "";
    case core::LossModel::bernoulli:
      if (!net.link_loss.empty()) return "per-link loss";
      std::snprintf(buf, sizeof buf, "%.3g %% loss", 100.0 * net.loss);
      return buf;
    case core::LossModel::gilbert_elliott:
      std::snprintf(buf, sizeof buf, "bursty loss (%.3g %% on average)", 100.0 * net.ge_stationary_loss());
      return buf;
  }
  return "";
}

std::string describe_network(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  std::string s = m.topology_label + " of " + std::to_string(c.agents()) + " agents";
  if (c.dimensions() > 1) s += " (" + std::to_string(c.dimensions()) + "-D state)";
  s += ", delay " + describe_delay(m);
  if (const std::string loss = describe_loss(m); !loss.empty()) s += ", " + loss;
  s += c.def().rule == core::UpdateRule::neighbor ? ", neighbor model" : ", full model";
  s += describe_law(m);
  return s;
}

std::string describe_law(const scene::Model& m) {
  const core::ProtocolDef& p = m.consensus.def().protocol;
  if (p.law != core::Law::second_order) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", second order (T %.3g, damping %.3g)", p.dt, p.damping);
  return buf;
}

std::string describe_caption(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  std::string s = m.topology_label + " of " + std::to_string(c.agents()) + " agents · delay " +
                  describe_delay(m) + " steps";
  if (const std::string loss = describe_loss(m); !loss.empty()) s += ", " + loss;
  s += std::string(", ") + (c.def().rule == core::UpdateRule::neighbor ? "neighbor" : "full") + " model" +
       describe_law(m) + " · " + describe_gain(m) + " gain";
  if (m.physics.enabled && m.robots.all_have_goals(c.agents()))
    s += " · robots: driving to their goals, not coupled";
  else if (m.physics.enabled)
    s += std::string(" · robots: ") + physics::coupling_name(m.physics.coupling, m.robots, c.agents()) + " coupling";
  return s;
}

std::string describe_failures(const std::vector<metrics::Check>& checks) {
  std::string out;
  for (const metrics::Check& c : checks) {
    if (c.pass) continue;
    out += out.empty() ? "" : "; ";
    out += c.checked ? "expected " + c.expected + ", found " + c.actual : c.expected + " " + c.actual;
  }
  return out;
}

}  // namespace vipro::app
