// What `vipro analyze` refuses before any work (analyze_refusal.hpp), and at which key.
#include "analyze_refusal.hpp"

namespace vipro::app {

namespace {

// about a minute of Aberth sweeps on the modes' polynomials at this delay
constexpr std::int32_t max_analysed_delay = 20000;

// The general path refused (analysis::beyond_general_path), at the key a user would change, and
// why that one. A uniform delay (the neighbor law on an irregular graph, or a directed graph): the
// delay while a shorter one fits at this many agents, so that the graph stays as it is; from 63
// agents on none does, and the graph (its topology or direction, or the law) is what to change.
// Per-link delays: the key that made them.
AnalysisRefusal general_path_refusal(const scene::Model& m, std::string why) {
  const core::Graph& g = m.consensus.graph();
  const std::int32_t agents = g.agents(), longest = analysis::longest_general_delay(agents);
  const std::string at = " At " + std::to_string(agents) + " agents ";
  if (!m.consensus.def().network.link_delay.empty())
    return {why + "." + at +
                (longest > 0 ? "it takes per-link delays up to " + std::to_string(longest) : "no delay > 0 fits it") +
                ": the per-link delays are what to change (one network.delay on a regular graph, or network.model = "
                "\"full\", takes the modes path)",
            {"network.delay_min", "network.delay_max", "network.link", "network.edges_file", "network.topology"}};
  if (longest > 0)
    return {why + "." + at + "it takes delays up to " + std::to_string(longest) +
                " on this graph: network.delay is what to change to keep the graph (" +
                (g.symmetric() ? "a regular graph, or network.model = \"full\","
                               : "an undirected graph with network.model = \"full\"") +
                " takes the modes path at any delay)",
            {"network.delay", "network.topology"}};
  if (!g.symmetric())
    return {why + "." + at + "no delay > 0 fits it (it takes up to 62 agents at d = 1), so the directed graph is what "
                "to change: an undirected one with network.model = \"full\" takes the modes path at any delay",
            {"network.directed", "network.edges_file", "network.topology"}};
  return {why + "." + at + "no delay > 0 fits it (it takes up to 62 agents at d = 1), so the graph is what to change: "
                "a regular topology (ring, complete), or network.model = \"full\" on this one, takes the modes path "
                "at any delay; network.delay = 0 does too, without the delay",
          {"network.topology", "network.model", "network.delay"}};
}

}  // namespace

analysis::LinearModel linear_model(const scene::Model& m, std::int32_t delay) {
  return {&m.consensus.graph(), m.consensus.def().rule, delay, m.consensus.def().network.link_delay};
}

AnalysisRefusal beyond_analysis(const scene::Model& m) {
  if (m.consensus.graph().topology() == core::Topology::disk)
    return {"analyze models a fixed graph, and topology = \"disk\" has none (the radio decides who hears "
            "whom at every step); run the scene, or analyse the graph the robots end on as a custom topology",
            {"network.topology"}};
  if (m.consensus.order() == 2)
    return {"analyze models the first-order laws, and protocol.law = \"second-order\" is outside it (a double "
            "integrator's modes have a characteristic equation of their own); run the scene, or sweep it",
            {"protocol.law"}};
  if (m.consensus.agents() > 4000)
    return {"analyze works on graphs of up to 4000 agents (dense eigen-decompositions)", {"network.agents"}};
  const std::string general = analysis::beyond_general_path(linear_model(m, m.consensus.delay()));
  if (!general.empty()) return general_path_refusal(m, general);
  const std::int32_t depth = m.consensus.def().network.history_depth(m.consensus.delay());
  if (depth > max_analysed_delay)
    return {"analyze works on delays of up to " + std::to_string(max_analysed_delay) + " steps (this scene: " +
                std::to_string(depth) + "); each mode's polynomial has d + 1 roots, found in O(d²) a sweep",
            {"network.delay", "network.delay_max", "network.jitter_max"}};
  return {};
}

}  // namespace vipro::app
