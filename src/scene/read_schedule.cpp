// [[network.schedule]]: switching links. The run's graph is the union of every phase's links; each
// phase is a mask over it.
#include <map>
#include <set>

#include "names.hpp"
#include "sections.hpp"
#include "values.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

// [[network.schedule]]: {step, topology} or {step, off = [[a, b]], on = [[a, b]]} (undirected pairs).
// The run's graph becomes the union of every phase's links; each phase says which of them exist.
void read_schedule(Section& net, NetworkParse& out) {
  const toml::node* node = net.find("schedule");
  if (!node) return;
  const toml::array* arr = node->as_array();
  if (!arr || arr->empty()) net.fail(*node, "network.schedule: expected [[network.schedule]] tables {step, topology} or {step, off, on}");
  using Links = std::set<std::pair<std::int32_t, std::int32_t>>;
  auto links_of = [](const core::Graph& g) {
    Links l;
    for (std::int32_t i = 0; i < g.agents(); ++i)
      for (std::int32_t j : g.neighbours(i)) l.insert({i, j});
    return l;
  };
  Links current = links_of(out.graph), all = current;
  std::vector<core::Edge> union_edges;
  for (std::int32_t i = 0; i < out.graph.agents(); ++i) {
    auto nb = out.graph.neighbours(i);
    auto w = out.graph.weights(i);
    for (std::size_t k = 0; k < nb.size(); ++k) union_edges.push_back({i, nb[k], w[k]});
  }
  out.schedule.push_back({0, current});
  std::int64_t last_step = 0;
  for (const toml::node& entry : *arr) {
    const toml::table* t = entry.as_table();
    if (!t) net.fail(entry, "network.schedule: expected a table");
    check_keys(*t, "network.schedule", {"step", "topology", "off", "on"});
    const toml::node* sn = t->get("step");
    if (!sn || !sn->is_integer() || *sn->value<std::int64_t>() <= last_step || *sn->value<std::int64_t>() > max_steps)
      net.fail(sn ? *sn : entry, "network.schedule.step: expected a step above the previous entry's (and above 0)");
    last_step = *sn->value<std::int64_t>();
    if (const toml::node* tn = t->get("topology")) {
      const auto name = tn->value<std::string_view>();
      const std::int32_t n = out.agents;
      core::Graph g;
      if (name == "ring" && n >= 3) g = core::Graph::ring(n);
      else if (name == "path") g = core::Graph::path(n);
      else if (name == "star") g = core::Graph::star(n);
      else if (name == "complete") g = core::Graph::complete(n);
      else net.fail(*tn, "network.schedule.topology: expected ring, path, star or complete");
      current = links_of(g);
    }
    for (const char* what : {"off", "on"})
      if (const toml::node* ln = t->get(what)) {
        const toml::array* pairs = ln->as_array();
        if (!pairs) net.fail(*ln, std::string("network.schedule.") + what + ": expected a list of [a, b] links");
        for (const toml::node& p : *pairs) {
          const toml::array* ab = p.as_array();
          if (!ab || ab->size() != 2 || !(*ab)[0].is_integer() || !(*ab)[1].is_integer())
            net.fail(p, std::string("network.schedule.") + what + ": expected [a, b] with agent indices");
          const auto a = static_cast<std::int32_t>(*(*ab)[0].value<std::int64_t>());
          const auto b = static_cast<std::int32_t>(*(*ab)[1].value<std::int64_t>());
          if (a < 0 || b < 0 || a >= out.agents || b >= out.agents || a == b)
            net.fail(p, "network.schedule: agent indices must be distinct and in 0.." + std::to_string(out.agents - 1));
          if (std::string(what) == "off") {
            current.erase({a, b}), current.erase({b, a});
          } else {
            current.insert({a, b}), current.insert({b, a});
          }
        }
      }
    for (const auto& l : current)
      if (all.insert(l).second) union_edges.push_back({l.first, l.second, 1.0});
    out.schedule.push_back({last_step, current});
  }
  if (all.size() != static_cast<std::size_t>(out.graph.edge_count())) {
    try {
      out.graph = core::Graph::from_edges(out.agents, std::vector<core::Edge>(union_edges.begin(), union_edges.end()), true,
                                          core::Topology::custom);
    } catch (const core::GraphError& e) {
      net.fail(*node, std::string("network.schedule: ") + e.what());
    }
  }
  out.label += " (switching)";
}

// the schedule's phases as masks over the union graph's links, in CSR order
void schedule_masks(NetworkParse& out) {
  const core::Graph& g = out.graph;
  for (const auto& [step, pairs] : out.schedule) {
    core::NetworkDef::Phase p;
    p.step = step;
    p.links.assign(static_cast<std::size_t>(g.edge_count()), 0);
    for (std::int32_t i = 0; i < g.agents(); ++i) {
      auto nb = g.neighbours(i);
      for (std::size_t k = 0; k < nb.size(); ++k)
        if (pairs.count({i, nb[k]})) p.links[static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(i)]) + k] = 1;
    }
    out.links.schedule.push_back(std::move(p));
  }
}

}  // namespace vipro::scene::detail
