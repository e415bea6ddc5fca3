// What the split run does not do yet (refusal.hpp): refused before anything is written.
#include "vipro/distributed/refusal.hpp"

#include <vector>

namespace vipro::distributed {

std::optional<std::string> refusal(const scene::Model& model, int ranks) {
  const core::ConsensusDef& def = model.consensus.def();
  const core::NetworkDef& net = def.network;
  std::vector<std::string> why;
  if (model.physics.enabled) why.emplace_back("Box2D robots (physics.enabled)");
  if (model.render.enabled) why.emplace_back("frames and video (render.enabled; --no-render turns them off)");
  if (def.law) why.emplace_back("a law of one's own (Python)");
  // of the per-link network, fixed delays per link and loss (counter-based draws) are distributed,
  // and the disk radio (its link_timeout is how long a receiver keeps a silent pair: disk_run.hpp)
  const bool disk = def.graph.topology() == core::Topology::disk;
  if (net.radio.on && !disk) why.emplace_back("the radio on a fixed graph (network.radio without topology disk)");
  if (net.jitter != core::Jitter::none && !disk) why.emplace_back("jitter (network.jitter)");
  if (!net.schedule.empty()) why.emplace_back("switching topologies (network.schedule)");
  if (net.link_timeout >= 0 && !disk) why.emplace_back("link timeouts (network.link_timeout)");
  if (net.loss_adjustable) why.emplace_back("a loss changed during the run");
  if (net.active() && model.output.messages) why.emplace_back("the message trace (output.messages)");
  if (def.protocol.order() == 2) why.emplace_back("the second-order law");
  if (def.protocol.saturated()) why.emplace_back("saturation (protocol.max_step)");
  if (def.protocol.led()) why.emplace_back("a leader (protocol.leader)");
  if (def.protocol.event_triggered()) why.emplace_back("event-triggered sending (protocol.trigger)");
  if (def.gain.per_agent()) why.emplace_back("per-agent gains (gain.mode local or age)");
  if (model.consensus.agents() < 2 * ranks)
    why.emplace_back("blocks of fewer than 2 agents (" + std::to_string(model.consensus.agents()) + " agents over " +
                     std::to_string(ranks) + " ranks)");
  if (why.empty()) return std::nullopt;
  std::string text = "this scene cannot run over " + std::to_string(ranks) +
                     " MPI ranks: the split run does not distribute ";
  for (std::size_t k = 0; k < why.size(); ++k) text += (k ? "; " : "") + why[k];
  return text + " yet. Run it in one process (without mpirun), or see docs/distributed.md";
}

}  // namespace vipro::distributed
