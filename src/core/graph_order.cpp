// Reverse Cuthill–McKee and the bandwidth of an order (graph_order.hpp).
#include "vipro/core/graph_order.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace vipro::core {

namespace {

// the undirected graph under g, as sorted rows without repeats or self-links
struct Undirected {
  std::vector<std::int64_t> offsets;
  std::vector<std::int32_t> adjacent;
  std::span<const std::int32_t> row(std::int32_t i) const {
    const auto b = offsets[static_cast<std::size_t>(i)], e = offsets[static_cast<std::size_t>(i) + 1];
    return {adjacent.data() + b, static_cast<std::size_t>(e - b)};
  }
  std::int64_t degree(std::int32_t i) const {
    return offsets[static_cast<std::size_t>(i) + 1] - offsets[static_cast<std::size_t>(i)];
  }
};

Undirected undirected(const Graph& g) {
  const auto n = static_cast<std::size_t>(g.agents());
  std::vector<std::int64_t> count(n + 1, 0);
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int32_t j : g.neighbours(i))
      if (j != i) ++count[static_cast<std::size_t>(i) + 1], ++count[static_cast<std::size_t>(j) + 1];
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<std::int32_t> both(static_cast<std::size_t>(count[n]));
  std::vector<std::int64_t> at(count.begin(), count.end() - 1);
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int32_t j : g.neighbours(i))
      if (j != i) both[static_cast<std::size_t>(at[static_cast<std::size_t>(i)]++)] = j,
                  both[static_cast<std::size_t>(at[static_cast<std::size_t>(j)]++)] = i;
  // sort each row and drop the repeats (a link listed both ways, an undirected graph's two halves)
  Undirected u;
  u.offsets.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = both.begin() + count[i], e = both.begin() + count[i + 1];
    std::sort(b, e);
    const auto last = std::unique(b, e);
    u.adjacent.insert(u.adjacent.end(), b, last);
    u.offsets.push_back(static_cast<std::int64_t>(u.adjacent.size()));
  }
  return u;
}

// Breadth-first search from `start` over the agents not yet numbered (numbered[i] false),
// appending them to `out` level by level, each agent's new neighbours in increasing degree (ties:
// lower index). Returns the number of levels. `mark` is scratch: agents reached get `stamp`.
std::int32_t search(const Undirected& u, std::int32_t start, const std::vector<char>& numbered,
                    std::vector<std::int32_t>& mark, std::int32_t stamp, std::vector<std::int32_t>& out,
                    std::vector<std::int32_t>& last_level) {
  const std::size_t first = out.size();
  out.push_back(start);
  mark[static_cast<std::size_t>(start)] = stamp;
  std::int32_t levels = 0;
  std::vector<std::int32_t> fresh;
  for (std::size_t level_begin = first; level_begin < out.size();) {
    const std::size_t level_end = out.size();
    ++levels;
    last_level.assign(out.begin() + static_cast<std::ptrdiff_t>(level_begin), out.begin() + static_cast<std::ptrdiff_t>(level_end));
    for (std::size_t q = level_begin; q < level_end; ++q) {
      fresh.clear();
      for (std::int32_t j : u.row(out[q]))
        if (!numbered[static_cast<std::size_t>(j)] && mark[static_cast<std::size_t>(j)] != stamp) {
          mark[static_cast<std::size_t>(j)] = stamp;
          fresh.push_back(j);
        }
      std::sort(fresh.begin(), fresh.end(), [&](std::int32_t a, std::int32_t b) {
        return u.degree(a) != u.degree(b) ? u.degree(a) < u.degree(b) : a < b;
      });
      out.insert(out.end(), fresh.begin(), fresh.end());
    }
    level_begin = level_end;
  }
  return levels;
}

// the agent of least degree among `agents` (ties: lower index)
std::int32_t least_degree(const Undirected& u, const std::vector<std::int32_t>& agents) {
  std::int32_t best = agents.front();
  for (std::int32_t a : agents)
    if (u.degree(a) < u.degree(best) || (u.degree(a) == u.degree(best) && a < best)) best = a;
  return best;
}

// the bandwidth of one component laid out as `list` (where: scratch, a position per agent)
std::int64_t component_bandwidth(const Undirected& u, const std::vector<std::int32_t>& list, std::vector<std::int32_t>& where) {
  for (std::size_t p = 0; p < list.size(); ++p) where[static_cast<std::size_t>(list[p])] = static_cast<std::int32_t>(p);
  std::int64_t widest = 0;
  for (std::int32_t a : list)
    for (std::int32_t b : u.row(a))
      widest = std::max<std::int64_t>(widest, std::abs(where[static_cast<std::size_t>(a)] - where[static_cast<std::size_t>(b)]));
  return widest;
}

}  // namespace

std::vector<std::int32_t> reverse_cuthill_mckee(const Graph& g) {
  const Undirected u = undirected(g);
  const auto n = static_cast<std::size_t>(g.agents());
  std::vector<char> numbered(n, 0);
  std::vector<std::int32_t> mark(n, -1), order, scratch, last_level, where(n, 0);
  order.reserve(n);
  std::int32_t stamp = 0;
  for (std::int32_t lowest = 0; lowest < g.agents(); ++lowest) {
    if (numbered[static_cast<std::size_t>(lowest)]) continue;
    // the component: its least-degree agent starts the search for a pseudo-peripheral one
    scratch.clear();
    search(u, lowest, numbered, mark, stamp++, scratch, last_level);
    const std::int32_t least = least_degree(u, scratch);
    std::int32_t start = least;
    scratch.clear();
    std::int32_t levels = search(u, start, numbered, mark, stamp++, scratch, last_level);
    // George and Liu: move to a least-degree agent of the last level while that deepens the levels
    for (;;) {
      const std::int32_t far = least_degree(u, last_level);
      scratch.clear();
      const std::int32_t deeper = search(u, far, numbered, mark, stamp++, scratch, last_level);
      if (deeper <= levels) break;
      start = far;
      levels = deeper;
    }
    // Cuthill–McKee from the start found, and from the least-degree agent itself: the narrower
    // of the two (neither start is always better; two searches cost little beside the order's use)
    scratch.clear();
    search(u, start, numbered, mark, stamp++, scratch, last_level);
    std::vector<std::int32_t> other;
    search(u, least, numbered, mark, stamp++, other, last_level);
    if (component_bandwidth(u, other, where) < component_bandwidth(u, scratch, where)) scratch.swap(other);
    for (std::int32_t a : scratch) numbered[static_cast<std::size_t>(a)] = 1;
    order.insert(order.end(), scratch.begin(), scratch.end());
  }
  std::reverse(order.begin(), order.end());
  return order;
}

std::int64_t bandwidth(const Graph& g, std::span<const std::int32_t> order) {
  const auto n = static_cast<std::size_t>(g.agents());
  if (!order.empty() && order.size() != n) throw std::invalid_argument("bandwidth: the order is not of this graph's agents");
  std::vector<std::int32_t> position(order.empty() ? 0 : n);
  for (std::size_t p = 0; p < order.size(); ++p) position[static_cast<std::size_t>(order[p])] = static_cast<std::int32_t>(p);
  auto at = [&](std::int32_t a) -> std::int64_t { return order.empty() ? a : position[static_cast<std::size_t>(a)]; };
  std::int64_t widest = 0;
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int32_t j : g.neighbours(i)) widest = std::max(widest, at(i) > at(j) ? at(i) - at(j) : at(j) - at(i));
  return widest;
}

}  // namespace vipro::core
