// The split run's partition (src/distributed/partition.cpp), against a brute-force reading of the
// graph: blocks cover the agents once, each agent's owner holds it, the halo is exactly the other
// blocks' agents an own agent hears, and two ranks' lists of what travels between them agree.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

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

void check_plans(const core::Graph& g, int ranks) {
  const std::int32_t n = g.agents();
  std::vector<HaloPlan> plans;
  for (int r = 0; r < ranks; ++r) plans.push_back(distributed::plan_halo(g, r, ranks));
  std::int32_t next = 0;
  for (int r = 0; r < ranks; ++r) {
    const HaloPlan& p = plans[static_cast<std::size_t>(r)];
    REQUIRE(p.block.begin == next);  // contiguous, in rank order, covering all
    next = p.block.end;
    CHECK(p.block.size() >= n / ranks);
    CHECK(p.block.size() <= n / ranks + 1);
    for (std::int32_t i = p.block.begin; i < p.block.end; ++i) CHECK(distributed::owner_of(i, n, ranks) == r);
    std::set<std::int32_t> heard;
    for (std::int32_t i = p.block.begin; i < p.block.end; ++i)
      for (std::int32_t j : g.neighbours(i))
        if (j < p.block.begin || j >= p.block.end) heard.insert(j);
    CHECK(std::vector<std::int32_t>(heard.begin(), heard.end()) == p.halo);
    // what r receives from q is what q sends to r, agent for agent
    for (const distributed::Peer& peer : p.peers) {
      const HaloPlan& q = plans[static_cast<std::size_t>(peer.rank)];
      const auto back = std::find_if(q.peers.begin(), q.peers.end(), [&](const auto& x) { return x.rank == r; });
      REQUIRE(back != q.peers.end());
      REQUIRE(back->send.size() == peer.receive.size());
      for (std::size_t k = 0; k < peer.receive.size(); ++k) {
        const std::int32_t global_received = p.halo[static_cast<std::size_t>(peer.receive[k] - p.block.size())];
        CHECK(global_received == q.block.begin + back->send[k]);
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
  const HaloPlan p = distributed::plan_halo(g, 1, 3);
  const core::Graph local = distributed::local_graph(g, p);
  REQUIRE(local.agents() == p.local_agents());
  auto global = [&](std::int32_t l) {
    return l < p.block.size() ? p.block.begin + l : p.halo[static_cast<std::size_t>(l - p.block.size())];
  };
  for (std::int32_t l = 0; l < p.block.size(); ++l) {
    const auto whole = g.neighbours(p.block.begin + l);
    const auto part = local.neighbours(l);
    REQUIRE(part.size() == whole.size());
    for (std::size_t k = 0; k < part.size(); ++k) {
      CHECK(global(part[k]) == whole[k]);
      CHECK(local.weights(l)[k] == g.weights(p.block.begin + l)[k]);
    }
  }
  for (std::int32_t l = p.block.size(); l < local.agents(); ++l) CHECK(local.neighbours(l).empty());
}
