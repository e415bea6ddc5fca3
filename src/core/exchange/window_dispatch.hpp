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
// keeps its last 64 states, so the state at send step k - d_e is bit d_e. A radio's verdicts
// (LinkGate::carry, decided from positions at the send step) are kept the same way.
//
// Applies without a schedule or link_timeout, with jitter_max <= 7 (any jitter, any loss), and
// with Gilbert–Elliott loss or a radio only while every link delay is at most 63
// (exchange_kind() in link_network.hpp); other networks go through the general loop.

#include <cstddef>
#include <cstdint>

#include "../isa.hpp"
#include "vipro/core/link_network.hpp"
#include "window_step.hpp"

namespace vipro::core::detail {

// at Isa::portable (always), Isa::avx2 or Isa::avx512 where isa_supported(isa) (isa.hpp); a set
// not compiled in (not x86-64 GCC/Clang) runs the portable loop
// a message's extra steps of jitter from its draw, 0 .. span - 1, as that instruction set computes
// them (for the tests: a wrong conversion shows only where bits sit next to a step boundary)
std::int64_t window_jitter(Isa isa, std::uint64_t bits, std::int32_t span);
// one step over every link; returns the messages lost this step
std::int64_t window_exchange(Isa isa, const WindowStep& p, const WindowLinks& l);
// the same in portable C++, telling the observer of every message's fate
std::int64_t window_exchange_traced(const WindowStep& p, const WindowLinks& l, MessageObserver& observer);

}  // namespace vipro::core::detail
