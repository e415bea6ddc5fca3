#include "budget.hpp"

#include <algorithm>
#include <cmath>

#include "vipro/core/history.hpp"

namespace vipro::scene::detail {

double gib(double bytes) { return bytes / (1024.0 * 1024.0 * 1024.0); }

double memory_bytes(const MemoryNeed& n) {
  // the history with a spare row (the largest case), as the core lays it out; agents beyond an
  // int32 are refused elsewhere, so clamp only to keep the formula defined
  const auto agents = static_cast<std::int32_t>(std::min(n.agents, 2.0e9));
  const double history = static_cast<double>(core::History::bytes(agents, n.dimensions, n.history_depth, true));
  const double copies_of_x0 = 3.0 * n.agents * n.dimensions * 8.0;
  const LinkKind kind = n.link_window <= 0.0 ? LinkKind::graph : n.windowed ? LinkKind::windowed : LinkKind::general;
  const double per_link = link_bytes({.kind = kind, .dimensions = n.dimensions, .window = n.link_window});
  return history + copies_of_x0 + n.links * per_link + n.reader_bytes;
}

RankMemory rank_memory(const MemoryNeed& need, int ranks) {
  if (ranks <= 1) return {.load = 0.0, .run = memory_bytes(need)};
  const double share = std::ceil(need.agents / ranks) / std::max(1.0, need.agents);
  MemoryNeed block = need;
  block.agents = need.whole_rows_per_rank ? need.agents : std::ceil(need.agents / ranks);
  block.links = need.links * share;
  // the load: no history yet, the graph and the copies of x(0)
  return {.load = 3.0 * need.agents * need.dimensions * 8.0 + need.links * 40.0, .run = memory_bytes(block)};
}

int ranks_needed(const MemoryNeed& need, double limit_bytes, int from) {
  const int most = static_cast<int>(std::min(need.agents / 2.0, 1.0e6));  // blocks of 2 agents at least
  auto fits = [&](int r) { return rank_memory(need, r).bytes() <= limit_bytes; };
  if (from > most || !fits(most)) return from <= 1 && fits(1) ? 1 : 0;
  int lo = std::max(from, 1), hi = most;  // the need falls as the ranks grow: the first that fits
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (fits(mid)) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

OutputEstimate output_bytes(const OutputNeed& n) {
  OutputEstimate e;
  double largest = 0.0;
  auto add = [&](const char* what, double b) {
    e.bytes += b;
    if (b > largest) largest = b, e.largest = what;
  };
  const double rows = static_cast<double>(n.steps / n.every + 2);
  // a double printed shortest takes at most 24 characters (-2.2250738585072014e-308) and its comma:
  // 25 B bounds it (22 B undercounted states near -1e-200, 24-25 B a value)
  constexpr double value_bytes = 25.0;
  if (n.states) add("states.csv", rows * (3.0 + n.agents * n.dimensions) * value_bytes);
  // a robots.csv row is ten doubles and its time, step and robot: rows of 199-238 B were measured
  // on the navigation scenes, which 200 B undercounted
  if (n.robots) add("robots.csv", rows * n.agents * (10.0 * value_bytes + 30.0));
  if (n.network) add("network.csv", rows * 60.0);
  // every link's message of every step (fewer when event-triggered), about 60 characters a row,
  // four more numbers with the radio's positions
  if (n.messages) add("messages.csv", static_cast<double>(n.steps) * n.links * (n.placed ? 150.0 : 60.0));
  // a row of graph.csv is its two ends, the weight and the delay (20 B a link measured on a ring of
  // 10^6); a GraphML edge element about 64 B there; both grow with the ids' digits, and a weight
  // that is not 1 takes up to 17 digits more
  const double digits = std::floor(std::log10(std::max(n.agents - 1.0, 1.0))) + 1.0;  // of the largest id
  const double per_link = 2.0 * digits + (n.graphml ? 54.0 : 10.0) + (n.unit_weights ? 0.0 : 18.0);
  if (n.graph_links > 0.0) add(n.graphml ? "graph.graphml" : "graph.csv", n.graph_links * per_link);
  if (n.frames) add("frames/", static_cast<double>(n.steps / n.frame_every + 2) * n.width * n.height * 0.25);
  if (e.largest.empty()) e.largest = "states.csv";
  return e;
}

}  // namespace vipro::scene::detail
