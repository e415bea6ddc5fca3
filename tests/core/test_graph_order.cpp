// Reverse Cuthill–McKee (core/graph_order.hpp): a permutation of the agents, a function of the
// graph alone, and it undoes a shuffle: a path, a ring and a grid numbered at random get back the
// bandwidth of their natural numbering, or near it. scipy's own order is compared in
// tests/validation/test_rcm_bandwidth.py.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "vipro/core/graph_order.hpp"

using namespace vipro::core;

namespace {

// g's links with its agents renamed: agent i of g is label[i]
Graph relabelled(const Graph& g, const std::vector<std::int32_t>& label) {
  std::vector<Edge> links;
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int32_t j : g.neighbours(i))
      links.push_back({label[static_cast<std::size_t>(i)], label[static_cast<std::size_t>(j)], 1.0});
  return Graph::from_links(g.agents(), links, true, Topology::custom);  // both ways, as g lists them
}

std::vector<std::int32_t> shuffled_labels(std::int32_t n, unsigned seed) {
  std::vector<std::int32_t> label(static_cast<std::size_t>(n));
  std::iota(label.begin(), label.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(label.begin(), label.end(), rng);
  return label;
}

// the rows of a graph of any links (from_links refuses a graph that is not connected)
Graph rows_of(std::int32_t n, std::vector<Edge> links) {
  std::stable_sort(links.begin(), links.end(), [](const Edge& a, const Edge& b) { return a.to < b.to; });
  std::vector<std::int64_t> offsets(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::int32_t> from;
  for (const Edge& e : links) ++offsets[static_cast<std::size_t>(e.to) + 1], from.push_back(e.from);
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) offsets[i + 1] += offsets[i];
  return Graph::from_rows(std::move(offsets), std::move(from), std::vector<double>(links.size(), 1.0));
}

bool is_permutation_of_agents(const std::vector<std::int32_t>& order, std::int32_t n) {
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int32_t> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  return sorted == all;
}

}  // namespace

TEST_CASE("the bandwidth of index order and of a given order", "[graph_order]") {
  CHECK(bandwidth(Graph::path(10)) == 1);
  CHECK(bandwidth(Graph::ring(10)) == 9);   // 0 and 9 are linked
  CHECK(bandwidth(Graph::grid(4, 7)) == 7);  // a row apart
  // the ring laid out 0, 1, 9, 2, 8, ... (each agent beside its two neighbours but for the ends)
  const std::vector<std::int32_t> zigzag{0, 1, 9, 2, 8, 3, 7, 4, 6, 5};
  CHECK(bandwidth(Graph::ring(10), zigzag) == 2);
  CHECK_THROWS(bandwidth(Graph::ring(10), std::vector<std::int32_t>{0, 1}));
}

TEST_CASE("reverse Cuthill–McKee undoes a shuffle of a path, a ring and a grid", "[graph_order]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Graph path = relabelled(Graph::path(200), shuffled_labels(200, seed));
    const Graph ring = relabelled(Graph::ring(201), shuffled_labels(201, seed));
    const Graph grid = relabelled(Graph::grid(30, 40), shuffled_labels(1200, seed));
    INFO("seed " << seed);
    REQUIRE(bandwidth(grid) > 500);  // the shuffle did spread it
    const auto p = reverse_cuthill_mckee(path), r = reverse_cuthill_mckee(ring), g = reverse_cuthill_mckee(grid);
    CHECK(is_permutation_of_agents(p, 200));
    CHECK(is_permutation_of_agents(r, 201));
    CHECK(is_permutation_of_agents(g, 1200));
    CHECK(bandwidth(path, p) == 1);  // from an end, one agent after the other
    CHECK(bandwidth(ring, r) == 2);  // both ways round from a start
    // a grid numbered by anti-diagonals: the longest diagonal of the 30 x 40 grid, 30, or one more
    CHECK(bandwidth(grid, g) >= 30);
    CHECK(bandwidth(grid, g) <= 31);
  }
}

TEST_CASE("reverse Cuthill–McKee is a function of the graph, over every component and a directed graph's links", "[graph_order]") {
  // three components (a path, a grid, a lone agent) in one shuffled numbering, directed one way
  std::vector<Edge> links;
  for (std::int32_t i = 0; i + 1 < 50; ++i) links.push_back({i + 1, i, 1.0});  // a directed path 0 -> 1 -> ... -> 49
  const Graph grid = Graph::grid(8, 9);
  for (std::int32_t i = 0; i < grid.agents(); ++i)
    for (std::int32_t j : grid.neighbours(i)) links.push_back({50 + i, 50 + j, 1.0});
  const std::int32_t n = 50 + 72 + 1;
  const std::vector<std::int32_t> label = shuffled_labels(n, 9);
  std::vector<Edge> renamed;
  for (const Edge& e : links)
    renamed.push_back({label[static_cast<std::size_t>(e.to)], label[static_cast<std::size_t>(e.from)], 1.0});
  const Graph g = rows_of(n, renamed);
  const std::vector<std::int32_t> order = reverse_cuthill_mckee(g);
  CHECK(is_permutation_of_agents(order, n));
  CHECK(order == reverse_cuthill_mckee(g));
  CHECK(bandwidth(g, order) <= 9);  // the grid's 8 or 9; the directed path counts both ways: 1
  // each component is one run of positions: no link joins two agents far apart, and the lone
  // agent is somewhere
  std::vector<std::int32_t> position(static_cast<std::size_t>(n));
  for (std::size_t p = 0; p < order.size(); ++p) position[static_cast<std::size_t>(order[p])] = static_cast<std::int32_t>(p);
  auto span_of = [&](std::int32_t first, std::int32_t count) {
    std::int32_t lo = n, hi = -1;
    for (std::int32_t i = first; i < first + count; ++i) {
      lo = std::min(lo, position[static_cast<std::size_t>(label[static_cast<std::size_t>(i)])]);
      hi = std::max(hi, position[static_cast<std::size_t>(label[static_cast<std::size_t>(i)])]);
    }
    return hi - lo + 1;
  };
  CHECK(span_of(0, 50) == 50);
  CHECK(span_of(50, 72) == 72);
  CHECK(reverse_cuthill_mckee(rows_of(3, {})) == std::vector<std::int32_t>{2, 1, 0});  // lone agents: reversed index order
}
