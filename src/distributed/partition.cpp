// Contiguous blocks, the halo each block needs, and the block's local graph (partition.hpp).
#include "vipro/distributed/partition.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace vipro::distributed {

Block block_of(std::int32_t agents, int rank, int ranks) {
  const auto n = static_cast<std::int64_t>(agents);
  return {static_cast<std::int32_t>(n * rank / ranks), static_cast<std::int32_t>(n * (rank + 1) / ranks)};
}

int owner_of(std::int32_t agent, std::int32_t agents, int ranks) {
  // the largest r with floor(N r / R) <= i, i.e. r < (i + 1) R / N
  return static_cast<int>(((static_cast<std::int64_t>(agent) + 1) * ranks - 1) / agents);
}

namespace {

// own agents that rank `q`'s agents hear, ascending. The generated undirected graphs list every
// link both ways, so the block's own rows tell it; any other graph's rows of the other blocks are
// read (custom graphs come from files, small enough for each rank to read whole).
std::map<int, std::vector<std::int32_t>> sends(const core::Graph& g, const Block& own, int rank, int ranks) {
  std::map<int, std::vector<std::int32_t>> out;
  const std::int32_t n = g.agents();
  const core::Topology t = g.topology();
  const bool mirrored = !g.directed() && (t == core::Topology::ring || t == core::Topology::path ||
                                          t == core::Topology::grid || t == core::Topology::complete ||
                                          t == core::Topology::star);
  if (mirrored) {
    for (std::int32_t j = own.begin; j < own.end; ++j)
      for (std::int32_t i : g.neighbours(j))
        if (const int q = owner_of(i, n, ranks); q != rank) out[q].push_back(j);
  } else {
    for (std::int32_t i = 0; i < n; ++i) {
      const int q = owner_of(i, n, ranks);
      if (q == rank) continue;
      for (std::int32_t j : g.neighbours(i))
        if (j >= own.begin && j < own.end) out[q].push_back(j);
    }
  }
  for (auto& [q, list] : out) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return out;
}

}  // namespace

HaloPlan plan_halo(const core::Graph& g, int rank, int ranks) {
  const std::int32_t n = g.agents();
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("plan_halo: no such rank");
  HaloPlan plan;
  plan.block = block_of(n, rank, ranks);
  for (std::int32_t i = plan.block.begin; i < plan.block.end; ++i)
    for (std::int32_t j : g.neighbours(i))
      if (j < plan.block.begin || j >= plan.block.end) plan.halo.push_back(j);
  std::sort(plan.halo.begin(), plan.halo.end());
  plan.halo.erase(std::unique(plan.halo.begin(), plan.halo.end()), plan.halo.end());

  std::map<int, Peer> peers;
  for (std::size_t h = 0; h < plan.halo.size(); ++h) {
    const int q = owner_of(plan.halo[h], n, ranks);
    peers[q].rank = q;
    peers[q].receive.push_back(plan.block.size() + static_cast<std::int32_t>(h));
  }
  for (auto& [q, list] : sends(g, plan.block, rank, ranks)) {
    peers[q].rank = q;
    for (std::int32_t j : list) peers[q].send.push_back(j - plan.block.begin);
  }
  for (auto& [q, p] : peers) plan.peers.push_back(std::move(p));
  return plan;
}

core::Graph local_graph(const core::Graph& g, const HaloPlan& plan) {
  auto local_id = [&](std::int32_t j) {
    if (j >= plan.block.begin && j < plan.block.end) return j - plan.block.begin;
    const auto at = std::lower_bound(plan.halo.begin(), plan.halo.end(), j);
    return plan.block.size() + static_cast<std::int32_t>(at - plan.halo.begin());
  };
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> neighbours;
  std::vector<double> weights;
  for (std::int32_t i = plan.block.begin; i < plan.block.end; ++i) {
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
