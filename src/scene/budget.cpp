#include "budget.hpp"

#include <algorithm>

#include "vipro/core/history.hpp"

namespace vipro::scene::detail {

double gib(double bytes) { return bytes / (1024.0 * 1024.0 * 1024.0); }

double memory_bytes(const MemoryNeed& n) {
  // the history with a spare row (the largest case), as the core lays it out; agents beyond an
  // int32 are refused elsewhere, so clamp only to keep the formula defined
  const auto agents = static_cast<std::int32_t>(std::min(n.agents, 2.0e9));
  const double history = static_cast<double>(core::History::bytes(agents, n.dimensions, n.history_depth, true));
  const double copies_of_x0 = 3.0 * n.agents * n.dimensions * 8.0;
  const double per_link = n.link_window > 0.0 ? n.link_window / 10.0 + 2.0 : 0.0;  // calendar and counters
  return history + copies_of_x0 + n.links * (1.0 + per_link) * 40.0 + n.reader_bytes;
}

OutputEstimate output_bytes(const OutputNeed& n) {
  OutputEstimate e;
  double largest = 0.0;
  auto add = [&](const char* what, double b) {
    e.bytes += b;
    if (b > largest) largest = b, e.largest = what;
  };
  const double rows = static_cast<double>(n.steps / n.every + 2);
  if (n.states) add("states.csv", rows * (3.0 + n.agents * n.dimensions) * 22.0);
  if (n.robots) add("robots.csv", rows * n.agents * 200.0);
  if (n.network) add("network.csv", rows * 60.0);
  // every link's message of every step (fewer when event-triggered), about 60 characters a row,
  // four more numbers with the radio's positions
  if (n.messages) add("messages.csv", static_cast<double>(n.steps) * n.links * (n.placed ? 150.0 : 60.0));
  if (n.frames) add("frames/", static_cast<double>(n.steps / n.frame_every + 2) * n.width * n.height * 0.25);
  if (e.largest.empty()) e.largest = "states.csv";
  return e;
}

}  // namespace vipro::scene::detail
