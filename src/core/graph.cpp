#include "vipro/core/graph.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vipro/core/rng.hpp"
#include "vipro/core/stop.hpp"

namespace vipro::core {

std::string_view to_string(Topology t) {
  switch (t) {
    case Topology::ring: return "ring";
    case Topology::path: return "path";
    case Topology::star: return "star";
    case Topology::complete: return "complete";
    case Topology::disk: return "disk";
    case Topology::grid: return "grid";
    case Topology::random: return "random";
    case Topology::custom: return "custom";
  }
  return "?";
}

namespace {

void require_agents(std::string_view what, std::int32_t n, std::int32_t least) {
  if (n < least)
    throw GraphError(std::string(what) + " needs at least " + std::to_string(least) +
                     " agents, got " + std::to_string(n));
}

// undirected edge list -> both directions
std::vector<Edge> mirrored(const std::vector<Edge>& half) {
  std::vector<Edge> all;
  all.reserve(half.size() * 2);
  for (const Edge& e : half) {
    all.push_back(e);
    all.push_back({e.from, e.to, e.weight});
  }
  return all;
}

}  // namespace

Graph::Graph(std::int32_t n, std::vector<Edge> edges, bool directed, Topology kind)
    : topology_(kind), directed_(directed) {
  // sort by receiver, then sender: ascending neighbour order fixes the summation order
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.to != b.to ? a.to < b.to : a.from < b.from;
  });
  offsets_.assign(static_cast<std::size_t>(n) + 1, 0);
  neighbours_.reserve(edges.size());
  weights_.reserve(edges.size());
  for (const Edge& e : edges) {
    ++offsets_[static_cast<std::size_t>(e.to) + 1];
    neighbours_.push_back(e.from);
    weights_.push_back(e.weight);
    if (e.weight != 1.0) unit_weights_ = false;
  }
  for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
}

Graph Graph::ring(std::int32_t n) {
  require_agents("a ring", n, 3);
  std::vector<Edge> half;
  for (std::int32_t i = 0; i < n; ++i) half.push_back({i, (i + 1) % n, 1.0});
  Graph g(n, mirrored(half), false, Topology::ring);
  // the consensus kernel relies on row i being exactly [i-1, i+1] (mod n) in that order;
  // ascending order gives [1, n-1] for agent 0 and [0, n-2] for agent n-1, so lay rows out by hand
  for (std::int32_t i = 0; i < n; ++i) {
    g.neighbours_[static_cast<std::size_t>(2 * i)] = (i + n - 1) % n;
    g.neighbours_[static_cast<std::size_t>(2 * i + 1)] = (i + 1) % n;
  }
  return g;
}

Graph Graph::path(std::int32_t n) {
  require_agents("a path", n, 2);
  std::vector<Edge> half;
  for (std::int32_t i = 0; i + 1 < n; ++i) half.push_back({i, i + 1, 1.0});
  return Graph(n, mirrored(half), false, Topology::path);
}

Graph Graph::star(std::int32_t n) {
  require_agents("a star", n, 2);
  std::vector<Edge> half;
  for (std::int32_t i = 1; i < n; ++i) half.push_back({0, i, 1.0});
  return Graph(n, mirrored(half), false, Topology::star);
}

Graph Graph::complete(std::int32_t n) {
  require_agents("a complete graph", n, 2);
  if (static_cast<std::int64_t>(n) * (n - 1) > (std::int64_t{1} << 31))
    throw GraphError("a complete graph of " + std::to_string(n) +
                     " agents has more than 2^31 links; use a sparser topology");
  std::vector<Edge> half;
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j) half.push_back({i, j, 1.0});
  return Graph(n, mirrored(half), false, Topology::complete);
}

Graph Graph::disk(std::int32_t n) {
  require_agents("a disk", n, 2);
  Graph g;
  g.offsets_.assign(static_cast<std::size_t>(n) + 1, 0);
  g.topology_ = Topology::disk;
  return g;
}

void Graph::assign_rows(std::span<const std::int64_t> offsets, std::span<const std::int32_t> neighbours) {
  offsets_.assign(offsets.begin(), offsets.end());
  neighbours_.assign(neighbours.begin(), neighbours.end());
  weights_.resize(neighbours_.size(), 1.0);  // all ones: growing fills ones, shrinking keeps them
  directed_ = true;
  unit_weights_ = true;
}

Graph Graph::grid(std::int32_t rows, std::int32_t cols) {
  if (rows < 1 || cols < 1 || static_cast<std::int64_t>(rows) * cols < 2)
    throw GraphError("a grid needs rows >= 1, cols >= 1 and at least 2 agents, got " +
                     std::to_string(rows) + " x " + std::to_string(cols));
  std::vector<Edge> half;
  for (std::int32_t r = 0; r < rows; ++r)
    for (std::int32_t c = 0; c < cols; ++c) {
      const std::int32_t i = r * cols + c;
      if (c + 1 < cols) half.push_back({i, i + 1, 1.0});
      if (r + 1 < rows) half.push_back({i, i + cols, 1.0});
    }
  return Graph(rows * cols, mirrored(half), false, Topology::grid);
}

Graph Graph::erdos_renyi(std::int32_t n, double p, std::uint32_t seed, int max_tries) {
  require_agents("a random graph", n, 2);
  if (!(p > 0.0 && p <= 1.0)) throw GraphError("a random graph needs 0 < p <= 1");
  if (static_cast<std::int64_t>(n) * (n - 1) / 2 > (std::int64_t{1} << 31))
    throw GraphError("a random graph of " + std::to_string(n) +
                     " agents needs more than 2^31 draws; use a grid or a custom edge list");
  NumpyRandom rng(seed);
  // a tiny p with a huge max_tries redraws for hours: the stop check between rows ends it
  for (int attempt = 0; attempt < max_tries; ++attempt) {
    std::vector<Edge> half;
    for (std::int32_t i = 0; i < n; ++i) {
      stop::throw_if_requested();
      for (std::int32_t j = i + 1; j < n; ++j)
        if (rng.sample() < p) half.push_back({i, j, 1.0});
    }
    Graph g(n, mirrored(half), false, Topology::random);
    if (g.connected()) return g;
  }
  const double threshold = std::log(static_cast<double>(n)) / n;
  throw GraphError("random graph G(n = " + std::to_string(n) + ", p = " + std::to_string(p) +
                   ") was disconnected in all " + std::to_string(max_tries) +
                   " draws; raise p (connectivity needs p above about ln(n)/n = " +
                   std::to_string(threshold) + ") or network.max_tries");
}

Graph Graph::from_edges(std::int32_t n, std::span<const Edge> edges, bool directed, Topology kind) {
  require_agents("a graph", n, 2);
  std::vector<Edge> list;
  for (const Edge& e : edges) {
    const std::string where = "link " + std::to_string(e.to) + " <- " + std::to_string(e.from);
    if (e.to < 0 || e.to >= n || e.from < 0 || e.from >= n)
      throw GraphError(where + ": agent index out of range 0.." + std::to_string(n - 1));
    if (e.to == e.from) throw GraphError(where + ": an agent cannot be its own neighbour");
    if (!std::isfinite(e.weight) || e.weight <= 0.0)
      throw GraphError(where + ": weight must be a finite number > 0");
    list.push_back(e);
    if (!directed) list.push_back({e.from, e.to, e.weight});
  }
  Graph g(n, std::move(list), directed, kind);
  for (std::int32_t i = 0; i < n; ++i) {
    auto nb = g.neighbours(i);
    for (std::size_t k = 1; k < nb.size(); ++k)
      if (nb[k] == nb[k - 1])
        throw GraphError("link " + std::to_string(i) + " <- " + std::to_string(nb[k]) +
                         " is given twice");
  }
  if (!g.connected())
    throw GraphError(directed ? "the graph is not connected: no agent's information reaches every "
                                "other agent"
                              : "the graph is not connected: some agents can never hear from others");
  return g;
}


std::span<const double> Graph::weights(std::int32_t i) const {
  const auto b = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(i)]);
  const auto e = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(i) + 1]);
  return std::span<const double>(weights_).subspan(b, e - b);
}

double Graph::degree(std::int32_t i) const {
  double s = 0.0;
  for (double w : weights(i)) s += w;
  return s;
}

double Graph::max_degree() const {
  double m = 0.0;
  for (std::int32_t i = 0; i < agents(); ++i) m = std::max(m, degree(i));
  return m;
}

bool Graph::regular() const {
  for (std::int32_t i = 1; i < agents(); ++i)
    if (degree(i) != degree(0)) return false;
  return true;
}

bool Graph::symmetric() const {
  for (std::int32_t i = 0; i < agents(); ++i) {
    auto nb = neighbours(i);
    auto w = weights(i);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      auto back = neighbours(nb[k]);
      auto it = std::find(back.begin(), back.end(), i);
      if (it == back.end() || weights(nb[k])[static_cast<std::size_t>(it - back.begin())] != w[k])
        return false;
    }
  }
  return true;
}

bool Graph::connected() const {
  const std::int32_t n = agents();
  if (n == 0) return false;
  // information flows from neighbour j to receiver i; collect the reverse lists (who hears j)
  std::vector<std::vector<std::int32_t>> hears(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j : neighbours(i)) hears[static_cast<std::size_t>(j)].push_back(i);
  // marks everything `root`'s information reaches; returns how many were newly marked
  auto visit = [&](std::int32_t root, std::vector<char>& seen) {
    std::vector<std::int32_t> stack{root};
    seen[static_cast<std::size_t>(root)] = 1;
    std::int32_t count = 1;
    while (!stack.empty()) {
      const std::int32_t j = stack.back();
      stack.pop_back();
      for (std::int32_t i : hears[static_cast<std::size_t>(j)])
        if (!seen[static_cast<std::size_t>(i)]) {
          seen[static_cast<std::size_t>(i)] = 1;
          ++count;
          stack.push_back(i);
        }
    }
    return count;
  };
  auto reaches_all = [&](std::int32_t root) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    return visit(root, seen) == n;
  };
  if (!directed_) return reaches_all(0);
  // directed: a root exists iff the start of the last DFS tree reaches everyone (the last vertex
  // to finish is the only candidate, Kosaraju's observation); that keeps this O(N + E)
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::int32_t last = 0;
  for (std::int32_t s = 0; s < n; ++s)
    if (!seen[static_cast<std::size_t>(s)]) {
      last = s;
      visit(s, seen);
    }
  return reaches_all(last);
}

}  // namespace vipro::core
