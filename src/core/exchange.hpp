#pragma once
// Internal: the windowed exchange, the common case of the per-link network (network.hpp), at a
// chosen instruction set, so that the tests can hold each one against the general loop.
//
// A message's fate (lost or not, its jitter) is a pure function of its own draw (seed, link, send
// step), so it can be read when the message can first arrive rather than when it is sent: message
// s on link e (base delay d_e) is queued at step s + d_e and arrives within jitter_max steps of it.
// A link's arrivals are then known for jitter_max + 1 steps only, one byte each in a 64-bit word
// (byte j: the message arriving at k + j, as 1 + its queueing offset; 0: none), instead of a
// calendar of max delay + jitter_max + 1 send steps. Under fifo, the last arrival is the word's
// highest byte. A lost message is counted when it is sent, as in the general loop.
//
// Gilbert–Elliott loss depends on the link's chain state at the send step, which the draws alone do
// not give: the chain advances at each send as in the general loop, and a 64-bit word per link
// keeps its last 64 states, so the state at send step k - d_e is bit d_e.
//
// Applies without a schedule, with jitter_max <= 7 (any jitter, any loss), and with Gilbert–Elliott
// loss only while every link delay is at most 63 (exchange_kind() in link_network.hpp); other
// networks go through the general loop.

#include <cstddef>
#include <cstdint>

#include "vipro/core/link_network.hpp"

namespace vipro::core::detail {

inline constexpr std::int32_t window_jitter_max = 7;     // a link's window fits one 64-bit word
inline constexpr std::int32_t window_chain_delay_max = 63;  // a link's chain states: one word

// per-link arrays (E each; held and held_own: D x E, coordinate-major)
struct WindowLinks {
  std::uint64_t* queue;
  std::int64_t* held_sent;
  double* held;
  double* held_own;      // null: not kept (neighbor rule)
  std::int64_t* age_sum;
  std::int64_t* age_max;
  std::int64_t* lost;
  std::uint64_t* chain;  // Gilbert–Elliott: bit j, the state (1 bad) at step k - j; null without
};

struct WindowStep {
  std::uint64_t seed = 0;
  std::int64_t k = 0;                          // this step: message k is sent, arrivals at k land
  std::int32_t base = 0;                       // the base delay, when link_delay is null
  const std::int32_t* link_delay = nullptr;    // per link                                     (E)
  bool lossy = false;
  double loss_threshold = 0.0;                 // P(loss) * 2^26, when link_threshold is null
  const double* link_threshold = nullptr;      // per link                                     (E)
  std::int32_t jitter_span = 1;                // jitter_max + 1 (1: no jitter)
  const double* geometric_tail = nullptr;      // geometric jitter: p^(m+1) for m < jitter_max, by
                                               // repeated products as the general loop forms them;
                                               // null: uniform jitter
  bool gilbert = false;                        // Gilbert–Elliott loss (lossy too), with:
  double good_to_bad = 0.0, bad_to_good = 0.0; //   the chain's transition probabilities
  double threshold_good = 0.0, threshold_bad = 0.0;  // P(loss) * 2^26 in each state
  bool fifo = false;
  const double* history = nullptr;             // step t's row starts at history + (t mod window) * row_size
  std::int64_t row_size = 0;                   // doubles from one row to the next
  std::int64_t window = 1;                     // history_delay + 1
  std::int32_t dimensions = 1;
  std::int64_t stride = 0;                     // a row's coordinate blocks, doubles apart
  std::size_t links = 0;                       // E
  const std::int32_t* from = nullptr;          // sender of each link                          (E)
  const std::int32_t* to = nullptr;            // receiver of each link                        (E)
};

// instruction sets: 0 portable C++ (always), 1 AVX2, 2 AVX-512 F+DQ+CD (where the processor has them)
bool window_isa_supported(int isa);
int window_best_isa();
// a message's extra steps of jitter from its draw, 0 .. span - 1, as that instruction set computes
// them (for the tests: a wrong conversion shows only where bits sit next to a step boundary)
std::int64_t window_jitter(int isa, std::uint64_t bits, std::int32_t span);
// one step over every link; returns the messages lost this step
std::int64_t window_exchange(int isa, const WindowStep& p, const WindowLinks& l);
// the same in portable C++, telling the observer of every message's fate
std::int64_t window_exchange_traced(const WindowStep& p, const WindowLinks& l, MessageObserver& observer);

}  // namespace vipro::core::detail
