// The split run's partition (src/distributed/partition.cpp), against a brute-force reading of the
// graph: blocks cover the agents once, each agent's owner holds it, the halo is exactly the other
// blocks' agents an own agent hears, and two ranks' lists of what travels between them agree.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <vector>

#include "vipro/core/graph_order.hpp"
#include "vipro/distributed/partition.hpp"

using namespace vipro;
using distributed::HaloPlan;

namespace {

// the rows of a random directed graph with a cycle through every agent (so it is connected)
core::Graph directed_chords(std::int32_t n) {
  std::vector<core::Edge> edges;
  std::uint64_t s = 33;
  for (std::int32_t i = 0; i < n; ++i) edges.push_back({(i + 1) % n, i, 1.0});
  for (int k = 0; k < 3 * n; ++k) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const auto a = static_cast<std::int32_t>((s >> 33) % static_cast<std::uint64_t>(n));
    const auto b = static_cast<std::int32_t>((s >> 13) % static_cast<std::uint64_t>(n));
    if (a == b || (b == (a + 1) % n)) continue;
    bool dup = false;
    for (const auto& e : edges) dup = dup || (e.to == b && e.from == a);
    if (!dup) edges.push_back({b, a, 0.5 + (k % 3)});
  }
  return core::Graph::from_edges(n, edges, true, core::Topology::custom);
}

void check_plans(const core::Graph& g, int ranks, const distributed::AgentOrder& order = {}) {
  const std::int32_t n = g.agents();
  std::vector<HaloPlan> plans;
  for (int r = 0; r < ranks; ++r) plans.push_back(distributed::plan_halo(g, r, ranks, order));
  std::int32_t next = 0;
  for (int r = 0; r < ranks; ++r) {
    const HaloPlan& p = plans[static_cast<std::size_t>(r)];
    REQUIRE(p.block.begin == next);  // contiguous, in rank order, covering all
    next = p.block.end;
    CHECK(p.block.size() >= n / ranks);
    CHECK(p.block.size() <= n / ranks + 1);
    std::set<std::int32_t> own;  // the agents at the block's positions of the order
    for (std::int32_t q = p.block.begin; q < p.block.end; ++q) {
      const std::int32_t i = order.by_index() ? q : order.order()[static_cast<std::size_t>(q)];
      own.insert(i);
      CHECK(distributed::owner_of(q, n, ranks) == r);
      CHECK(p.agent(q - p.block.begin) == i);
    }
    std::set<std::int32_t> heard;
    for (std::int32_t i : own)
      for (std::int32_t j : g.neighbours(i))
        if (own.count(j) == 0) heard.insert(j);
    CHECK(std::vector<std::int32_t>(heard.begin(), heard.end()) == p.halo);
    // what r receives from q is what q sends to r, agent for agent
    for (const distributed::Peer& peer : p.peers) {
      const HaloPlan& q = plans[static_cast<std::size_t>(peer.rank)];
      const auto back = std::find_if(q.peers.begin(), q.peers.end(), [&](const auto& x) { return x.rank == r; });
      REQUIRE(back != q.peers.end());
      REQUIRE(back->send.size() == peer.receive.size());
      for (std::size_t k = 0; k < peer.receive.size(); ++k) {
        const std::int32_t global_received = p.halo[static_cast<std::size_t>(peer.receive[k] - p.block.size())];
        CHECK(global_received == q.agent(back->send[k]));
      }
    }
  }
  CHECK(next == n);
}

}  // namespace

TEST_CASE("distributed: blocks, owners and halos of a ring, a grid and a directed graph") {
  for (int ranks : {2, 3, 4, 7}) {
    check_plans(core::Graph::ring(50), ranks);
    check_plans(core::Graph::grid(9, 7), ranks);
    check_plans(directed_chords(40), ranks);
  }
}

TEST_CASE("distributed: blocks along a reverse Cuthill–McKee order of a shuffled grid, and of a directed graph") {
  // the grid 12 x 10 with its agents renamed at random
  const core::Graph grid = core::Graph::grid(12, 10);
  std::vector<std::int32_t> label(120);
  for (std::int32_t i = 0; i < 120; ++i) label[static_cast<std::size_t>(i)] = (i * 37 + 11) % 120;  // 37 is prime to 120
  std::vector<core::Edge> links;
  for (std::int32_t i = 0; i < 120; ++i)
    for (std::int32_t j : grid.neighbours(i)) links.push_back({label[static_cast<std::size_t>(i)], label[static_cast<std::size_t>(j)], 1.0});
  const core::Graph shuffled = core::Graph::from_links(120, links, true, core::Topology::custom);
  const distributed::AgentOrder order = distributed::agent_order(shuffled, true);
  std::size_t halo_index = 0, halo_rcm = 0;
  for (int ranks : {2, 3, 4}) {
    check_plans(shuffled, ranks, order);
    check_plans(directed_chords(40), ranks, distributed::agent_order(directed_chords(40), true));
    // generated graphs, whose sends come from the block's own rows (mirrored)
    check_plans(core::Graph::grid(9, 7), ranks, distributed::agent_order(core::Graph::grid(9, 7), true));
    check_plans(core::Graph::ring(50), ranks, distributed::agent_order(core::Graph::ring(50), true));
    for (int r = 0; r < ranks; ++r) {
      halo_index += distributed::plan_halo(shuffled, r, ranks).halo.size();
      halo_rcm += distributed::plan_halo(shuffled, r, ranks, order).halo.size();
    }
  }
  CHECK(halo_rcm * 3 < halo_index);  // the point of the order: a band's halo, about a row a side
  CHECK_THROWS(distributed::AgentOrder({0, 0, 1}));
  CHECK_THROWS(distributed::plan_halo(shuffled, 0, 2, distributed::AgentOrder({1, 0})));
}

TEST_CASE("distributed: a ring's block hears one agent on each side, from the two neighbour ranks") {
  const HaloPlan p = distributed::plan_halo(core::Graph::ring(12), 0, 3);
  CHECK(p.block.begin == 0);
  CHECK(p.block.end == 4);
  CHECK(p.halo == std::vector<std::int32_t>{4, 11});
  REQUIRE(p.peers.size() == 2);
  CHECK(p.peers[0].rank == 1);
  CHECK(p.peers[0].send == std::vector<std::int32_t>{3});
  CHECK(p.peers[1].rank == 2);
  CHECK(p.peers[1].send == std::vector<std::int32_t>{0});
}

TEST_CASE("distributed: the local graph keeps each own row's order and weights, and the halo hears nobody") {
  const core::Graph g = directed_chords(40);
  for (const bool rcm : {false, true}) {
    const HaloPlan p = distributed::plan_halo(g, 1, 3, distributed::agent_order(g, rcm));
    const core::Graph local = distributed::local_graph(g, p);
    REQUIRE(local.agents() == p.local_agents());
    auto global = [&](std::int32_t l) { return l < p.block.size() ? p.agent(l) : p.halo[static_cast<std::size_t>(l - p.block.size())]; };
    for (std::int32_t l = 0; l < p.block.size(); ++l) {
      const auto whole = g.neighbours(p.agent(l));
      const auto part = local.neighbours(l);
      REQUIRE(part.size() == whole.size());
      for (std::size_t k = 0; k < part.size(); ++k) {
        CHECK(global(part[k]) == whole[k]);
        CHECK(local.weights(l)[k] == g.weights(p.agent(l))[k]);
      }
    }
    for (std::int32_t l = p.block.size(); l < local.agents(); ++l) CHECK(local.neighbours(l).empty());
  }
}

namespace {

// a star of n whose hub is agent `hub`, both links of every spoke
core::Graph star_at(std::int32_t n, std::int32_t hub) {
  std::vector<core::Edge> links;
  for (std::int32_t i = 0; i < n; ++i)
    if (i != hub) links.push_back({hub, i, 1.0}), links.push_back({i, hub, 1.0});
  return core::Graph::from_links(n, links, true, core::Topology::custom);
}

std::int64_t planned_halo(const core::Graph& g, const distributed::AgentOrder& order, int ranks) {
  std::int64_t total = 0;
  for (int r = 0; r < ranks; ++r) total += static_cast<std::int64_t>(distributed::plan_halo(g, r, ranks, order).halo.size());
  return total;
}

}  // namespace

TEST_CASE("distributed: halo_agents is the plans' halos summed over the ranks") {
  for (int ranks : {2, 3, 5})
    for (const core::Graph& g : {directed_chords(40), core::Graph::grid(9, 7), star_at(30, 11), core::Graph::ring(50)}) {
      CHECK(distributed::halo_agents(g, {}, ranks) == planned_halo(g, {}, ranks));
      const distributed::AgentOrder rcm = distributed::agent_order(g, true);
      CHECK(distributed::halo_agents(g, rcm, ranks) == planned_halo(g, rcm, ranks));
    }
}

TEST_CASE("distributed: partition rcm keeps index order where RCM is not narrower, and says so") {
  // a star of 200, hub 63: index order's bandwidth 136, RCM's 198 (hub at an end), halo 101 both
  const core::Graph star = star_at(200, 63);
  const distributed::ChosenOrder kept = distributed::choose_order(star, true, 2);
  CHECK(kept.order.by_index());
  CHECK(kept.partition == "index (rcm not narrower)");
  CHECK(kept.bandwidth == 136);
  CHECK(core::bandwidth(star, distributed::agent_order(star, true).order()) > 136);
  CHECK(distributed::choose_order(star, false, 2).partition == "index");  // not asked: no reason given
  // a path in index order: RCM's bandwidth 1 too, the halo the same: not narrower
  CHECK(distributed::choose_order(core::Graph::path(40), true, 4).partition == "index (rcm not narrower)");
  // a ring: the same halo, bandwidth 2 against index order's N - 1 (the link closing it): RCM
  const distributed::ChosenOrder ring = distributed::choose_order(core::Graph::ring(50), true, 2);
  CHECK(ring.partition == "rcm");
  CHECK(ring.bandwidth == 2);
  CHECK(!ring.order.by_index());
  // a star of 199 with its hub at 62: RCM's halo (100) below index order's (101): RCM, though wider
  const core::Graph odd = star_at(199, 62);
  CHECK(distributed::halo_agents(odd, distributed::agent_order(odd, true), 2) < distributed::halo_agents(odd, {}, 2));
  CHECK(distributed::choose_order(odd, true, 2).partition == "rcm");
}
