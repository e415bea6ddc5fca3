#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vipro/core/connectivity.hpp"

using namespace vipro::core;

namespace {

// λ₂ of the mutual-link graph by a dense symmetric eigensolver
double dense_lambda2(const Graph& g, const std::vector<std::uint8_t>& works) {
  const std::int32_t n = g.agents();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (std::int32_t i = 0; i < n; ++i)
    for (auto e = g.offsets()[static_cast<std::size_t>(i)]; e < g.offsets()[static_cast<std::size_t>(i) + 1]; ++e) {
      const std::int32_t j = g.neighbours()[static_cast<std::size_t>(e)];
      if (j <= i || !works[static_cast<std::size_t>(e)]) continue;
      bool back = false;
      for (auto f = g.offsets()[static_cast<std::size_t>(j)]; f < g.offsets()[static_cast<std::size_t>(j) + 1]; ++f)
        back = back || (g.neighbours()[static_cast<std::size_t>(f)] == i && works[static_cast<std::size_t>(f)]);
      if (!back) continue;
      l(i, j) -= 1.0, l(j, i) -= 1.0, l(i, i) += 1.0, l(j, j) += 1.0;
    }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(l);
  return solver.eigenvalues()(1);
}

}  // namespace

TEST_CASE("λ₂ and components of the working graph against a dense eigensolver", "[core][connectivity]") {
  std::uint64_t state = 5;
  auto draw = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int connected = 0, split = 0;
  for (std::int32_t n : {2, 3, 6, 10, 30, 65}) {
    const Graph g = Graph::complete(n);
    for (int trial = 0; trial < 12; ++trial) {
      const double keep = 0.2 + 0.6 * draw();
      std::vector<std::uint8_t> works(static_cast<std::size_t>(g.edge_count()));
      for (auto& w : works) w = draw() < keep ? 1 : 0;
      const Connectivity c = connectivity(g, works, true);
      const double expected = dense_lambda2(g, works);
      INFO(n << " agents, trial " << trial);
      if (c.components > 1) {
        ++split;
        CHECK(c.lambda2 == 0.0);
        CHECK(expected == Approx(0.0).margin(1e-9));
      } else {
        ++connected;
        CHECK(c.lambda2 == Approx(expected).epsilon(1e-9).margin(1e-9));
      }
    }
  }
  CHECK(connected > 20);
  CHECK(split > 5);
  // the ring: λ₂ = 2 − 2 cos(2π/n)
  const Graph ring = Graph::ring(12);
  const std::vector<std::uint8_t> all(static_cast<std::size_t>(ring.edge_count()), 1);
  CHECK(connectivity(ring, all, true).lambda2 == Approx(2.0 - 2.0 * std::cos(6.283185307179586 / 12)).epsilon(1e-12));
  CHECK(connectivity(ring, all, true).components == 1);
  CHECK(connectivity(ring, all, true).links == 24);
}

TEST_CASE("λ₂ of a large lattice: resolved to the tolerance, or reported as not resolved, never an upper bound", "[core][connectivity]") {
  // a side x side lattice: λ₂ = 2 − 2 cos(π/side), crowded by its neighbours as side grows
  for (const std::int32_t side : {10, 30, 70}) {
    INFO("side " << side);
    const Graph g = Graph::grid(side, side);
    const std::vector<std::uint8_t> all(static_cast<std::size_t>(g.edge_count()), 1);
    const Connectivity c = connectivity(g, all, true);
    const double exact = 2.0 - 2.0 * std::cos(3.141592653589793 / side);
    if (c.lambda2_unresolved) {
      CHECK(std::isnan(c.lambda2));
    } else {
      CHECK(c.lambda2 == Approx(exact).epsilon(1e-5));
    }
    if (side == 10) CHECK_FALSE(c.lambda2_unresolved);
    if (side == 70) CHECK(c.lambda2_unresolved);  // 64 steps gave 1.84 λ₂ here; 285 still do not converge
  }
}

namespace {

// a random geometric graph (both directions of every pair within `range`), from a fixed LCG
Graph geometric_graph(std::int32_t n, double side, double range) {
  std::uint64_t state = 11;
  auto draw = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = side * draw(), y[static_cast<std::size_t>(i)] = side * draw();
  std::vector<Edge> edges;
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j)
      if (std::hypot(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)], y[static_cast<std::size_t>(i)] - y[static_cast<std::size_t>(j)]) < range)
        edges.push_back({i, j, 1.0});
  return Graph::from_edges(n, edges, false, Topology::custom);
}

}  // namespace

TEST_CASE("a meter measuring again starts λ₂ warm: the same values as a cold start, in fewer steps", "[core][connectivity]") {
  const Graph g = geometric_graph(300, 10.0, 1.6);
  std::uint64_t state = 3;
  auto draw = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  ConnectivityMeter warm(g);
  std::int64_t warm_steps = 0, cold_steps = 0;
  int resolved = 0;
  for (int round = 0; round < 12; ++round) {
    std::vector<std::uint8_t> works(static_cast<std::size_t>(g.edge_count()));
    for (auto& w : works) w = draw() < 0.97 ? 1 : 0;  // a few links down, different ones each round
    const Connectivity w = warm.measure(works, true);
    const Connectivity c = connectivity(g, works, true);
    INFO("round " << round << ", " << c.components << " components");
    if (c.components > 1) continue;
    REQUIRE_FALSE(w.lambda2_unresolved);
    REQUIRE_FALSE(c.lambda2_unresolved);
    const double expected = dense_lambda2(g, works);
    CHECK(w.lambda2 == Approx(expected).epsilon(1e-9));
    CHECK(c.lambda2 == Approx(expected).epsilon(1e-9));
    if (round > 0) warm_steps += w.lanczos_steps, cold_steps += c.lanczos_steps;
    ++resolved;
  }
  CHECK(resolved >= 8);
  INFO("Lanczos steps after the first round: warm " << warm_steps << ", cold " << cold_steps);
  CHECK(warm_steps < cold_steps);
}
