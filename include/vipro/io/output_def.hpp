#pragma once
// What a run records ([output]).

#include <cstdint>

namespace vipro::io {

struct OutputDef {
  bool states = true;       // false: metrics only (large-N runs)
  bool robots = true;       // robots.csv when the physics runs
  bool messages = false;    // messages.csv: every message of a per-link network (trace)
  bool network = true;      // network.csv: the connectivity per step (with a radio or link_timeout)
  std::int64_t every = 1;   // keep every n-th row of states.csv; >= 1 (metrics use every step)
};

}  // namespace vipro::io
