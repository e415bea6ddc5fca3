// Blocks along an order, the halo each block needs, and the block's local graph (partition.hpp).
#include "vipro/distributed/partition.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

#include "vipro/core/graph_order.hpp"

namespace vipro::distributed {

Block block_of(std::int32_t agents, int rank, int ranks) {
  const auto n = static_cast<std::int64_t>(agents);
  return {static_cast<std::int32_t>(n * rank / ranks), static_cast<std::int32_t>(n * (rank + 1) / ranks)};
}

int owner_of(std::int32_t position, std::int32_t agents, int ranks) {
  // the largest r with floor(N r / R) <= p, i.e. r < (p + 1) R / N
  return static_cast<int>(((static_cast<std::int64_t>(position) + 1) * ranks - 1) / agents);
}

AgentOrder::AgentOrder(std::vector<std::int32_t> order) : order_(std::move(order)), position_(order_.size(), -1) {
  for (std::size_t p = 0; p < order_.size(); ++p) {
    const std::int32_t a = order_[p];
    if (a < 0 || static_cast<std::size_t>(a) >= order_.size() || position_[static_cast<std::size_t>(a)] >= 0)
      throw std::invalid_argument("AgentOrder: not a permutation of the agents");
    position_[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(p);
  }
}

AgentOrder agent_order(const core::Graph& g, bool reverse_cuthill_mckee) {
  return reverse_cuthill_mckee ? AgentOrder(core::reverse_cuthill_mckee(g)) : AgentOrder();
}

std::int64_t halo_agents(const core::Graph& g, const AgentOrder& order, int ranks) {
  // the positions in order: a rank's block is a run of them, so one mark per agent (the last rank
  // that counted it) finds each rank's distinct outside senders in one pass over the links
  const std::int32_t n = g.agents();
  std::vector<int> counted_by(static_cast<std::size_t>(n), -1);
  std::int64_t total = 0;
  for (std::int32_t p = 0; p < n; ++p) {
    const int q = owner_of(p, n, ranks);
    for (std::int32_t j : g.neighbours(order.agent_at(p)))
      if (order.owner(j, n, ranks) != q && counted_by[static_cast<std::size_t>(j)] != q)
        counted_by[static_cast<std::size_t>(j)] = q, ++total;
  }
  return total;
}

ChosenOrder choose_order(const core::Graph& g, bool reverse_cuthill_mckee, int ranks) {
  ChosenOrder index{.order = AgentOrder(), .partition = "index", .bandwidth = core::bandwidth(g, {})};
  if (!reverse_cuthill_mckee) return index;
  AgentOrder rcm = agent_order(g, true);
  const std::int64_t rcm_halo = halo_agents(g, rcm, ranks), index_halo = halo_agents(g, index.order, ranks);
  const std::int64_t rcm_bandwidth = core::bandwidth(g, rcm.order());
  if (rcm_halo < index_halo || (rcm_halo == index_halo && rcm_bandwidth < index.bandwidth))
    return {.order = std::move(rcm), .partition = "rcm", .bandwidth = rcm_bandwidth};
  index.partition = "index (rcm not narrower)";
  return index;
}

namespace {

// own agents (global ids) that rank `q`'s agents hear, ascending. The generated undirected graphs
// list every link both ways, so the block's own rows tell it; any other graph's rows of the other
// blocks are read (custom graphs come from files, small enough for each rank to read whole).
std::map<int, std::vector<std::int32_t>> sends(const core::Graph& g, const HaloPlan& plan, const AgentOrder& order,
                                               int rank, int ranks) {
  std::map<int, std::vector<std::int32_t>> out;
  const std::int32_t n = g.agents();
  const core::Topology t = g.topology();
  const bool mirrored = !g.directed() && (t == core::Topology::ring || t == core::Topology::path ||
                                          t == core::Topology::grid || t == core::Topology::complete ||
                                          t == core::Topology::star);
  if (mirrored) {
    for (std::int32_t l = 0; l < plan.block.size(); ++l) {
      const std::int32_t j = plan.agent(l);
      for (std::int32_t i : g.neighbours(j))
        if (const int q = order.owner(i, n, ranks); q != rank) out[q].push_back(j);
    }
  } else {
    for (std::int32_t i = 0; i < n; ++i) {
      const int q = order.owner(i, n, ranks);
      if (q == rank) continue;
      for (std::int32_t j : g.neighbours(i))
        if (order.owner(j, n, ranks) == rank) out[q].push_back(j);
    }
  }
  for (auto& [q, list] : out) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return out;
}

}  // namespace

HaloPlan plan_halo(const core::Graph& g, int rank, int ranks, const AgentOrder& order) {
  const std::int32_t n = g.agents();
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("plan_halo: no such rank");
  if (!order.by_index() && order.order().size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("plan_halo: the order is not of this graph's agents");
  HaloPlan plan;
  plan.block = block_of(n, rank, ranks);
  if (!order.by_index())
    plan.own.assign(order.order().begin() + plan.block.begin, order.order().begin() + plan.block.end);
  for (std::int32_t l = 0; l < plan.block.size(); ++l)
    for (std::int32_t j : g.neighbours(plan.agent(l)))
      if (order.owner(j, n, ranks) != rank) plan.halo.push_back(j);
  std::sort(plan.halo.begin(), plan.halo.end());
  plan.halo.erase(std::unique(plan.halo.begin(), plan.halo.end()), plan.halo.end());

  std::map<int, Peer> peers;
  for (std::size_t h = 0; h < plan.halo.size(); ++h) {
    const int q = order.owner(plan.halo[h], n, ranks);
    peers[q].rank = q;
    peers[q].receive.push_back(plan.block.size() + static_cast<std::int32_t>(h));
  }
  for (auto& [q, list] : sends(g, plan, order, rank, ranks)) {
    peers[q].rank = q;
    for (std::int32_t j : list) peers[q].send.push_back(order.position_of(j) - plan.block.begin);
  }
  for (auto& [q, p] : peers) plan.peers.push_back(std::move(p));
  return plan;
}

core::Graph local_graph(const core::Graph& g, const HaloPlan& plan) {
  // the own agents by global id (a block of a reordered graph is not a range of them)
  std::vector<std::pair<std::int32_t, std::int32_t>> own_local;
  for (std::size_t l = 0; l < plan.own.size(); ++l) own_local.emplace_back(plan.own[l], static_cast<std::int32_t>(l));
  std::sort(own_local.begin(), own_local.end());
  auto local_id = [&](std::int32_t j) {
    if (plan.own.empty() && j >= plan.block.begin && j < plan.block.end) return j - plan.block.begin;
    if (!plan.own.empty()) {
      const auto at = std::lower_bound(own_local.begin(), own_local.end(), std::make_pair(j, std::int32_t{0}));
      if (at != own_local.end() && at->first == j) return at->second;
    }
    const auto at = std::lower_bound(plan.halo.begin(), plan.halo.end(), j);
    return plan.block.size() + static_cast<std::int32_t>(at - plan.halo.begin());
  };
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> neighbours;
  std::vector<double> weights;
  for (std::int32_t l = 0; l < plan.block.size(); ++l) {
    const std::int32_t i = plan.agent(l);
    const auto row = g.neighbours(i);
    const auto w = g.weights(i);
    for (std::size_t k = 0; k < row.size(); ++k) {
      neighbours.push_back(local_id(row[k]));
      weights.push_back(w[k]);
    }
    offsets.push_back(static_cast<std::int64_t>(neighbours.size()));
  }
  offsets.resize(offsets.size() + plan.halo.size(), offsets.back());  // the halo hears nobody
  return core::Graph::from_rows(std::move(offsets), std::move(neighbours), std::move(weights));
}

}  // namespace vipro::distributed
