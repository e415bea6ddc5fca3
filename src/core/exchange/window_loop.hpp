// (no include guard: included inside an anonymous namespace, once per translation unit)
// Internal: the windowed exchange's link step, written once over a lane type L (window_lanes_*.hpp:
// one link, four with AVX2, eight with AVX-512), in the manner of Box2D v3's b2FloatW. Included
// inside an anonymous namespace, after the lane types, by each translation unit that runs it
// (window_dispatch.cpp; window_avx2.cpp and window_avx512.cpp with their own -m flags).
//
// window_dispatch.hpp says what a step does. Per link e with base delay d_e:
//   - the Gilbert–Elliott chain moves (its states now and at k - d_e set two loss rates);
//   - the message sent now is counted if it is lost, or the radio did not carry it;
//   - the message sent at s = k - d_e is queued at its jitter's offset unless it was lost or not
//     carried (fifo: not before the last one queued), one byte per step in the link's word;
//   - what lands now is kept if it is fresher than what the receiver holds;
//   - the age of what it holds is added up.

// The history rows deliveries read were written base delay steps ago or more and have left the
// core's caches, and gathers do not train the hardware prefetcher: they are fetched `ahead` links
// early. Under one base delay, these are the jitter_max + 1 rows a delivery can read, a line per
// 16 links (8 agents' values). Per-link delays spread a step's deliveries over many rows, a line
// for nearly every link: fetching each link's own line early was measured and gained nothing
// there, as the loop is then bound by the lines it reads, not by waiting for them.
struct RowPrefetch {
  static constexpr std::size_t ahead = 256, every = 16;  // links
  const double* rows[window_jitter_max + 1];
  int count = 0;
  RowPrefetch(const WindowStep& p, std::int64_t k_slot) {
    if (p.link_delay) return;
    for (std::int64_t o = 0; o < p.jitter_span; ++o) {
      const std::int64_t sent = p.k - p.base - o;
      if (sent >= 0) rows[count++] = p.history + slot_of(k_slot, p.window, p.k - sent) * p.row_size;
    }
  }
  // the history row of step k - age, without a division
  static std::int64_t slot_of(std::int64_t k_slot, std::int64_t window, std::int64_t age) {
    const std::int64_t r = k_slot - age;
    return r < 0 ? r + window : r;
  }
  // inlined: GCC deems a call that only prefetches free of effects and drops it
  [[gnu::always_inline]] void operator()(const WindowStep& p, std::size_t e) const {
    if (e % every != 0 || e + ahead >= p.links) return;
    const std::int32_t j = p.from[e + ahead];
    for (int r = 0; r < count; ++r)
      for (std::int32_t c = 0; c < p.dimensions; ++c) __builtin_prefetch(rows[r] + c * p.stride + j);
  }
};

// a step without a trace tells nothing (compiled away)
struct NoTrace {
  static constexpr bool enabled = false;
  void lost(std::size_t, std::int64_t, double) {}
  void superseded(std::size_t, std::int64_t, std::int64_t, double) {}
  void delivered(std::size_t, std::int64_t, std::int64_t, double, bool) {}
};

// One step's constants, broadcast to the lanes.
template <class L>
struct WindowConstants {
  using I = typename L::I;
  using F = typename L::F;
  std::int64_t k_slot;
  I vk, one, zero, base, key_sent, key_queued, key_state, seed_stream, step_mul, v_slot, v_window, row_size, byte;
  I golden_, mix1_, mix2_, loss_bits_;
  F span, threshold_all, good, bad, to_unit, good_to_bad, bad_to_good;
  // where each row a delivery can read starts, in doubles from the history's start: entry 0 is
  // row k (read, and not used, where nothing arrives), entry 1 + o the row of k - base - o
  alignas(64) std::int64_t rows[16] = {};
  typename L::Table row_table{};

  WindowConstants(const WindowStep& p, const WindowKeys& keys)
      : k_slot(p.k % p.window), vk(L::seti(p.k)), one(L::seti(1)), zero(L::seti(0)), base(L::seti(p.base)),
        key_sent(L::set(keys.sent)), key_queued(L::set(keys.queued)), key_state(L::set(keys.state)),
        seed_stream(L::set(keys.seed_stream)), step_mul(L::set(step_multiplier)), v_slot(L::seti(k_slot)),
        v_window(L::seti(p.window)), row_size(L::seti(p.row_size)), byte(L::seti(0xFF)), golden_(L::set(golden)),
        mix1_(L::set(mix1)), mix2_(L::set(mix2)), loss_bits_(L::set(loss_bits)),
        span(L::setf(static_cast<double>(p.jitter_span))), threshold_all(L::setf(p.loss_threshold)),
        good(L::setf(p.threshold_good)), bad(L::setf(p.threshold_bad)), to_unit(L::setf(0x1.0p-53)),
        good_to_bad(L::setf(p.good_to_bad)), bad_to_good(L::setf(p.bad_to_good)) {
    rows[0] = k_slot * p.row_size;
    for (std::int64_t o = 0; o < p.jitter_span; ++o) rows[1 + o] = RowPrefetch::slot_of(k_slot, p.window, p.base + o) * p.row_size;
    if constexpr (L::rows_by_table) row_table = L::table(rows);
  }
};

template <class L>
struct WindowLoop {
  using I = typename L::I;
  using F = typename L::F;
  using M = typename L::M;
  const WindowStep& p;
  const WindowLinks& l;
  const WindowConstants<L>& c;

  // SplitMix64's finaliser of (key, link): the link's golden multiple is given (it steps per block)
  [[gnu::always_inline]] I mix(I key, I link_golden) const {
    I z = L::add(L::xor_(key, link_golden), c.golden_);
    z = L::mul(L::xor_(z, L::template shr<30>(z)), c.mix1_);
    z = L::mul(L::xor_(z, L::template shr<27>(z)), c.mix2_);
    return L::xor_(z, L::template shr<31>(z));
  }
  [[gnu::always_inline]] F uniform(I bits) const { return L::mulf(L::u53_to_f(L::template shr<11>(bits)), c.to_unit); }
  [[gnu::always_inline]] M lost_at(I bits, F threshold) const { return L::lt_f(L::u26_to_f(L::and_(bits, c.loss_bits_)), threshold); }

  // links e .. e + width - 1; returns the messages sent now that are lost
  template <class Trace>
  [[gnu::always_inline]] int step(std::size_t e, I link_golden, Trace& trace) const {
    const I d = p.link_delay ? L::load32(p.link_delay + e) : c.base;
    F threshold_now = p.link_threshold ? L::loadf(p.link_threshold + e) : c.threshold_all, threshold_then = threshold_now;
    if (p.gilbert) {  // the chain moves at each send; its state then sets that message's loss rate
      const F flip = uniform(mix(c.key_state, link_golden));
      const I h = L::load(l.chain + e);
      const M was_bad = L::bit0(h);
      const M now_bad = L::m_or(L::m_andnot(L::lt_f(flip, c.bad_to_good), was_bad),
                                L::m_andnot(was_bad, L::lt_f(flip, c.good_to_bad)));
      const I moved = L::or_(L::template shl<1>(h), L::select(now_bad, c.one, c.zero));
      L::store(l.chain + e, moved);
      threshold_now = L::selectf(now_bad, c.bad, c.good);
      threshold_then = L::selectf(L::bit0(L::shrv(moved, d)), c.bad, c.good);  // at step k - d
    }
    // the message sent now: counted now if it is lost or the radio does not carry it
    M gone = L::none();
    const I blocked = l.blocked ? L::load(l.blocked + e) : c.zero;
    if (p.lossy) gone = lost_at(mix(c.key_sent, link_golden), threshold_now);
    if (l.blocked) gone = L::m_or(gone, L::bit0(blocked));
    if (p.lossy || l.blocked) {
      L::store(l.lost + e, L::inc(L::load(l.lost + e), gone));
      if constexpr (Trace::enabled)
        if (L::any(gone)) trace.lost(e, p.k, p.history[c.k_slot * p.row_size + p.from[e]]);
    }
    // the message sent at s = k - d_e can first arrive now: queued at k + its jitter, unless lost
    const I s = L::sub(c.vk, d);
    I q = L::load(l.queue + e);
    {
      const I key = p.link_delay ? L::xor_(c.seed_stream, L::mul(s, c.step_mul)) : c.key_queued;
      const I bits = mix(key, link_golden);
      M queued = L::ge(s, c.zero);
      if (p.lossy) queued = L::m_andnot(lost_at(bits, threshold_then), queued);
      if (l.blocked) queued = L::m_andnot(L::bit0(L::shrv(blocked, d)), queued);  // the radio's verdict at s
      I o = c.zero;
      if (p.geometric_tail) {  // P(extra = m) ∝ (1-p) p^m: the tails it passes (they only decrease)
        const F u = uniform(bits);
        for (std::int32_t m = 0; m + 1 < p.jitter_span; ++m) o = L::inc(o, L::lt_f(u, L::setf(p.geometric_tail[m])));
      } else if (p.jitter_span > 1) {
        o = L::trunc_small(L::mulf(uniform(bits), c.span));
      }
      if (p.fifo) o = L::max(o, L::top_byte(q));  // not before the last message queued on this link
      const I shift = L::template shl<3>(o);      // a message landing on the same step is older
      if constexpr (Trace::enabled) {
        const auto older = static_cast<std::int64_t>(L::lane0(L::and_(L::shrv(q, shift), c.byte)));
        if (L::any(queued) && older != 0) {  // it was queued at offset older - 1 from its own queueing step
          const std::int64_t o0 = static_cast<std::int64_t>(L::lane0(o));
          const std::int64_t sent_older = static_cast<std::int64_t>(L::lane0(s)) + o0 - (older - 1);
          trace.superseded(e, sent_older, p.k + o0,
                           p.history[RowPrefetch::slot_of(c.k_slot, p.window, p.k - sent_older) * p.row_size + p.from[e]]);
        }
      }
      const I with = L::or_(L::andnot(L::shlv(c.byte, shift), q), L::shlv(L::add(o, c.one), shift));
      q = L::select(queued, with, q);
    }
    // what lands now; the receiver keeps it if it is fresher than what it holds
    const I b = L::and_(q, c.byte);
    L::store(l.queue + e, L::template shr<8>(q));
    const M landed = L::ne0(b);
    const I sent = L::sub(s, L::dec(b, landed));  // s - (b - 1) where it landed; b = 0: nothing did
    I held_sent = L::load(l.held_sent + e);
    const M fresher = L::m_and(landed, L::ge(sent, held_sent));
    if (L::width == 1 || L::any(fresher)) {
      held_sent = L::select(fresher, sent, held_sent);
      L::store(l.held_sent + e, held_sent);
      // where the row of `sent` starts; row k where nothing landed, so loads read written rows only
      auto row_by_slot = [&] {  // row_slot(k - sent) * row_size
        // one lane reads row k where nothing landed; vector lanes where nothing landed are masked out
        const I row_step = L::width == 1 ? L::select(landed, sent, c.vk) : sent;
        I r = L::sub(c.v_slot, L::sub(c.vk, row_step));
        r = L::add(r, L::select(L::gt(c.zero, r), c.v_window, c.zero));
        return L::mul32(r, c.row_size);
      };
      I row;
      if constexpr (L::rows_by_table)  // under one base delay, one of the jitter_max + 1 rows k - base - o,
        row = p.link_delay ? row_by_slot() : L::lookup(c.row_table, b);  // o = b - 1 (b = 0: row k)
      else
        row = row_by_slot();
      const I from = L::add(row, L::load32(p.from + e));
      const I to = l.held_own ? L::add(row, L::load32(p.to + e)) : c.zero;
      for (std::int32_t dim = 0; dim < p.dimensions; ++dim) {
        const double* block = p.history + dim * p.stride;
        double* held = l.held + static_cast<std::size_t>(dim) * p.links + e;
        L::storef(held, L::gather(fresher, block, from, L::loadf(held)));
        if (l.held_own) {
          double* own = l.held_own + static_cast<std::size_t>(dim) * p.links + e;
          L::storef(own, L::gather(fresher, block, to, L::loadf(own)));
        }
      }
      if constexpr (Trace::enabled)
        if (L::any(landed))
          trace.delivered(e, static_cast<std::int64_t>(L::lane0(sent)), p.k, p.history[L::lane0(from)], L::any(fresher));
    }
    const I age = L::sub(c.vk, held_sent);
    L::store(l.age_sum + e, L::add(L::load(l.age_sum + e), age));
    L::store(l.age_max + e, L::max(L::load(l.age_max + e), age));
    return L::count(gone);
  }
};

// links [first, end), keyed key_shift + e: blocks of L's width, the rest one at a time
template <class L, class Trace>
[[gnu::always_inline]] inline std::int64_t window_link_run(const WindowStep& p, [[maybe_unused]] const WindowLoop<L>& block, const WindowLoop<ScalarLanes>& single,
                             const RowPrefetch& prefetch, std::size_t first, std::size_t end, std::uint64_t key_shift,
                             Trace& trace) {
  [[maybe_unused]] const auto step_golden = L::set(golden * static_cast<std::uint64_t>(L::width));
  // the draws' link is key_shift + e: its golden multiple, mod 2^64, is shift·golden + e·golden
  const std::uint64_t shift_golden = key_shift * golden;
  auto link_golden = L::add(L::mul(L::iota(0), L::set(golden)), L::set(shift_golden + first * golden));
  std::int64_t lost_now = 0;
  std::size_t e = first;
  if constexpr (L::width > 1) {
    for (; e + L::width <= end; e += L::width, link_golden = L::add(link_golden, step_golden)) {
      prefetch(p, e);
      lost_now += block.step(e, link_golden, trace);
    }
  }
  for (; e < end; ++e) {
    prefetch(p, e);
    lost_now += single.step(e, ScalarLanes::mul(e, golden) + shift_golden, trace);
  }
  return lost_now;
}

// every link, run by run of its keys (one run without key_runs)
template <class L, class Trace = NoTrace>
std::int64_t window_links(const WindowStep& p, const WindowLinks& l, const WindowKeys& keys, Trace trace = {}) {
  const WindowConstants<L> wide(p, keys);
  const WindowConstants<ScalarLanes> narrow(p, keys);
  const WindowLoop<L> block{p, l, wide};
  const WindowLoop<ScalarLanes> single{p, l, narrow};
  const RowPrefetch prefetch(p, wide.k_slot);
  if (p.key_run_count == 0) return window_link_run(p, block, single, prefetch, 0, p.links, 0, trace);
  std::int64_t lost_now = 0;
  for (std::size_t r = 0; r < p.key_run_count; ++r) {
    const std::size_t first = p.key_runs[r].first;
    const std::size_t end = r + 1 < p.key_run_count ? p.key_runs[r + 1].first : p.links;
    lost_now += window_link_run(p, block, single, prefetch, first, end, p.key_runs[r].key - first, trace);  // mod 2^64
  }
  return lost_now;
}
