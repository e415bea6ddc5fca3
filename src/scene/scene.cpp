#include "vipro/scene/scene.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

#include "reader.hpp"
#include "vipro/core/rng.hpp"

namespace vipro::scene {

namespace fs = std::filesystem;
using detail::Section;

namespace {

constexpr std::array<std::string_view, 7> topology_names{"ring", "path", "star", "complete",
                                                         "grid", "random", "custom"};
constexpr std::array<std::string_view, 2> rule_names{"neighbor", "full"};
constexpr std::array<std::string_view, 4> gain_names{"constant", "adaptive", "local", "age"};
constexpr std::array<std::string_view, 3> reference_names{"mean", "spread", "absolute"};
constexpr std::array<std::string_view, 2> coupling_names{"reference", "feedback"};
constexpr std::array<std::string_view, 2> mapping_names{"lanes", "plane"};
constexpr std::array<std::string_view, 2> shape_names{"box", "disc"};
constexpr std::array<std::string_view, 3> jitter_names{"none", "uniform", "geometric"};
constexpr std::array<std::string_view, 2> delivery_names{"latest", "fifo"};
constexpr std::array<std::string_view, 2> loss_model_names{"bernoulli", "gilbert-elliott"};
constexpr std::array<std::string_view, 3> antialiasing_names{"shader", "msaa", "none"};
constexpr std::array<std::string_view, 9> preset_names{"ultrafast", "superfast", "veryfast", "faster", "fast",
                                                       "medium", "slow", "slower", "veryslow"};
constexpr std::array<std::string_view, 4> formation_names{"none", "circle", "grid", "custom"};
constexpr std::array<std::string_view, 9> section_names{
    "network", "initial", "gain", "convergence", "expect", "physics", "robots", "render", "output"};

// A section of the top-level table: absent, or a table (anything else is an error).
const toml::table* section_table(Section& top, std::string_view key) {
  const toml::node* n = top.find(key);
  if (!n) return nullptr;
  if (!n->is_table())
    top.fail(*n, "'" + std::string(key) + "' must be a section ([" + std::string(key) + "]), found " +
                     detail::describe(*n));
  return n->as_table();
}

// keys that make sense for one topology only
void only_for(Section& s, std::string_view key, core::Topology actual, std::string_view wanted) {
  if (s.has(key) && core::to_string(actual) != wanted)
    s.fail(key, s.key_name(key) + " applies to topology = \"" + std::string(wanted) +
                    "\" only (this scene's topology is \"" + std::string(core::to_string(actual)) +
                    "\")");
}

std::vector<double> read_numbers(Section& s, const toml::array& arr, const std::string& what) {
  std::vector<double> out;
  out.reserve(arr.size());
  for (const toml::node& v : arr) {
    if (!v.is_number()) s.fail(v, what + ": expected a number, found " + detail::describe(v));
    const double d = *v.value<double>();
    if (!std::isfinite(d)) s.fail(v, what + ": expected a finite number");
    out.push_back(d);
  }
  return out;
}

const toml::array& expect_array(Section& s, const toml::node& n, const std::string& what) {
  if (!n.is_array()) s.fail(n, what + ": expected an array, found " + detail::describe(n));
  return *n.as_array();
}

// the keys of an entry of a [[...]] list: anything else is an error at its position
void check_keys(const toml::table& t, std::string_view what, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, v] : t) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    detail::fail_at(key.source(), detail::Origin{""},
                    std::string(what) + ": unknown key '" + std::string(key.str()) + "' (expected " + list + ")");
  }
}

// per-link delays, jitter and loss ([network] keys and [[network.link]] tables)
core::NetworkDef read_links(Section& net, const core::Graph& g, std::int32_t delay, std::uint32_t seed) {
  core::NetworkDef d;
  const auto e = static_cast<std::size_t>(g.edge_count());
  d.seed = static_cast<std::uint64_t>(net.integer("link_seed", seed, 0, 4294967295LL));
  const auto dmin = net.optional_integer("delay_min", 0, max_delay);
  const auto dmax = net.optional_integer("delay_max", 0, max_delay);
  if (dmin.has_value() != dmax.has_value())
    net.fail(dmin ? "delay_min" : "delay_max", "network: delay_min and delay_max go together (per-link delays drawn from that range)");
  if (dmin) {
    if (*dmin > *dmax) net.fail("delay_min", "network: delay_min must not exceed delay_max");
    if (net.has("delay")) net.fail("delay", "network.delay and delay_min/delay_max exclude each other");
    d.link_delay.resize(e);
    for (std::size_t k = 0; k < e; ++k)  // one draw per directed link, from link_seed
      d.link_delay[k] = static_cast<std::int32_t>(*dmin + static_cast<std::int64_t>(
                            core::counter_uniform(d.seed, k, 0, core::Stream::link_delay) * static_cast<double>(*dmax - *dmin + 1)));
  }
  if (const toml::node* links = net.find("link")) {
    const toml::array* arr = links->as_array();
    if (!arr) net.fail(*links, "network.link: expected [[network.link]] tables with from, to and delay");
    if (d.link_delay.empty()) d.link_delay.assign(e, delay);
    for (const toml::node& entry : *arr) {
      const toml::table* t = entry.as_table();
      if (!t) net.fail(entry, "network.link: expected a table {from, to, delay}");
      check_keys(*t, "network.link", {"from", "to", "delay", "loss"});
      auto get_int = [&](const char* k, std::int64_t hi) -> std::int64_t {
        const toml::node* v = t->get(k);
        if (!v || !v->is_integer()) net.fail(entry, std::string("network.link: '") + k + "' must be an integer");
        const auto x = *v->value<std::int64_t>();
        if (x < 0 || x > hi) net.fail(*v, std::string("network.link.") + k + ": out of range 0.." + std::to_string(hi));
        return x;
      };
      const auto from = static_cast<std::int32_t>(get_int("from", g.agents() - 1));
      const auto to = static_cast<std::int32_t>(get_int("to", g.agents() - 1));
      auto nb = g.neighbours(to);
      const auto it = std::find(nb.begin(), nb.end(), from);
      if (it == nb.end())
        net.fail(entry, "network.link: there is no link from " + std::to_string(from) + " to " + std::to_string(to) + " in this graph");
      const auto k = static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(to)] + (it - nb.begin()));
      if (t->get("delay")) d.link_delay[k] = static_cast<std::int32_t>(get_int("delay", max_delay));
      if (const toml::node* l = t->get("loss")) {
        if (!l->is_number() || !(*l->value<double>() >= 0.0 && *l->value<double>() <= 1.0))
          net.fail(*l, "network.link.loss: expected a number in [0, 1]");
        if (d.link_loss.empty()) d.link_loss.assign(e, 0.0);
        d.link_loss[k] = *l->value<double>();
        d.loss_model = core::LossModel::bernoulli;
      }
    }
  }
  d.jitter = static_cast<core::Jitter>(net.choice("jitter", 0, jitter_names));
  d.jitter_max = static_cast<std::int32_t>(net.integer("jitter_max", d.jitter == core::Jitter::none ? 0 : 5, 0, max_delay));
  d.jitter_p = net.number("jitter_p", d.jitter_p, 0.0, 1.0);
  d.delivery = static_cast<core::Delivery>(net.choice("delivery", 0, delivery_names));
  const bool ge = net.has("loss_model") && net.choice("loss_model", 0, loss_model_names) == 1;
  d.loss = net.number("loss", 0.0, 0.0, 1.0);
  if (d.loss > 0.0 && !d.link_loss.empty())
    for (double& l : d.link_loss) l = std::max(l, 0.0), l = l == 0.0 ? d.loss : l;
  if (d.loss > 0.0 && d.loss_model == core::LossModel::none) d.loss_model = core::LossModel::bernoulli;
  d.ge_good_to_bad = net.number("ge_good_to_bad", d.ge_good_to_bad, 0.0, 1.0);
  d.ge_bad_to_good = net.number("ge_bad_to_good", d.ge_bad_to_good, 0.0, 1.0, true);
  d.ge_loss_good = net.number("ge_loss_good", d.ge_loss_good, 0.0, 1.0);
  d.ge_loss_bad = net.number("ge_loss_bad", d.ge_loss_bad, 0.0, 1.0);
  if (ge) {
    if (d.loss > 0.0) net.fail("loss", "network.loss is Bernoulli loss; with loss_model = \"gilbert-elliott\" use ge_loss_good/ge_loss_bad");
    d.loss_model = core::LossModel::gilbert_elliott;
  }
  return d;
}

struct NetworkParse;
void read_schedule(Section& net, NetworkParse& out);

struct NetworkParse {
  std::int32_t agents = 6;
  core::Topology topology = core::Topology::ring;
  std::int32_t delay = 50;
  core::UpdateRule rule = core::UpdateRule::neighbor;
  std::int32_t dimensions = 1;
  core::Graph graph;
  std::string label;
  core::NetworkDef links;
  // switching topologies: from each step on, the set of directed links (receiver, sender)
  std::vector<std::pair<std::int64_t, std::set<std::pair<std::int32_t, std::int32_t>>>> schedule;
};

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

NetworkParse read_network(Section& net, std::uint32_t seed, double memory_limit_gib) {
  NetworkParse out;
  out.topology = static_cast<core::Topology>(net.choice("topology", 0, topology_names));
  out.delay = static_cast<std::int32_t>(net.integer("delay", 50, 0, max_delay));
  out.rule = static_cast<core::UpdateRule>(net.choice("model", 0, rule_names));
  out.dimensions = static_cast<std::int32_t>(net.integer("dimensions", 1, 1, core::Consensus::max_dimensions));
  const auto agents = net.optional_integer("agents", 2, max_agents);
  out.agents = static_cast<std::int32_t>(agents.value_or(6));

  for (std::string_view k : {"rows", "cols"}) only_for(net, k, out.topology, "grid");
  for (std::string_view k : {"p", "graph_seed", "max_tries"}) only_for(net, k, out.topology, "random");
  for (std::string_view k : {"adjacency", "edges", "directed"}) only_for(net, k, out.topology, "custom");

  // Refuse a run that would not fit before allocating any of it: the delay history
  // ((d + 2) rows of N x D doubles), three more copies of x(0), and the graph with its build lists.
  auto guard = [&](double agents_n, double links, double history = -1.0) {
    if (history < 0.0) history = out.delay;  // the oldest row kept, in steps
    const double bytes = (history + 5.0) * agents_n * out.dimensions * 8.0 + links * 40.0;
    const double gib = bytes / (1024.0 * 1024.0 * 1024.0);
    if (gib <= memory_limit_gib) return;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "network: this run needs about %.3g GiB (a delay history of (delay + 2) x agents x "
                  "dimensions doubles, and the graph), above memory_limit_gib = %.3g; raise "
                  "memory_limit_gib or lower network.delay or network.agents",
                  gib, memory_limit_gib);
    net.fail(net.has("delay") ? "delay" : "agents", buf);
  };
  const double n_agents = out.agents;
  if (out.topology != core::Topology::grid && out.topology != core::Topology::custom)
    guard(n_agents, out.topology == core::Topology::complete ? n_agents * n_agents : 2.0 * n_agents);

  auto build = [&](auto&& make) {
    try {
      return make();
    } catch (const core::GraphError& e) {
      net.fail("topology", std::string("network: ") + e.what());
    }
  };

  using core::Topology;
  switch (out.topology) {
    case Topology::ring:
      if (out.agents < 3)
        net.fail("agents", "network.agents: a ring needs at least 3 agents (use path or complete for 2)");
      out.graph = core::Graph::ring(out.agents);
      break;
    case Topology::path: out.graph = core::Graph::path(out.agents); break;
    case Topology::star: out.graph = core::Graph::star(out.agents); break;
    case Topology::complete:
      out.graph = build([&] { return core::Graph::complete(out.agents); });
      break;
    case Topology::grid: {
      auto rows = net.optional_integer("rows", 1, max_agents);
      auto cols = net.optional_integer("cols", 1, max_agents);
      if (rows && cols) {
        if (*rows * *cols > max_agents) net.fail("rows", "network.rows x network.cols exceeds the agent limit");
        if (agents && *agents != *rows * *cols)
          net.fail("agents", "network.agents = " + std::to_string(*agents) + " but rows x cols = " +
                                 std::to_string(*rows * *cols));
      } else if (rows || cols) {
        const std::int64_t given = rows ? *rows : *cols;
        if (out.agents % given != 0)
          net.fail(rows ? "rows" : "cols", "network.agents = " + std::to_string(out.agents) +
                                               " is not a multiple of " + std::to_string(given));
        (rows ? cols : rows) = out.agents / given;
      } else {  // the most square factorisation of agents
        std::int64_t r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(out.agents)));
        while (out.agents % r != 0) --r;
        rows = r;
        cols = out.agents / r;
      }
      guard(static_cast<double>(*rows * *cols), 4.0 * static_cast<double>(*rows * *cols));
      out.agents = static_cast<std::int32_t>(*rows * *cols);
      if (out.agents < 2) net.fail("rows", "network: a grid needs at least 2 agents");
      out.graph = core::Graph::grid(static_cast<std::int32_t>(*rows), static_cast<std::int32_t>(*cols));
      out.label = "grid " + std::to_string(*rows) + "x" + std::to_string(*cols);
      break;
    }
    case Topology::random: {
      const double n = out.agents;
      const double p = net.number("p", std::min(1.0, 2.0 * std::log(n) / n), 0.0, 1.0, true);
      const auto gseed = static_cast<std::uint32_t>(net.integer("graph_seed", seed, 0, 4294967295LL));
      const int tries = static_cast<int>(net.integer("max_tries", 100, 1, 1'000'000));
      guard(n, p * n * n);
      out.graph = build([&] { return core::Graph::erdos_renyi(out.agents, p, gseed, tries); });
      char buf[64];
      std::snprintf(buf, sizeof buf, "random G(n, p = %.3g)", p);
      out.label = buf;
      break;
    }
    case Topology::custom: {
      const bool directed = net.boolean("directed", false);
      const toml::node* adj = net.find("adjacency");
      const toml::node* edges = net.find("edges");
      if (!adj == !edges)
        net.fail(adj ? "edges" : "topology",
                 "network: topology = \"custom\" needs exactly one of network.adjacency (an N x N "
                 "matrix) or network.edges (a list of [from, to] or [from, to, weight])");
      std::vector<core::Edge> list;
      if (adj) {
        const toml::array& rows = expect_array(net, *adj, "network.adjacency");
        const auto n = static_cast<std::int64_t>(rows.size());
        if (n < 2) net.fail(*adj, "network.adjacency: expected an N x N matrix with N >= 2");
        if (agents && *agents != n)
          net.fail(*adj, "network.adjacency has " + std::to_string(n) + " rows but network.agents = " +
                             std::to_string(*agents));
        out.agents = static_cast<std::int32_t>(n);
        for (std::int64_t i = 0; i < n; ++i) {
          const toml::node& rn = *rows.get(static_cast<std::size_t>(i));
          const std::string what = "network.adjacency row " + std::to_string(i);
          const auto vals = read_numbers(net, expect_array(net, rn, what), what);
          if (static_cast<std::int64_t>(vals.size()) != n)
            net.fail(rn, what + ": expected " + std::to_string(n) + " entries, found " +
                             std::to_string(vals.size()));
          for (std::int64_t j = 0; j < n; ++j) {
            const double w = vals[static_cast<std::size_t>(j)];
            if (w < 0.0) net.fail(rn, what + ": weights must be >= 0");
            if (i == j && w != 0.0) net.fail(rn, what + ": the diagonal must be 0 (no self-links)");
            if (w > 0.0 && (directed || j > i))
              list.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), w});
          }
        }
        if (!directed)
          for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = i + 1; j < n; ++j) {
              const double aij = *rows[static_cast<std::size_t>(i)].as_array()->get(static_cast<std::size_t>(j))->value<double>();
              const double aji = *rows[static_cast<std::size_t>(j)].as_array()->get(static_cast<std::size_t>(i))->value<double>();
              if (aij != aji)
                net.fail(*rows.get(static_cast<std::size_t>(j)),
                         "network.adjacency is not symmetric: a[" + std::to_string(i) + "][" +
                             std::to_string(j) + "] != a[" + std::to_string(j) + "][" +
                             std::to_string(i) + "] (set network.directed = true for a directed graph)");
            }
      } else {
        const toml::array& arr = expect_array(net, *edges, "network.edges");
        if (!agents) {  // agents default to the largest index named, plus one
          double top_index = 0.0;
          for (const toml::node& e : arr)
            if (const toml::array* pair = e.as_array())
              for (std::size_t q = 0; q < std::min<std::size_t>(2, pair->size()); ++q)
                if (auto v = pair->get(q)->value<double>()) top_index = std::max(top_index, *v);
          out.agents = static_cast<std::int32_t>(std::min<double>(top_index + 1.0, max_agents));
        }
        for (const toml::node& e : arr) {
          const std::string what = "network.edges entry";
          const auto vals = read_numbers(net, expect_array(net, e, what), what);
          if (vals.size() != 2 && vals.size() != 3)
            net.fail(e, what + ": expected [from, to] or [from, to, weight]");
          for (std::size_t q = 0; q < 2; ++q)
            if (vals[q] != std::floor(vals[q]) || vals[q] < 0 || vals[q] >= out.agents)
              net.fail(e, what + ": agent indices must be integers in 0.." + std::to_string(out.agents - 1));
          // [from, to]: information flows from `from` to `to`
          list.push_back({static_cast<std::int32_t>(vals[1]), static_cast<std::int32_t>(vals[0]),
                          vals.size() == 3 ? vals[2] : 1.0});
        }
      }
      guard(out.agents, static_cast<double>(list.size()) * 2.0);
      try {
        out.graph = core::Graph::from_edges(out.agents, list, directed, Topology::custom);
      } catch (const core::GraphError& e) {
        net.fail(adj ? "adjacency" : "edges", std::string("network: ") + e.what());
      }
      out.label = directed ? "custom (directed)" : "custom";
      break;
    }
  }
  if (out.label.empty()) out.label = std::string(core::to_string(out.topology));
  read_schedule(net, out);
  out.links = read_links(net, out.graph, out.delay, seed);
  if (!out.schedule.empty()) {  // masks over the union graph's links, in CSR order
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
  if (out.links.active()) {  // history to the longest delay plus jitter; per link, at most a
    std::int32_t top = out.delay;  // calendar of one send step per step of that window, and counters
    for (std::int32_t v : out.links.link_delay) top = std::max(top, v);
    const double window = top + (out.links.jitter == core::Jitter::none ? 0 : out.links.jitter_max) + 1.0;
    guard(out.agents, static_cast<double>(out.graph.edge_count()) * (window / 10.0 + 2.0), window - 1.0);
  }
  return out;
}

std::vector<double> read_initial(Section& init, std::int32_t agents, std::int32_t dims,
                                 std::uint32_t seed) {
  const std::size_t count = static_cast<std::size_t>(agents) * static_cast<std::size_t>(dims);
  const bool has_range = init.has("low") || init.has("high");
  const double low = init.number("low", -5.0, -1e300, 1e300);
  const double high = init.number("high", 5.0, -1e300, 1e300);
  if (const toml::node* values = init.find("values")) {
    if (has_range)
      init.fail(*values, "initial.values and initial.low/high exclude each other: give the states or "
                         "the range to draw them from");
    const toml::array& arr = expect_array(init, *values, "initial.values");
    if (arr.size() != static_cast<std::size_t>(agents))
      init.fail(*values, "initial.values: expected " + std::to_string(agents) +
                             " entries (network.agents), found " + std::to_string(arr.size()));
    std::vector<double> out;
    out.reserve(count);
    auto checked = [&](std::vector<double> v) {  // δ(0) and the mean must be finite doubles
      for (double x : v)  // so that (x_j - x_i) + (x_k - x_i) in the update cannot overflow
        if (std::fabs(x) > 1e300)
          init.fail(*values, "initial.values: states must lie within ±1e300 (the update's differences and sums "
                             "must stay finite doubles); found " + std::to_string(x));
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      if (!v.empty() && !std::isfinite(*hi - *lo))
        init.fail(*values, "initial.values: the spread of the states overflows a double (largest minus smallest "
                           "is beyond 1.8e308); scale the states down");
      return v;
    };
    if (dims == 1) return checked(read_numbers(init, arr, "initial.values"));
    for (const toml::node& e : arr) {
      const std::string what = "initial.values entry";
      auto v = read_numbers(init, expect_array(init, e, what), what);
      if (v.size() != static_cast<std::size_t>(dims))
        init.fail(e, what + ": expected [x, y] (network.dimensions = 2)");
      out.insert(out.end(), v.begin(), v.end());
    }
    return checked(std::move(out));
  }
  if (!(low < high)) init.fail(init.has("low") ? "low" : "high", "initial: low must be below high");
  if (!std::isfinite(high - low)) init.fail("high", "initial: high - low overflows a double");
  // numpy.random.RandomState(seed).uniform(low, high, (agents, dims)), row-major
  std::vector<double> out(count);
  core::NumpyRandom rng(seed);
  rng.uniform(low, high, out);
  return out;
}

core::GainDef read_gain(Section& g) {
  core::GainDef def;
  def.mode = static_cast<core::GainMode>(g.choice("mode", 1, gain_names));
  def.value = g.number("value", def.value, 0.0, 1e6, true);
  def.min = g.number("min", def.min, 0.0, 1e6, true);
  def.max = g.number("max", def.max, 0.0, 1e6, true);
  def.age_scale = g.number("age_scale", def.age_scale, 0.0, 1e9, true);
  if (def.mode != core::GainMode::constant && def.min > def.max)
    g.fail(g.has("min") ? "min" : "max", "gain: min must not exceed max");
  return def;
}

metrics::ExpectDef read_expect(Section& e, std::int64_t steps) {
  metrics::ExpectDef d;
  d.converged = e.optional_boolean("converged");
  d.within = e.optional_integer("within", 0, steps);
  d.later_than = e.optional_integer("later_than", 0, steps);
  d.settled = e.optional_boolean("settled");
  d.settled_within = e.optional_integer("settled_within", 0, steps);
  d.diverged = e.optional_boolean("diverged");
  d.final_disagreement_below = e.optional_number("final_disagreement_below", 0.0, 1e300);
  d.max_drift = e.optional_number("max_drift", 0.0, 1e300);
  d.consensus_value = e.optional_number("consensus_value", -1e300, 1e300);
  d.consensus_tolerance = e.number("consensus_tolerance", d.consensus_tolerance, 0.0, 1e300);
  d.claim = e.text("claim", "");
  d.physical_converged = e.optional_boolean("physical_converged");
  d.physical_within = e.optional_integer("physical_within", 0, steps);
  d.physical_settled = e.optional_boolean("physical_settled");
  d.max_collisions = e.optional_integer("max_collisions", 0, std::numeric_limits<std::int64_t>::max());
  d.tracking_max_below = e.optional_number("tracking_max_below", 0.0, 1e300);
  if (d.within && d.later_than && *d.later_than >= *d.within)
    e.fail("later_than", "expect: later_than must be below within");
  return d;
}

physics::PhysicsDef read_physics(Section& s) {
  physics::PhysicsDef d;
  d.enabled = s.boolean("enabled", d.enabled);
  d.coupling = static_cast<physics::Coupling>(s.choice("coupling", 0, coupling_names));
  d.period = s.number("period", d.period, 0.0, 3600.0, true);
  d.substeps = static_cast<std::int32_t>(s.integer("substeps", d.substeps, 1, 1000));
  d.velocity_iterations = static_cast<std::int32_t>(s.integer("velocity_iterations", d.velocity_iterations, 1, 100));
  d.position_iterations = static_cast<std::int32_t>(s.integer("position_iterations", d.position_iterations, 1, 100));
  d.arena_width = s.number("arena_width", d.arena_width, 0.0, 1e6);
  d.arena_height = s.number("arena_height", d.arena_height, 0.0, 1e6);
  d.arena_margin = s.number("arena_margin", d.arena_margin, 0.0, 1e6);
  d.gravity = s.number("gravity", d.gravity, 0.0, 1e3, true);
  return d;
}

physics::RobotsDef read_robots(Section& s, std::int32_t dims, std::int32_t agents, bool enabled) {
  physics::RobotsDef d;
  const std::size_t default_mapping = dims == 2 ? 1 : 0;
  d.mapping = static_cast<physics::Mapping>(s.choice("mapping", default_mapping, mapping_names));
  if (enabled) {
    if (d.mapping == physics::Mapping::lanes && dims != 1)
      s.fail("mapping", "robots.mapping = \"lanes\" needs network.dimensions = 1");
    if (d.mapping == physics::Mapping::plane && dims != 2)
      s.fail("mapping", "robots.mapping = \"plane\" needs network.dimensions = 2");
  }
  constexpr double big = 1e6;
  d.scale = s.number("scale", d.scale, 0.0, big, true);
  d.origin_x = s.number("origin_x", d.origin_x, -big, big);
  d.origin_y = s.number("origin_y", d.origin_y, -big, big);
  d.lane_spacing = s.number("lane_spacing", d.lane_spacing, 0.0, big, true);
  d.formation = static_cast<physics::Formation>(s.choice("formation", 1, formation_names));
  d.formation_spacing = s.number("formation_spacing", d.formation_spacing, 0.0, big, true);
  if (const toml::node* off = s.find("offsets")) {
    if (d.formation != physics::Formation::custom)
      s.fail(*off, "robots.offsets needs robots.formation = \"custom\"");
    const toml::array& arr = expect_array(s, *off, "robots.offsets");
    if (arr.size() != static_cast<std::size_t>(agents))
      s.fail(*off, "robots.offsets: expected " + std::to_string(agents) + " [dx, dy] pairs (network.agents), found " +
                       std::to_string(arr.size()));
    for (const toml::node& e : arr) {
      auto v = read_numbers(s, expect_array(s, e, "robots.offsets entry"), "robots.offsets entry");
      if (v.size() != 2) s.fail(e, "robots.offsets entry: expected [dx, dy] in metres");
      d.offsets.emplace_back(v[0], v[1]);
    }
  } else if (d.formation == physics::Formation::custom) {
    s.fail("formation", "robots.formation = \"custom\" needs robots.offsets");
  }
  d.shape = static_cast<physics::Shape>(s.choice("shape", 0, shape_names));
  d.length = s.number("length", d.length, 0.0, 100.0, true);
  d.width = s.number("width", d.width, 0.0, 100.0, true);
  d.radius = s.number("radius", d.radius, 0.0, 100.0, true);
  d.mass = s.number("mass", d.mass, 0.0, 1e6, true);
  d.wheel_base = s.number("wheel_base", d.wheel_base, 0.0, 100.0, true);
  d.max_wheel_speed = s.number("max_wheel_speed", d.max_wheel_speed, 0.0, 100.0, true);
  d.max_wheel_accel = s.number("max_wheel_accel", d.max_wheel_accel, 0.0, 1e4, true);
  d.wheel_force = s.number("wheel_force", d.wheel_force, 0.0, 1e6, true);
  d.wheel_gain = s.number("wheel_gain", d.wheel_gain, 0.0, 1e6, true);
  d.lateral_friction = s.number("lateral_friction", d.lateral_friction, 0.0, 100.0);
  d.restitution = s.number("restitution", d.restitution, 0.0, 1.0);
  d.friction = s.number("friction", d.friction, 0.0, 100.0);
  d.k_distance = s.number("k_distance", d.k_distance, 0.0, 1e4, true);
  d.k_heading = s.number("k_heading", d.k_heading, 0.0, 1e4, true);
  d.position_tolerance = s.number("position_tolerance", d.position_tolerance, 0.0, 100.0, true);
  return d;
}

render::Rgb read_colour(Section& s, const toml::node& n, const std::string& what) {
  const auto text = n.value<std::string_view>();
  auto hex = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::tolower(c) - 'a' + 10; };
  const bool ok = text && text->size() == 7 && (*text)[0] == '#' &&
                  std::all_of(text->begin() + 1, text->end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
  if (!ok) s.fail(n, what + ": expected a colour \"#rrggbb\", found " + detail::describe(n));
  auto byte = [&](int k) { return static_cast<float>(hex((*text)[1 + 2 * k]) * 16 + hex((*text)[2 + 2 * k])) / 255.0f; };
  return {byte(0), byte(1), byte(2)};
}

render::RenderDef read_render(Section& s) {
  render::RenderDef d;
  d.enabled = s.boolean("enabled", d.enabled);
  d.width = static_cast<std::int32_t>(s.integer("width", d.width, 16, 7680));
  d.height = static_cast<std::int32_t>(s.integer("height", d.height, 16, 4320));
  d.fps = static_cast<std::int32_t>(s.integer("fps", d.fps, 1, 240));
  d.every = static_cast<std::int32_t>(s.integer("every", d.every, 1, max_steps));
  d.frames = s.boolean("frames", d.frames);
  d.video = s.boolean("video", d.video);
  d.figures = s.boolean("figures", d.figures);
  d.antialiasing = static_cast<render::Antialiasing>(s.choice("antialiasing", 0, antialiasing_names));
  d.samples = static_cast<std::int32_t>(s.integer("samples", d.samples, 1, 64));
  d.trail = static_cast<std::int32_t>(s.integer("trail", d.trail, 0, 10000));
  d.video_preset = std::string(preset_names[s.choice("video_preset", 2, preset_names)]);
  d.video_crf = static_cast<std::int32_t>(s.integer("video_crf", d.video_crf, 0, 51));
  if (const toml::node* bg = s.find("background")) d.background = read_colour(s, *bg, "render.background");
  if (const toml::node* pal = s.find("palette")) {
    const toml::array& arr = expect_array(s, *pal, "render.palette");
    if (arr.empty()) s.fail(*pal, "render.palette: expected at least one colour");
    for (const toml::node& c : arr) d.palette.push_back(read_colour(s, c, "render.palette entry"));
  }
  d.font = s.text("font", d.font);
  return d;
}

std::string valid_name(Section& top, std::string name) {
  const bool ok = !name.empty() && name != "." && name != ".." &&
                  std::all_of(name.begin(), name.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
                  });
  if (!ok)
    top.fail("name", "name: expected letters, digits, '-', '_' or '.' (it names the output folder), found '" +
                         name + "'");
  return name;
}

Model build(const toml::table& root, const std::string& file, std::string default_name,
            const std::vector<std::string>& override_args) {
  detail::Overrides overrides(override_args);
  const detail::Origin origin{file};
  std::set<std::string> known;
  Section top(&root, "", overrides, origin, known);

  std::string name = top.text("name", std::move(default_name));
  name = valid_name(top, name);
  const auto seed = static_cast<std::uint32_t>(top.integer("seed", 302, 0, 4294967295LL));
  const std::int64_t steps = top.integer("steps", 2000, 1, max_steps);
  const double memory_limit = top.number("memory_limit_gib", 16.0, 0.0, 1e6, true);
  const double output_limit = top.number("output_limit_gib", 20.0, 0.0, 1e9, true);

  std::map<std::string_view, const toml::table*> tables;
  for (std::string_view s : section_names) tables[s] = section_table(top, s);
  auto section = [&](std::string_view s) {
    return Section(tables[s], std::string(s), overrides, origin, known);
  };

  Section net = section("network");
  NetworkParse network = read_network(net, seed, memory_limit);
  Section init = section("initial");
  std::vector<double> x0 = read_initial(init, network.agents, network.dimensions, seed);
  const bool drawn = !init.has("values");
  const double low = init.number("low", -5.0, -1e300, 1e300), high = init.number("high", 5.0, -1e300, 1e300);
  const bool graph_uses_seed = network.topology == core::Topology::random && !net.has("graph_seed");
  Section gain_s = section("gain");
  core::GainDef gain = read_gain(gain_s);

  Section conv = section("convergence");
  metrics::ConvergenceDef convergence;
  convergence.tolerance = conv.number("tolerance", convergence.tolerance, 0.0, 1e300);
  convergence.reference = static_cast<metrics::Reference>(conv.choice("reference", 0, reference_names));

  Section exp = section("expect");
  metrics::ExpectDef expect = read_expect(exp, steps);

  Section phys = section("physics");
  physics::PhysicsDef physics = read_physics(phys);
  Section rob = section("robots");
  physics::RobotsDef robots = read_robots(rob, network.dimensions, network.agents, physics.enabled);

  Section ren = section("render");
  render::RenderDef render = read_render(ren);

  Section outp = section("output");
  io::OutputDef output;
  output.states = outp.boolean("states", output.states);
  output.every = outp.integer("every", output.every, 1, max_steps);
  output.robots = outp.boolean("robots", output.robots);
  output.messages = outp.boolean("messages", output.messages);


  // unknown keys last, once every known key has been registered (for the suggestions)
  top.finish();
  for (Section* s : {&net, &init, &gain_s, &conv, &exp, &phys, &rob, &ren, &outp}) s->finish();
  overrides.check_all_used(known);

  core::ConsensusDef cdef;
  cdef.graph = std::move(network.graph);
  cdef.delay = network.delay;
  cdef.rule = network.rule;
  cdef.gain = gain;
  cdef.dimensions = network.dimensions;
  cdef.initial = std::move(x0);
  cdef.network = std::move(network.links);

  // what the run would write, estimated before anything is written (the run itself may be fine:
  // 10^9 steps without files are only time)
  {
    const double rows = static_cast<double>(steps / output.every + 2);
    const double per_agent = network.agents * static_cast<double>(network.dimensions);
    double bytes = 0.0;
    std::string biggest = "states.csv";
    double biggest_bytes = 0.0;
    auto add = [&](const char* what, double b) {
      bytes += b;
      if (b > biggest_bytes) biggest_bytes = b, biggest = what;
    };
    if (output.states) add("states.csv", rows * (3.0 + per_agent) * 22.0);
    if (physics.enabled && output.robots) add("robots.csv", rows * network.agents * 200.0);
    if (render.enabled && render.frames)
      add("frames/", static_cast<double>(steps / render.every + 2) * render.width * render.height * 0.25);
    const double gib = bytes / (1024.0 * 1024.0 * 1024.0);
    if (gib > output_limit) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "this run would write about %.3g GiB (most of it %s), above output_limit_gib = %.3g; raise "
                    "output_limit_gib, keep fewer rows (output.every, render.every) or turn outputs off "
                    "(output.states, output.robots, render.frames)",
                    gib, biggest.c_str(), output_limit);
      top.fail("steps", buf);
    }
  }

  std::vector<std::string> warnings;
  const double bound = cdef.graph.max_degree() * gain.largest();
  if (network.rule == core::UpdateRule::neighbor && bound > 1.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "gain %.4g x largest degree %.4g = %.4g > 1: the update is no longer a convex "
                  "combination and the states may leave their initial range",
                  gain.largest(), cdef.graph.max_degree(), bound);
    warnings.emplace_back(buf);
  }

  try {
    core::Consensus consensus(std::move(cdef));
    Model m{.name = name,
            .source = file,
            .seed = seed,
            .steps = steps,
            .memory_limit_gib = memory_limit,
            .consensus = std::move(consensus),
            .topology_label = network.label,
            .convergence = convergence,
            .expect = std::move(expect),
            .physics = physics,
            .robots = robots,
            .render = render,
            .output = output,
            .initial_drawn = drawn,
            .initial_low = low,
            .initial_high = high,
            .graph_uses_seed = graph_uses_seed,
            .warnings = std::move(warnings)};
    return m;
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, 0, e.what());  // every case is caught above with a position
  }
}

std::string read_text(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path.string(), 0, 0, "is a folder, expected a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, std::string("cannot read the scene file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, 0, "error while reading the scene file");
  return ss.str();
}

}  // namespace

Model load_string(std::string_view text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, static_cast<std::int64_t>(e.source().begin.line),
                     static_cast<std::int64_t>(e.source().begin.column),
                     "not valid TOML: " + std::string(e.description()));
  }
  std::string stem = fs::path(source_name).stem().string();
  return build(root, source_name, stem.empty() ? "scene" : stem, overrides);
}

Model load_file(const fs::path& path, const std::vector<std::string>& overrides) {
  return load_string(read_text(path), path.string(), overrides);
}

Model load_default(const std::vector<std::string>& overrides) {
  return build(toml::table{}, "<default>", "ring6-d50-adaptive", overrides);
}

std::optional<Model> reseed(const Model& m, std::uint32_t seed) {
  if (m.graph_uses_seed) return std::nullopt;
  core::ConsensusDef def = m.consensus.def();
  if (m.initial_drawn) core::NumpyRandom(seed).uniform(m.initial_low, m.initial_high, def.initial);
  Model out{.name = m.name,
            .source = m.source,
            .seed = seed,
            .steps = m.steps,
            .memory_limit_gib = m.memory_limit_gib,
            .consensus = core::Consensus(std::move(def)),
            .topology_label = m.topology_label,
            .convergence = m.convergence,
            .expect = m.expect,
            .physics = m.physics,
            .robots = m.robots,
            .render = m.render,
            .output = m.output,
            .initial_drawn = m.initial_drawn,
            .initial_low = m.initial_low,
            .initial_high = m.initial_high,
            .graph_uses_seed = m.graph_uses_seed,
            .warnings = m.warnings};
  return out;
}

std::vector<fs::path> collect_scene_files(std::span<const std::string> paths) {
  std::vector<fs::path> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    const fs::path path(p);
    if (fs::is_directory(path, ec)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
           it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".toml") found.push_back(it->path());
      if (ec) throw InputError(p, 0, 0, "cannot list the folder: " + ec.message());
      if (found.empty()) throw InputError(p, 0, 0, "no *.toml scene files in this folder");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(path, ec)) {
      out.push_back(path);
    } else {
      throw InputError(p, 0, 0, "no such file or folder");
    }
  }
  return out;
}

}  // namespace vipro::scene
