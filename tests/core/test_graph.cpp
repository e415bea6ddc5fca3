#include <catch2/catch.hpp>
#include <vector>

#include "vipro/core/graph.hpp"

using namespace vipro::core;

namespace {
std::vector<std::int32_t> nb(const Graph& g, std::int32_t i) {
  auto s = g.neighbours(i);
  return {s.begin(), s.end()};
}
}  // namespace

TEST_CASE("ring lists i-1 then i+1 for every agent", "[graph]") {
  const Graph g = Graph::ring(6);
  CHECK(g.agents() == 6);
  CHECK(g.edge_count() == 12);
  CHECK(nb(g, 0) == std::vector<std::int32_t>{5, 1});
  CHECK(nb(g, 3) == std::vector<std::int32_t>{2, 4});
  CHECK(nb(g, 5) == std::vector<std::int32_t>{4, 0});
  CHECK(g.regular());
  CHECK(g.symmetric());
  CHECK(g.connected());
  CHECK(g.unit_weights());
  CHECK_THROWS_AS(Graph::ring(2), GraphError);
}

TEST_CASE("path, star, complete and grid have the degrees their shapes give", "[graph]") {
  const Graph p = Graph::path(4);
  CHECK(nb(p, 0) == std::vector<std::int32_t>{1});
  CHECK(nb(p, 2) == std::vector<std::int32_t>{1, 3});
  CHECK_FALSE(p.regular());

  const Graph s = Graph::star(5);
  CHECK(s.degree(0) == 4.0);
  CHECK(s.degree(3) == 1.0);

  const Graph c = Graph::complete(5);
  CHECK(c.edge_count() == 20);
  CHECK(c.regular());
  CHECK(c.max_degree() == 4.0);

  const Graph g = Graph::grid(3, 4);  // corners 2, edges 3, interior 4
  CHECK(g.agents() == 12);
  CHECK(g.degree(0) == 2.0);
  CHECK(g.degree(1) == 3.0);
  CHECK(g.degree(5) == 4.0);
  CHECK(nb(g, 5) == std::vector<std::int32_t>{1, 4, 6, 9});
  CHECK(g.connected());
}

TEST_CASE("Erdős–Rényi graphs are seeded, connected, and fail clearly when p is hopeless", "[graph]") {
  const Graph a = Graph::erdos_renyi(40, 0.2, 11, 100);
  const Graph b = Graph::erdos_renyi(40, 0.2, 11, 100);
  const Graph c = Graph::erdos_renyi(40, 0.2, 12, 100);
  CHECK(a.connected());
  CHECK(std::vector<std::int32_t>(a.neighbours().begin(), a.neighbours().end()) ==
        std::vector<std::int32_t>(b.neighbours().begin(), b.neighbours().end()));
  CHECK(std::vector<std::int32_t>(a.neighbours().begin(), a.neighbours().end()) !=
        std::vector<std::int32_t>(c.neighbours().begin(), c.neighbours().end()));
  CHECK(a.symmetric());
  CHECK_THROWS_WITH(Graph::erdos_renyi(200, 0.001, 1, 5),
                    Catch::Contains("disconnected in all 5 draws") && Catch::Contains("ln(n)/n"));
}

TEST_CASE("custom edge lists: mirrored, weighted, checked", "[graph]") {
  const std::vector<Edge> tri{{1, 0, 2.0}, {2, 1, 0.5}};
  const Graph g = Graph::from_edges(3, tri, false, Topology::custom);
  CHECK(g.symmetric());
  CHECK(g.degree(1) == 2.5);
  CHECK_FALSE(g.unit_weights());

  const std::vector<Edge> split{{1, 0, 1.0}, {3, 2, 1.0}};
  CHECK_THROWS_WITH(Graph::from_edges(4, split, false, Topology::custom), Catch::Contains("not connected"));
  const std::vector<Edge> twice{{1, 0, 1.0}, {0, 1, 1.0}};
  CHECK_THROWS_WITH(Graph::from_edges(2, twice, false, Topology::custom), Catch::Contains("given twice"));
  const std::vector<Edge> self{{1, 1, 1.0}};
  CHECK_THROWS_WITH(Graph::from_edges(2, self, false, Topology::custom), Catch::Contains("own neighbour"));
  const std::vector<Edge> heavy{{1, 0, -1.0}};
  CHECK_THROWS_WITH(Graph::from_edges(2, heavy, false, Topology::custom), Catch::Contains("weight"));
}

TEST_CASE("directed graphs need an agent whose information reaches everyone", "[graph]") {
  // 0 -> 1 -> 2: agent 0 is a root
  const std::vector<Edge> chain{{1, 0, 1.0}, {2, 1, 1.0}};
  const Graph g = Graph::from_edges(3, chain, true, Topology::custom);
  CHECK(g.connected());
  CHECK_FALSE(g.symmetric());
  CHECK(g.neighbours(0).empty());
  // 0 -> 2 <- 1: two sources, nobody reaches both 0 and 1
  const std::vector<Edge> vee{{2, 0, 1.0}, {2, 1, 1.0}};
  CHECK_THROWS_WITH(Graph::from_edges(3, vee, true, Topology::custom), Catch::Contains("reaches every"));
}
