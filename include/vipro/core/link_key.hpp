#pragma once
// Which key a link's counter-based draws use (NetworkDef::link_keys). A plain struct only: the
// per-instruction-set window loops read it (src/core/exchange/window_step.hpp), and they must not
// see inline functions other translation units share.

#include <cstdint>

namespace vipro::core {

// Links first, first + 1, ... up to the next run's first (or the last link) are keyed key,
// key + 1, ...: a run of links that are consecutive both in the model and in the whole graph.
struct LinkKeyRun {
  std::uint64_t first = 0;  // the model's link index where the run starts
  std::uint64_t key = 0;    // the whole graph's index of that link
};

}  // namespace vipro::core
