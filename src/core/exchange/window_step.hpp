#pragma once
// Internal: what one step of the windowed exchange reads and writes (window_dispatch.hpp explains the
// exchange). Plain structs only: this header is included by the per-instruction-set translation
// units (window_avx2.cpp, window_avx512.cpp), which are compiled with their own -m flags and
// so must not see inline functions that other translation units share.

#include <cstddef>
#include <cstdint>

#include "vipro/core/link_key.hpp"

namespace vipro::core::detail {

inline constexpr std::int32_t window_jitter_max = 7;     // a link's window fits one 64-bit word
inline constexpr std::int32_t window_chain_delay_max = 63;  // a link's last 64 chain states, or radio verdicts: one word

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
  // a radio: bit j, 1 where the message of step k - j was not carried (the caller shifts this
  // step's verdict in before the loop); null without
  const std::uint64_t* blocked = nullptr;
};

struct WindowStep {
  std::uint64_t seed = 0;
  const LinkKeyRun* key_runs = nullptr;        // the draws' keys (NetworkDef::link_keys); null: e
  std::size_t key_run_count = 0;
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

// The step's draw keys (counter.hpp's step_key), filled by window_exchange before it calls an
// instruction set's loop, so that those translation units need no inline function of counter.hpp.
struct WindowKeys {
  std::uint64_t sent = 0;         // the message sent now: step_key(seed, k, message)
  std::uint64_t queued = 0;       // the one queued now under one base delay: step_key(seed, k - base, message)
  std::uint64_t state = 0;        // the Gilbert–Elliott chain's move: step_key(seed, k, chain)
  std::uint64_t seed_stream = 0;  // step_key(seed, 0, message): key(s) = seed_stream ^ s * step_multiplier
};

}  // namespace vipro::core::detail
