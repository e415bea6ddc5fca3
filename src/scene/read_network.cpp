// [network]: the topology and its graph, [[network.schedule]] and the per-link network
// ([[network.link]], delays, jitter, loss), with the memory budget checked before the graph is built.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "budget.hpp"
#include "edges_file.hpp"
#include "names.hpp"
#include "sections.hpp"
#include "values.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

namespace {

// per-link delays, jitter and loss ([network] keys and [[network.link]] tables)
core::NetworkDef read_links(Section& net, const NetworkParse& p, std::uint32_t seed) {
  const core::Graph& g = p.graph;
  const std::int32_t delay = p.delay;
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
    if (net.has("edges_file")) net.fail("delay_min", "network.delay_min/delay_max and network.edges_file exclude each other");
    d.link_delay.resize(e);
    for (std::size_t k = 0; k < e; ++k)  // one draw per directed link, from link_seed
      d.link_delay[k] = static_cast<std::int32_t>(*dmin + static_cast<std::int64_t>(
                            core::counter_uniform(d.seed, k, 0, core::Stream::link_delay) * static_cast<double>(*dmax - *dmin + 1)));
  }
  if (!p.file_link_delays.empty()) d.link_delay = p.file_link_delays;  // network.edges_file's, per link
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
  d.jitter = choose(net, "jitter", core::Jitter::none, jitters);
  d.jitter_max = static_cast<std::int32_t>(net.integer("jitter_max", d.jitter == core::Jitter::none ? 0 : 5, 0, max_delay));
  d.jitter_p = net.number("jitter_p", d.jitter_p, 0.0, 1.0);
  d.delivery = choose(net, "delivery", core::Delivery::latest, deliveries);
  const bool ge = net.has("loss_model") && choose(net, "loss_model", core::LossModel::bernoulli, loss_models) == core::LossModel::gilbert_elliott;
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


}  // namespace

namespace {

// Refuses a run that would not fit before allocating any of it (budget.hpp): the single process,
// or each rank of a run split over `ranks` MPI ranks; the message says how many ranks it needs.
struct MemoryGuard {
  Section& net;
  double limit_gib;
  std::int32_t dimensions, delay;
  int ranks = 1;
  bool analysis = false;  // vipro analyze: it holds the whole graph and x(0), never a history
  bool whole_rows = false;  // topology disk: a split run keeps every agent's rows on every rank
  void operator()(double agents, double links, double link_window = 0.0, std::int32_t depth = -1,
                  double reader_bytes = 0.0, bool windowed = false) const {
    const MemoryNeed need{.agents = agents, .dimensions = dimensions, .history_depth = depth < 0 ? delay : depth,
                          .links = links, .link_window = link_window, .windowed = windowed, .reader_bytes = reader_bytes,
                          .whole_rows_per_rank = whole_rows};
    if (analysis) return refuse_analysis(need);
    const RankMemory rank = rank_memory(need, ranks);
    if (gib(rank.bytes()) <= limit_gib) return;
    const int enough = ranks_needed(need, limit_gib * 1073741824.0, ranks + 1);
    char split[200] = "";
    if (enough > 0)
      std::snprintf(split, sizeof split, "; or split it over %d MPI ranks of this machine's memory (mpirun -np %d, "
                    "docs/distributed.md)", enough, enough);
    else if (whole_rows)
      std::snprintf(split, sizeof split, "; no number of MPI ranks fits it: a split disk run keeps every agent's "
                    "delay history on every rank (docs/distributed.md)");
    else if (ranks > 1 || link_window == 0.0)
      std::snprintf(split, sizeof split, "; no number of MPI ranks fits it: every rank loads the whole graph and x(0) "
                    "first (about %.3g GiB)", gib(rank_memory(need, 2).load));
    char buf[640];
    if (ranks <= 1)
      std::snprintf(buf, sizeof buf,
                    "network: this run needs about %.3g GiB (a delay history of (delay + 2) x agents x "
                    "dimensions doubles, the graph, and what reading an edges file holds: its links, their pairs, "
                    "node ids), above memory_limit_gib = %.3g; raise memory_limit_gib or lower network.delay or "
                    "network.agents%s",
                    gib(rank.bytes()), limit_gib, link_window == 0.0 ? split : "");
    else
      std::snprintf(buf, sizeof buf,
                    "network: over %d MPI ranks each rank needs about %.3g GiB (the whole graph and x(0) it "
                    "loads first: %.3g GiB; then %s: %.3g GiB), above "
                    "memory_limit_gib = %.3g, which holds per rank; raise memory_limit_gib%s",
                    ranks, gib(rank.bytes()), gib(rank.load),
                    whole_rows ? "every agent's delay history, as a split disk run keeps it, and its block's links"
                               : "its block's delay history and links",
                    gib(rank.run), limit_gib, split);
    net.fail(net.has("delay") ? "delay" : "agents", buf);
  }
  // analyze says whether a run fits ("fits": false, ranks_needed); it refuses only a model it could
  // not hold itself: the whole graph and x(0), and an edges file's reader
  void refuse_analysis(const MemoryNeed& need) const {
    const double held = rank_memory(need, 2).load + need.reader_bytes;
    if (gib(held) <= limit_gib) return;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "network: analyze holds the whole graph and x(0), about %.3g GiB, above memory_limit_gib = %.3g; "
                  "raise memory_limit_gib or lower network.agents",
                  gib(held), limit_gib);
    net.fail(net.has("delay") ? "delay" : "agents", buf);
  }
};

template <class Make>
core::Graph built(Section& net, Make make) {
  try {
    return make();
  } catch (const core::GraphError& e) {
    net.fail("topology", std::string("network: ") + e.what());
  }
}

// topology = "grid": rows x cols, from either, both, or the most square factorisation of agents
void read_grid(Section& net, NetworkParse& out, std::optional<std::int64_t> agents, const MemoryGuard& guard) {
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
}

// topology = "random": G(n, p), drawn from graph_seed (by default the scene's seed)
void read_random(Section& net, NetworkParse& out, std::uint32_t seed, const MemoryGuard& guard) {
  const double n = out.agents;
  const double p = net.number("p", std::min(1.0, 2.0 * std::log(n) / n), 0.0, 1.0, true);
  const auto gseed = static_cast<std::uint32_t>(net.integer("graph_seed", seed, 0, 4294967295LL));
  const int tries = static_cast<int>(net.integer("max_tries", 100, 1, 1'000'000));
  guard(n, p * n * n);
  out.graph = built(net, [&] { return core::Graph::erdos_renyi(out.agents, p, gseed, tries); });
  char buf[64];
  std::snprintf(buf, sizeof buf, "random G(n, p = %.3g)", p);
  out.label = buf;
}

// network.adjacency: an N x N matrix of weights (symmetric unless directed)
std::vector<core::Edge> read_adjacency(Section& net, NetworkParse& out, const toml::node* adj,
                                       std::optional<std::int64_t> agents, bool directed) {
  std::vector<core::Edge> list;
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
  return list;
}

// network.edges: [from, to] or [from, to, weight]; information flows from `from` to `to`
std::vector<core::Edge> read_edge_list(Section& net, NetworkParse& out, const toml::node* edges,
                                       std::optional<std::int64_t> agents) {
  std::vector<core::Edge> list;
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
  return list;
}

// topology = "custom": exactly one of network.adjacency or network.edges
void read_custom(Section& net, NetworkParse& out, std::optional<std::int64_t> agents, const MemoryGuard& guard) {
  const bool directed = net.boolean("directed", false);
  const toml::node* adj = net.find("adjacency");
  const toml::node* edges = net.find("edges");
  const bool file = net.has("edges_file");
  if ((adj != nullptr) + (edges != nullptr) + file != 1)
    net.fail(adj && (edges || file) ? (edges ? "edges" : "edges_file") : (edges && file ? "edges_file" : "topology"),
             "network: topology = \"custom\" needs exactly one of network.adjacency (an N x N matrix), "
             "network.edges (a list of [from, to] or [from, to, weight]) or network.edges_file (a CSV or GraphML file)");
  if (file) {  // a GraphML file says whether it is directed; network.directed, when given, decides
    const std::optional<bool> given = net.has("directed") ? std::optional<bool>(directed) : std::nullopt;
    read_custom_file(net, out, agents, given, [&](double n, double links, std::int32_t delay, double reader_bytes) {
      MemoryGuard{guard.net, guard.limit_gib, guard.dimensions, delay, guard.ranks, guard.analysis, guard.whole_rows}(
          n, links, 0.0, -1, reader_bytes);
    });
    out.label = out.graph.directed() ? "custom (directed)" : "custom";
    return;
  }
  const std::vector<core::Edge> list =
      adj ? read_adjacency(net, out, adj, agents, directed) : read_edge_list(net, out, edges, agents);
  guard(out.agents, static_cast<double>(list.size()) * 2.0);
  try {
    out.graph = core::Graph::from_edges(out.agents, list, directed, core::Topology::custom);
  } catch (const core::GraphError& e) {
    net.fail(adj ? "adjacency" : "edges", std::string("network: ") + e.what());
  }
  out.label = directed ? "custom (directed)" : "custom";
}

void read_graph(Section& net, NetworkParse& out, std::optional<std::int64_t> agents, std::uint32_t seed,
                const MemoryGuard& guard) {
  using core::Topology;
  const double n_agents = out.agents;
  if (out.topology != Topology::grid && out.topology != Topology::custom)
    guard(n_agents, out.topology == Topology::complete ? n_agents * n_agents : 2.0 * n_agents);
  switch (out.topology) {
    case Topology::ring:
      if (out.agents < 3)
        net.fail("agents", "network.agents: a ring needs at least 3 agents (use path or complete for 2)");
      out.graph = core::Graph::ring(out.agents);
      break;
    case Topology::path: out.graph = core::Graph::path(out.agents); break;
    case Topology::star: out.graph = core::Graph::star(out.agents); break;
    case Topology::complete: out.graph = built(net, [&] { return core::Graph::complete(out.agents); }); break;
    case Topology::disk: out.graph = core::Graph::disk(out.agents); break;
    case Topology::grid: read_grid(net, out, agents, guard); break;
    case Topology::random: read_random(net, out, seed, guard); break;
    case Topology::custom: read_custom(net, out, agents, guard); break;
  }
  if (out.label.empty()) out.label = std::string(core::to_string(out.topology));
}


// [network.radio]: present means on; the path loss applies once sensitivity_dbm is given
core::RadioDef read_radio(Section& net) {
  Section r = net.subsection("radio");
  core::RadioDef d;
  d.on = r.present();
  for (std::string_view k : {"range", "line_of_sight", "robots_block", "sensitivity_dbm", "tx_power_dbm",
                             "path_loss_db_at_1m", "path_loss_exponent", "shadowing_db", "wall_attenuation_db"})
    d.on = d.on || r.has(k);  // --set network.radio.range=... turns it on too
  d.range = r.number("range", d.range, 0.0, 1e300, true);
  d.line_of_sight = r.boolean("line_of_sight", d.line_of_sight);
  d.robots_block = r.boolean("robots_block", d.robots_block);
  if (d.robots_block && !d.line_of_sight)
    r.fail("robots_block", "network.radio.robots_block: robots block the line of sight; it needs line_of_sight = true");
  d.path_loss = r.has("sensitivity_dbm");
  d.sensitivity_dbm = r.number("sensitivity_dbm", d.sensitivity_dbm, -400.0, 400.0);
  d.tx_power_dbm = r.number("tx_power_dbm", d.tx_power_dbm, -400.0, 400.0);
  d.path_loss_db_at_1m = r.number("path_loss_db_at_1m", d.path_loss_db_at_1m, -400.0, 400.0);
  d.path_loss_exponent = r.number("path_loss_exponent", d.path_loss_exponent, 0.0, 20.0);
  d.shadowing_db = r.number("shadowing_db", d.shadowing_db, 0.0, 100.0);
  d.wall_attenuation_db = r.number("wall_attenuation_db", d.wall_attenuation_db, 0.0, 400.0);
  if (!d.path_loss)
    for (std::string_view k : {"tx_power_dbm", "path_loss_db_at_1m", "path_loss_exponent", "shadowing_db", "wall_attenuation_db"})
      if (r.has(k))
        r.fail(k, "network.radio." + std::string(k) + ": the path loss needs network.radio.sensitivity_dbm (the "
                      "weakest power the receiver hears)");
  r.finish();
  return d;
}

}  // namespace

NetworkParse read_network(Section& net, std::uint32_t seed, double memory_limit_gib, int ranks, bool analysis) {
  NetworkParse out;
  out.topology = choose(net, "topology", core::Topology::ring, topologies);
  out.delay = static_cast<std::int32_t>(net.integer("delay", 50, 0, max_delay));
  out.rule = choose(net, "model", core::UpdateRule::neighbor, update_rules);
  out.dimensions = static_cast<std::int32_t>(net.integer("dimensions", 1, 1, core::Consensus::max_dimensions));
  const auto agents = net.optional_integer("agents", 2, max_agents);
  out.agents = static_cast<std::int32_t>(agents.value_or(6));
  for (std::string_view k : {"rows", "cols"}) only_for(net, k, out.topology, "grid");
  for (std::string_view k : {"p", "graph_seed", "max_tries"}) only_for(net, k, out.topology, "random");
  for (std::string_view k : {"adjacency", "edges", "edges_file", "directed"}) only_for(net, k, out.topology, "custom");

  if (out.topology == core::Topology::disk) {  // its links come and go with the radio: nothing is fixed per link
    for (std::string_view k : {"delay_min", "delay_max", "link", "schedule"})
      if (net.has(k))
        net.fail(k, "network." + std::string(k) + ": topology = \"disk\" has no fixed links to give delays, losses "
                    "or a schedule of their own; the radio decides who hears whom, and delay, jitter and loss "
                    "apply to every message");
  }
  const MemoryGuard guard{net, memory_limit_gib, out.dimensions, out.delay, ranks, analysis,
                          out.topology == core::Topology::disk};
  read_graph(net, out, agents, seed, guard);
  read_schedule(net, out);
  out.links = read_links(net, out, seed);
  out.links.radio = read_radio(net);
  out.links.link_timeout = static_cast<std::int32_t>(net.integer("link_timeout", -1, 0, max_delay));
  out.links.connectivity_every = net.optional_integer("connectivity_every", 1, std::numeric_limits<std::int32_t>::max())
                                     .value_or(out.graph.agents() <= core::connectivity_dense_agents ? 1 : core::connectivity_sparse_every);
  if (out.topology == core::Topology::disk) {
    if (Section radio = net.subsection("radio"); radio.has("range") && out.links.radio.range >= 1e300)
      radio.fail("range", "network.radio.range: a disk needs a range below 1e300 (1e300 is the radio without "
                          "a range, where every pair hears each other: a complete graph's)");
    if (!out.links.radio.on || out.links.radio.range >= 1e300)
      net.fail("topology", "network.topology = \"disk\" needs a radio with a range ([network.radio] range): it "
                           "decides which pairs hear each other");
    // who is out of range is out of the sum: keeping their last values forever would make the
    // disk a complete graph of stale values
    if (!net.has("link_timeout")) out.links.link_timeout = out.links.history_depth(out.delay) + 1;
    // what its links may take beside the history, at what a disk link costs (link_bytes.cpp):
    // about 108 B a link of a 2-D swarm, 124 B under the full law, 260-390 B with jitter
    const std::int32_t depth = out.links.history_depth(out.delay);
    const double history = memory_bytes({.agents = static_cast<double>(out.agents), .dimensions = out.dimensions,
                                         .history_depth = depth, .links = 0.0, .link_window = 0.0});
    const double per_link = link_bytes({.kind = LinkKind::disk, .dimensions = out.dimensions, .window = depth + 1.0,
                                        .keep_own = out.rule == core::UpdateRule::full,
                                        .lists = out.links.jitter != core::Jitter::none || depth + 1 > 64});
    out.links.max_links = static_cast<std::int64_t>(std::max(0.0, (memory_limit_gib * 1073741824.0 - history) / per_link));
    if (out.links.loss_model == core::LossModel::gilbert_elliott)
      net.fail("loss_model", "network.loss_model: topology = \"disk\" takes Bernoulli loss (network.loss); a "
                             "Gilbert-Elliott chain per pair would have to run for all N² pairs");
  }
  out.partition = choose(net, "partition", Partition::index, partitions);
  if (out.topology == core::Topology::disk && out.partition != Partition::index)
    net.fail("partition", "network.partition: topology = \"disk\" has no fixed graph to reorder (a split disk run "
                          "gives each rank a block by index and lists the radio's pairs of its receivers)");
  if (net.has("connectivity_every") && !out.links.radio.on && out.links.link_timeout < 0)
    net.fail("connectivity_every", "network.connectivity_every: the connectivity is measured with network.radio or "
                                   "network.link_timeout (the links are fixed otherwise, and nothing would use it)");
  if (!out.schedule.empty()) schedule_masks(out);
  if (out.links.active()) {  // the history to the longest delay plus jitter, and per link the exchange's state
    const std::int32_t depth = out.links.history_depth(out.delay);
    guard(out.agents, static_cast<double>(out.graph.edge_count()), depth + 1.0, depth, 0.0,
          core::exchange_kind(out.links, out.delay) == core::ExchangeKind::windowed);
  }
  return out;
}

}  // namespace vipro::scene::detail
