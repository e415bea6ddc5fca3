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
  const core::NetworkDef& net = m.consensus.def().network;
  std::string s;
  if (net.link_delay.empty()) {
    s = std::to_string(m.consensus.delay());
  } else {
    const auto [lo, hi] = std::minmax_element(net.link_delay.begin(), net.link_delay.end());
    s = *lo == *hi ? std::to_string(*lo) : std::to_string(*lo) + ".." + std::to_string(*hi);
  }
  if (net.jitter != core::Jitter::none) s += "+j" + std::to_string(net.jitter_max);
  if (net.loss_model != core::LossModel::none) s += ",loss";
  return s;
}

std::string describe_network(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  std::string s = m.topology_label + " of " + std::to_string(c.agents()) + " agents";
  if (c.dimensions() > 1) s += " (" + std::to_string(c.dimensions()) + "-D state)";
  s += ", delay " + describe_delay(m);
  s += c.def().rule == core::UpdateRule::neighbor ? ", neighbor model" : ", full model";
  return s;
}

std::string describe_caption(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  std::string s = m.topology_label + " of " + std::to_string(c.agents()) + " agents · delay " +
                  describe_delay(m) + " steps, " +
                  (c.def().rule == core::UpdateRule::neighbor ? "neighbor" : "full") + " model · " +
                  describe_gain(m) + " gain";
  if (m.physics.enabled)
    s += std::string(" · robots: ") + (m.physics.coupling == physics::Coupling::reference ? "reference" : "feedback") +
         " coupling";
  return s;
}

}  // namespace vipro::app
