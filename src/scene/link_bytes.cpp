// What one link costs in memory, by the exchange that keeps it (budget.hpp). The fixed graphs'
// figures are what the peak RSS measured, a little above their arrays; a disk's are its arrays
// named one by one, plus what the peak RSS measured beyond them. tools/link-bytes-rss.py measures
// every kind again ((RSS difference) / (link difference) at the same agents), and docs/limits.md
// ("What a link costs") holds its numbers beside these.
#include "budget.hpp"

namespace vipro::scene::detail {

namespace {

// topology "disk" (src/core/exchange/disk_exchange.cpp, src/sim/radio.cpp)
double disk_link_bytes(const LinkCost& c) {
  const double d = c.dimensions;
  // the exchange: sender and receiver (4 B each), the held values (8 B a coordinate, as many again
  // of the receiver's own under the full law), their send step and the step last heard (8 B each),
  // the flags in reach, carried and counted (1 B each), and the messages in flight as one word
  // (no jitter) or the latest arrival scheduled (lists): 8 B
  const double exchange = 4.0 + 4.0 + 8.0 * d * (c.keep_own ? 2.0 : 1.0) + 8.0 + 8.0 + 3.0 + 8.0;
  // the radio: the step's pairs in reach (core::Reach, 12 B), and its Verlet candidates, every
  // pair within range + skin (1.2 x range: 1.44 candidates a pair in reach on a spread swarm),
  // 16 B each (the pair, the sender's slot, the room for the step's verdict)
  const double radio = 12.0 + 1.44 * 16.0;
  // the link watch's and the connectivity meter's flag a link
  const double meters = 2.0;
  // beyond the arrays named above the peak RSS measured 20 B a link more (2-D swarms of 2*10^4
  // agents, 0.3..2.1*10^6 links, H = 2..6, both laws: the heap's slack as the arrays grow)
  const double measured_rest = 20.0;
  double bytes = exchange + radio + meters + measured_rest;
  if (c.lists) {
    // messages in flight: H + 1 lists by arrival step, each as long as one step's arrivals (about
    // a message a link), 16 B a message; their vectors keep the capacity they grew to (1.3x, the
    // slope of the peak RSS over H + 1 = 6..12); the rewrites' renumbering (8 B a link); and 20 B
    // a link the peak RSS measured beyond those
    bytes += 1.3 * 16.0 * c.window + 8.0 + 20.0;
  }
  return bytes;
}

}  // namespace

double link_bytes(const LinkCost& c) {
  switch (c.kind) {
    case LinkKind::graph:
      // the CSR (sender 4 B, weight 8 B) and the lists the graph is built from
      return 40.0;
    case LinkKind::windowed:
      // the link state (held and own values, send step, ages, losses, counters: 78 B at D = 1) and
      // the next arrivals' word (8 B) beside the graph's 12 B: 98 B of arrays, 100 B a link of peak
      // RSS measured (random graphs of 2*10^4 agents, 10^6..4*10^6 links, loss 0.1); 90-100 B on
      // rings and grids of 3*10^5..2*10^6 agents at H = 8..100 (docs/distributed.md): counted
      // at 120 B, whatever the window; each coordinate past the first holds a value and the
      // receiver's own more (16 B: 118 B measured at D = 2, counted 136)
      return 120.0 + 16.0 * (c.dimensions - 1);
    case LinkKind::general:
      // the same link state, and the calendar: a 32-bit send step per step of the window (156 B
      // of arrays at H + 1 = 14; 158 B a link of peak RSS measured, counted 176 B)
      return 120.0 + 4.0 * c.window + 16.0 * (c.dimensions - 1);
    case LinkKind::disk:
      return disk_link_bytes(c);
  }
  return 0.0;
}

}  // namespace vipro::scene::detail
