#pragma once
// Internal: one reader per section family of a scene file. Each reads its keys through a Section
// (reader.hpp), so every value is validated and every error points at its file, line and column;
// build() in scene.cpp puts them together.

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "reader.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/io/output_def.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/physics/physics_def.hpp"
#include "vipro/render/render_def.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

// [network]: the graph, the delay and the per-link network (read_network.cpp)
struct NetworkParse {
  std::int32_t agents = 6;
  core::Topology topology = core::Topology::ring;
  std::int32_t delay = 50;
  core::UpdateRule rule = core::UpdateRule::neighbor;
  std::int32_t dimensions = 1;
  core::Graph graph;
  std::string label;
  Partition partition = Partition::index;  // network.partition
  core::NetworkDef links;
  std::vector<std::int32_t> file_link_delays;  // network.edges_file's delays when they differ, CSR order
  // switching topologies: from each step on, the set of directed links (receiver, sender)
  std::vector<std::pair<std::int64_t, std::set<std::pair<std::int32_t, std::int32_t>>>> schedule;
};
// ranks: the MPI ranks a split run runs over (the memory budget is per rank)
// analysis: the model is loaded for `vipro analyze`, which holds the whole graph and x(0) but no
// history: the budget refuses only a graph and x(0) above the limit (analyze reports the rest)
NetworkParse read_network(Section& net, std::uint32_t seed, double memory_limit_gib, int ranks = 1,
                          bool analysis = false);
// [[network.schedule]] (read_schedule.cpp): the phases' links into out.schedule, the union graph
// into out.graph; then, once the graph is final, each phase as a mask over its links in CSR order
void read_schedule(Section& net, NetworkParse& out);
void schedule_masks(NetworkParse& out);

// the world (read_world.cpp): [[obstacle]] tables (their positions in `where`) and [physics.map],
// whose occupied cells become merged boxes appended to the physics' obstacles
std::vector<physics::Obstacle> read_obstacles(Section& top, std::vector<toml::source_region>& where);
void read_map(Section& phys, physics::PhysicsDef& d);
// [[robot]] tables (read_robot_tables.cpp): one plan per robot (none without tables); where[i] is
// robot i's table (nullptr without one), for the layout's errors at its keys
std::vector<physics::RobotPlan> read_robot_tables(Section& top, std::int32_t agents, const physics::PhysicsDef& physics,
                                                  const physics::RobotsDef& robots, std::vector<const toml::table*>& where);
// [sensing]: measurement and actuation noise (needs the robots when any of it is on)
physics::SensingDef read_sensing(Section& s, std::uint32_t seed, bool physics_enabled);

// [protocol]: the law, saturation, a leader on a reference, the trigger (read_protocol.cpp)
core::ProtocolDef read_protocol(Section& p, std::int32_t agents, std::int32_t dims, std::int64_t steps);

// event-triggered sending that cannot save messages (trigger_warnings.cpp): the warnings, none if it can
std::vector<std::string> trigger_warnings(const core::ConsensusDef& def);

// the other sections (read_sections.cpp)
std::vector<double> read_initial(Section& init, std::int32_t agents, std::int32_t dims, std::uint32_t seed);
// [initial] velocities (a second-order law's v(0), agent-major; empty when not given)
std::vector<double> read_initial_velocities(Section& init, std::int32_t agents, std::int32_t dims, bool second_order);
core::GainDef read_gain(Section& g);
metrics::ConvergenceDef read_convergence(Section& c);
metrics::ExpectDef read_expect(Section& e, std::int64_t steps);
physics::PhysicsDef read_physics(Section& s);
physics::RobotsDef read_robots(Section& s, std::int32_t dims, std::int32_t agents, const physics::PhysicsDef& physics);
render::RenderDef read_render(Section& s);
io::OutputDef read_output(Section& s);

}  // namespace vipro::scene::detail
