// The windowed exchange's dispatcher and its portable loop. The link step itself is written once,
// in window_loop.hpp, over the lane types of window_lanes_*.hpp; window_avx2.cpp and
// window_avx512.cpp instantiate it with their own instruction sets, picked here at run time.
#include "window_dispatch.hpp"

#include "../counter.hpp"
#include "window_isa.hpp"

namespace vipro::core::detail {

namespace {
#include "window_lanes_scalar.hpp"
#include "window_loop.hpp"

// events for a MessageObserver, as the general exchange forms them
struct ObserverTrace {
  static constexpr bool enabled = true;
  const WindowStep& p;
  MessageObserver& to;
  void lost(std::size_t e, std::int64_t k, double value) { to.on_message({k, -1, p.from[e], p.to[e], value, false}); }
  void superseded(std::size_t e, std::int64_t sent, std::int64_t arrival, double value) {
    to.on_message({sent, arrival, p.from[e], p.to[e], value, false});
  }
  void delivered(std::size_t e, std::int64_t sent, std::int64_t k, double value, bool used) {
    to.on_message({sent, k, p.from[e], p.to[e], value, used});
  }
};

WindowKeys keys_of(const WindowStep& p) {
  WindowKeys k;
  k.sent = step_key(p.seed, static_cast<std::uint64_t>(p.k), stream_message);
  k.queued = step_key(p.seed, static_cast<std::uint64_t>(p.k - p.base), stream_message);
  k.state = step_key(p.seed, static_cast<std::uint64_t>(p.k), stream_state);
  k.seed_stream = step_key(p.seed, 0, stream_message);
  return k;
}

}  // namespace

std::int64_t window_jitter(Isa isa, std::uint64_t bits, std::int32_t span) {
#if VIPRO_X86_ISAS
  if (isa == Isa::avx512) return window_jitter_avx512(bits, span);
  if (isa == Isa::avx2) return window_jitter_avx2(bits, span);
#endif
  (void)isa;
  return static_cast<std::int64_t>(jitter_uniform(bits) * static_cast<double>(span));
}

std::int64_t window_exchange(Isa isa, const WindowStep& p, const WindowLinks& l) {
  const WindowKeys keys = keys_of(p);
#if VIPRO_X86_ISAS
  if (isa == Isa::avx512) return window_exchange_avx512(p, l, keys);
  if (isa == Isa::avx2 && p.row_size < (std::int64_t{1} << 32)) return window_exchange_avx2(p, l, keys);  // 32-bit row offsets
#endif
  (void)isa;
  return window_links<ScalarLanes>(p, l, keys);
}

std::int64_t window_exchange_traced(const WindowStep& p, const WindowLinks& l, MessageObserver& observer) {
  return window_links<ScalarLanes>(p, l, keys_of(p), ObserverTrace{p, observer});
}

}  // namespace vipro::core::detail
