#include "vipro/core/graph.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vipro/core/assert.hpp"
#include "vipro/core/rng.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/core/large_pages.hpp"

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

// The CSR of a generated topology, row by row: row(i, push) pushes receiver i's senders in the order
// the sum takes them (ascending, but for the ring's [i-1, i+1]). Linear in the links, with no edge
// list and no sort, so that a ring of 10^6 agents costs its two arrays and nothing more.
template <class Row>
std::pair<std::vector<std::int64_t>, std::vector<std::int32_t>> rows_of(std::int32_t n, std::int64_t links, Row row) {
  // fresh buffers advised for huge pages before their first write (large_pages.hpp)
  std::vector<std::int64_t> offsets;
  reserve_on_huge_pages(offsets, static_cast<std::size_t>(n) + 1);
  offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::int32_t> neighbours;
  reserve_on_huge_pages(neighbours, static_cast<std::size_t>(links));
  auto push = [&](std::int32_t j) { neighbours.push_back(j); };
  for (std::int32_t i = 0; i < n; ++i) {
    row(i, push);
    offsets[static_cast<std::size_t>(i) + 1] = static_cast<std::int64_t>(neighbours.size());
  }
  return {std::move(offsets), std::move(neighbours)};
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

Graph::Graph(std::int32_t n, std::vector<Edge> edges, bool directed, Topology kind, bool sorted_senders)
    : topology_(kind), directed_(directed) {
  // sort by receiver, then sender: ascending neighbour order fixes the summation order (or, from
  // from_links, by receiver alone: the order given, which fixes it as well)
  if (sorted_senders)
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
      return a.to != b.to ? a.to < b.to : a.from < b.from;
    });
  else
    std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.to < b.to; });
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
  check_rows();
}

Graph::Graph(std::vector<std::int64_t> offsets, std::vector<std::int32_t> neighbours, Topology kind)
    : offsets_(std::move(offsets)), neighbours_(std::move(neighbours)), topology_(kind) {
  reserve_on_huge_pages(weights_, neighbours_.size());
  weights_.assign(neighbours_.size(), 1.0);
  check_rows();
}

Graph Graph::from_rows(std::vector<std::int64_t> offsets, std::vector<std::int32_t> neighbours,
                       std::vector<double> weights) {
  if (offsets.empty() || offsets.front() != 0 || offsets.back() != static_cast<std::int64_t>(neighbours.size()) ||
      weights.size() != neighbours.size())
    throw GraphError("from_rows: offsets from 0 to the link count, one weight per link");
  Graph g;
  g.offsets_ = std::move(offsets);
  g.neighbours_ = std::move(neighbours);
  g.weights_ = std::move(weights);
  g.directed_ = true;
  for (double w : g.weights_)
    if (w != 1.0) g.unit_weights_ = false;
  g.check_rows();
  return g;
}

void Graph::check_rows() const {
  VIPRO_ASSERT(!offsets_.empty() && offsets_.front() == 0, "a graph's offsets start at 0");
  VIPRO_ASSERT(offsets_.back() == static_cast<std::int64_t>(neighbours_.size()), "the last offset is the link count");
  VIPRO_ASSERT(weights_.size() == neighbours_.size(), "one weight per link");
  for (std::size_t i = 1; i < offsets_.size(); ++i) VIPRO_ASSERT(offsets_[i - 1] <= offsets_[i], "offsets rise");
  for (std::int32_t j : neighbours_) VIPRO_ASSERT(j >= 0 && j < agents(), "a sender is an agent");
}

Graph Graph::ring(std::int32_t n) {
  require_agents("a ring", n, 3);
  // the consensus kernel relies on row i being exactly [i-1, i+1] (mod n) in that order
  auto [offsets, neighbours] = rows_of(n, 2 * static_cast<std::int64_t>(n), [n](std::int32_t i, auto push) {
    push((i + n - 1) % n);
    push((i + 1) % n);
  });
  return Graph(std::move(offsets), std::move(neighbours), Topology::ring);
}

Graph Graph::path(std::int32_t n) {
  require_agents("a path", n, 2);
  auto [offsets, neighbours] = rows_of(n, 2 * (static_cast<std::int64_t>(n) - 1), [n](std::int32_t i, auto push) {
    if (i > 0) push(i - 1);
    if (i + 1 < n) push(i + 1);
  });
  return Graph(std::move(offsets), std::move(neighbours), Topology::path);
}

Graph Graph::star(std::int32_t n) {
  require_agents("a star", n, 2);
  auto [offsets, neighbours] = rows_of(n, 2 * (static_cast<std::int64_t>(n) - 1), [n](std::int32_t i, auto push) {
    if (i > 0) return push(0);
    for (std::int32_t j = 1; j < n; ++j) push(j);
  });
  return Graph(std::move(offsets), std::move(neighbours), Topology::star);
}

Graph Graph::complete(std::int32_t n) {
  require_agents("a complete graph", n, 2);
  if (static_cast<std::int64_t>(n) * (n - 1) > (std::int64_t{1} << 31))
    throw GraphError("a complete graph of " + std::to_string(n) +
                     " agents has more than 2^31 links; use a sparser topology");
  auto [offsets, neighbours] = rows_of(n, static_cast<std::int64_t>(n) * (n - 1), [n](std::int32_t i, auto push) {
    for (std::int32_t j = 0; j < n; ++j)
      if (j != i) push(j);
  });
  return Graph(std::move(offsets), std::move(neighbours), Topology::complete);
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
  check_rows();
}

void Graph::swap_rows(std::vector<std::int64_t>& offsets, std::vector<std::int32_t>& neighbours) {
  offsets_.swap(offsets);
  neighbours_.swap(neighbours);
  resize_on_huge_pages(weights_, neighbours_.size(), 1.0);
  directed_ = true;
  unit_weights_ = true;
  check_rows();
}

Graph Graph::grid(std::int32_t rows, std::int32_t cols) {
  if (rows < 1 || cols < 1 || static_cast<std::int64_t>(rows) * cols < 2)
    throw GraphError("a grid needs rows >= 1, cols >= 1 and at least 2 agents, got " +
                     std::to_string(rows) + " x " + std::to_string(cols));
  const std::int64_t links = 2 * (static_cast<std::int64_t>(rows) * (cols - 1) + static_cast<std::int64_t>(cols) * (rows - 1));
  auto [offsets, neighbours] = rows_of(rows * cols, links, [rows, cols](std::int32_t i, auto push) {
    const std::int32_t r = i / cols, c = i % cols;  // senders in ascending order: up, left, right, down
    if (r > 0) push(i - cols);
    if (c > 0) push(i - 1);
    if (c + 1 < cols) push(i + 1);
    if (r + 1 < rows) push(i + cols);
  });
  return Graph(std::move(offsets), std::move(neighbours), Topology::grid);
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

void Graph::check_links(std::int32_t n, std::span<const Edge> edges) {
  for (const Edge& e : edges) {
    const std::string where = "link " + std::to_string(e.to) + " <- " + std::to_string(e.from);
    if (e.to < 0 || e.to >= n || e.from < 0 || e.from >= n)
      throw GraphError(where + ": agent index out of range 0.." + std::to_string(n - 1));
    if (e.to == e.from) throw GraphError(where + ": an agent cannot be its own neighbour");
    if (!std::isfinite(e.weight) || e.weight <= 0.0)
      throw GraphError(where + ": weight must be a finite number > 0");
  }
}

void Graph::check_duplicates_and_connected() const {
  std::vector<std::int32_t> row;
  for (std::int32_t i = 0; i < agents(); ++i) {
    const auto nb = neighbours(i);
    row.assign(nb.begin(), nb.end());
    std::sort(row.begin(), row.end());  // from_links keeps a row's order: sort a copy to find a repeat
    for (std::size_t k = 1; k < row.size(); ++k)
      if (row[k] == row[k - 1])
        throw GraphError("link " + std::to_string(i) + " <- " + std::to_string(row[k]) + " is given twice");
  }
  if (!connected())
    throw GraphError(directed_ ? "the graph is not connected: no agent's information reaches every "
                                 "other agent"
                               : "the graph is not connected: some agents can never hear from others");
}

Graph Graph::from_edges(std::int32_t n, std::span<const Edge> edges, bool directed, Topology kind) {
  require_agents("a graph", n, 2);
  check_links(n, edges);
  std::vector<Edge> list;
  for (const Edge& e : edges) {
    list.push_back(e);
    if (!directed) list.push_back({e.from, e.to, e.weight});
  }
  Graph g(n, std::move(list), directed, kind);
  g.check_duplicates_and_connected();
  return g;
}

Graph Graph::from_links(std::int32_t n, std::span<const Edge> links, bool directed, Topology kind) {
  require_agents("a graph", n, 2);
  check_links(n, links);
  Graph g(n, std::vector<Edge>(links.begin(), links.end()), directed, kind, false);
  g.check_duplicates_and_connected();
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
