#include "exchange.hpp"

#include "counter.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// GCC 12's AVX-512 headers trip its own -W(maybe-)uninitialized (a false positive: GCC bug 105593)
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#define VIPRO_WINDOW_X86 1
#endif

namespace vipro::core::detail {

namespace {

// the history row of step `sent` (k - window < sent <= k), without a division
inline std::int64_t row_slot(std::int64_t k_slot, std::int64_t window, std::int64_t age) {
  const std::int64_t r = k_slot - age;
  return r < 0 ? r + window : r;
}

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
      if (sent >= 0) rows[count++] = p.history + row_slot(k_slot, p.window, p.k - sent) * p.row_size;
    }
  }
  // inlined: GCC deems a call that only prefetches free of effects and drops it
  [[gnu::always_inline]] void operator()(const WindowStep& p, std::size_t e) const {
    if (e % every != 0 || e + ahead >= p.links) return;
    const std::int32_t j = p.from[e + ahead];
    for (int r = 0; r < count; ++r)
      for (std::int32_t c = 0; c < p.dimensions; ++c) __builtin_prefetch(rows[r] + c * p.stride + j);
  }
};

// what a step without a trace tells: nothing (compiled away)
struct NoTrace {
  static constexpr bool enabled = false;
  void lost(std::size_t, std::int64_t, double) {}
  void superseded(std::size_t, std::int64_t, std::int64_t, double) {}
  void delivered(std::size_t, std::int64_t, std::int64_t, double, bool) {}
};

// One link's step, with selects rather than branches on losses, arrivals and fresher values (coin
// flips to a branch predictor). Everything in members: the stores could otherwise alias p's and
// l's fields. Returns 1 if the message sent now is lost.
struct PortableLink {
  std::int64_t k, base, window, stride, row_size, k_slot;
  std::int32_t dims;
  std::uint64_t seed, key_sent, key_queued;
  double span, loss_threshold;
  bool lossy, jitter, fifo, gilbert;
  std::int32_t jitter_max;
  const double* geometric_tail;
  std::uint64_t key_state;
  double good_to_bad, bad_to_good, threshold_good, threshold_bad;
  const std::int32_t *link_delay, *from, *to;
  const double *link_threshold, *history;
  std::uint64_t *queue, *chain;
  std::int64_t *held_sent, *age_sum, *age_max, *lost;
  double *held, *held_own;
  std::size_t n;

  PortableLink(const WindowStep& p, const WindowLinks& l)
      : k(p.k), base(p.base), window(p.window), stride(p.stride), row_size(p.row_size), k_slot(p.k % p.window),
        dims(p.dimensions), seed(p.seed), key_sent(step_key(p.seed, static_cast<std::uint64_t>(p.k), stream_message)),
        key_queued(step_key(p.seed, static_cast<std::uint64_t>(p.k - p.base), stream_message)),
        span(static_cast<double>(p.jitter_span)), loss_threshold(p.loss_threshold), lossy(p.lossy),
        jitter(p.jitter_span > 1), fifo(p.fifo), gilbert(p.gilbert), jitter_max(p.jitter_span - 1),
        geometric_tail(p.geometric_tail), key_state(step_key(p.seed, static_cast<std::uint64_t>(p.k), stream_state)),
        good_to_bad(p.good_to_bad), bad_to_good(p.bad_to_good), threshold_good(p.threshold_good),
        threshold_bad(p.threshold_bad), link_delay(p.link_delay), from(p.from), to(p.to),
        link_threshold(p.link_threshold), history(p.history), queue(l.queue), chain(l.chain), held_sent(l.held_sent),
        age_sum(l.age_sum), age_max(l.age_max), lost(l.lost), held(l.held), held_own(l.held_own), n(p.links) {}

  [[gnu::always_inline]] std::int64_t operator()(std::size_t e) const {
    NoTrace none;
    return step(e, none);
  }

  // the same step, telling `trace` of every message's fate (lost, superseded, delivered)
  template <class Trace>
  [[gnu::always_inline]] std::int64_t step(std::size_t e, Trace& trace) const {
    const std::int64_t d = link_delay ? link_delay[e] : base;
    double threshold_now = link_threshold ? link_threshold[e] : loss_threshold, threshold_then = threshold_now;
    if (gilbert) {  // the chain moves at each send; its state then sets that message's loss rate
      const double flip = jitter_uniform(mix_bits(key_state, e));
      const std::uint64_t h = chain[e];
      const bool bad = (h & 1) ? !(flip < bad_to_good) : flip < good_to_bad;
      chain[e] = h << 1 | static_cast<std::uint64_t>(bad);
      threshold_now = bad ? threshold_bad : threshold_good;
      threshold_then = (chain[e] >> d & 1) ? threshold_bad : threshold_good;  // at step k - d
    }
    // the message sent now: counted now if it is lost
    const bool gone_now = lossy && lost_at(mix_bits(key_sent, e), threshold_now);
    lost[e] += gone_now;
    if (gone_now) trace.lost(e, k, history[k_slot * row_size + from[e]]);
    // the message sent at s = k - d_e can first arrive now: queued at k + its jitter, unless lost
    const std::int64_t s = k - d;
    std::uint64_t q = queue[e];
    {
      const std::uint64_t key = link_delay ? step_key(seed, static_cast<std::uint64_t>(s), stream_message) : key_queued;
      const std::uint64_t bits = mix_bits(key, e);
      const bool queued = s >= 0 && !(lossy && lost_at(bits, threshold_then));
      std::int64_t o = 0;
      if (geometric_tail) {  // P(extra = m) ∝ (1-p) p^m: the tails it passes (they only decrease)
        const double u = jitter_uniform(bits);
        for (std::int32_t m = 0; m < jitter_max; ++m) o += u < geometric_tail[m];
      } else if (jitter) {
        o = static_cast<std::int64_t>(jitter_uniform(bits) * span);
      }
      if (fifo) {  // not before the last message queued on this link (q | 1: none gives 0)
        const std::int64_t last = (63 - __builtin_clzll(q | 1)) / 8;
        o = o > last ? o : last;
      }
      const int shift = static_cast<int>(8 * o);  // a message landing on the same step is older
      if constexpr (Trace::enabled) {
        const std::int64_t older = static_cast<std::int64_t>(q >> shift & 0xFF);
        if (queued && older != 0) {  // it was queued at offset older - 1 from its own queueing step
          const std::int64_t sent_older = s + o - (older - 1);
          trace.superseded(e, sent_older, k + o, history[row_slot(k_slot, window, k - sent_older) * row_size + from[e]]);
        }
      }
      const std::uint64_t with = (q & ~(std::uint64_t{0xFF} << shift)) | (static_cast<std::uint64_t>(o + 1) << shift);
      q = queued ? with : q;
    }
    // what lands now; the receiver keeps it if it is fresher than what it holds
    const std::int64_t b = static_cast<std::int64_t>(q & 0xFF);
    queue[e] = q >> 8;
    const std::int64_t sent = s - (b - (b != 0));  // b = 0: a row in the window, not used
    const std::int64_t before = held_sent[e];
    const bool fresher = b != 0 && sent >= before;
    const std::int64_t now_held = fresher ? sent : before;
    held_sent[e] = now_held;
    // b = 0: no arrival; row k stands in, so that the loads below stay unconditional and read only
    // rows that were written
    const double* row = history + row_slot(k_slot, window, b != 0 ? k - sent : 0) * row_size;
    if (b != 0) trace.delivered(e, sent, k, row[from[e]], fresher);
    for (std::int32_t c = 0; c < dims; ++c) {  // loads made unconditional, so that they select
      double& v = held[static_cast<std::size_t>(c) * n + e];
      const double heard = row[c * stride + from[e]];
      v = fresher ? heard : v;
      if (held_own) {
        double& w = held_own[static_cast<std::size_t>(c) * n + e];
        const double own = row[c * stride + to[e]];
        w = fresher ? own : w;
      }
    }
    const std::int64_t age = k - now_held;
    age_sum[e] += age;
    age_max[e] = age > age_max[e] ? age : age_max[e];
    return gone_now;
  }
};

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

std::int64_t exchange_portable(const WindowStep& p, const WindowLinks& l) {
  const PortableLink link(p, l);
  const RowPrefetch prefetch(p, link.k_slot);
  std::int64_t lost_now = 0;
  for (std::size_t e = 0; e < p.links; ++e) {
    prefetch(p, e);
    lost_now += link(e);
  }
  return lost_now;
}

#ifdef VIPRO_WINDOW_X86
// The same steps, four links at a time with AVX2, which lacks 64-bit multiplies, conversions
// between doubles and 64-bit integers, and 64-bit max: each is built from exact pieces, so the bits
// match the portable loop. The last links (fewer than four) go through that loop.
#define VIPRO_AVX2 gnu::target("avx2"), gnu::always_inline
[[VIPRO_AVX2]] inline __m256i set4(std::uint64_t v) { return _mm256_set1_epi64x(static_cast<long long>(v)); }
// a * b mod 2^64 from 32-bit halves
[[VIPRO_AVX2]] inline __m256i mul64(__m256i a, __m256i b) {
  const __m256i cross = _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), b),
                                         _mm256_mul_epu32(a, _mm256_srli_epi64(b, 32)));
  return _mm256_add_epi64(_mm256_mul_epu32(a, b), _mm256_slli_epi64(cross, 32));
}
[[VIPRO_AVX2]] inline __m256i mix4(__m256i key, __m256i link_golden) {
  __m256i z = _mm256_add_epi64(_mm256_xor_si256(key, link_golden), set4(golden));
  z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), set4(mix1));
  z = mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), set4(mix2));
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}
// exact doubles of integers below 2^52 (2^52 + x has x as its low mantissa bits), and below 2^53
[[VIPRO_AVX2]] inline __m256d small_double(__m256i x) {
  const __m256d magic = _mm256_set1_pd(0x1.0p52);
  return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(x, _mm256_castpd_si256(magic))), magic);
}
[[VIPRO_AVX2]] inline __m256d double53(__m256i x) {  // hi * 2^26 + lo: both exact, and so the sum
  const __m256d hi = _mm256_mul_pd(small_double(_mm256_srli_epi64(x, 26)), _mm256_set1_pd(0x1.0p26));
  return _mm256_add_pd(hi, small_double(_mm256_and_si256(x, set4(loss_bits))));
}
[[VIPRO_AVX2]] inline __m256i lost4(__m256i bits, __m256d threshold) {  // all ones where lost
  return _mm256_castpd_si256(_mm256_cmp_pd(small_double(_mm256_and_si256(bits, set4(loss_bits))), threshold, _CMP_LT_OQ));
}
[[VIPRO_AVX2]] inline __m256d uniform4(__m256i bits) {  // jitter_uniform
  return _mm256_mul_pd(double53(_mm256_srli_epi64(bits, 11)), _mm256_set1_pd(0x1.0p-53));
}
[[VIPRO_AVX2]] inline __m256i below4(__m256d u, double threshold) {  // all ones where u < threshold
  return _mm256_castpd_si256(_mm256_cmp_pd(u, _mm256_set1_pd(threshold), _CMP_LT_OQ));
}
// the jitter's extra steps, floor(jitter_uniform(bits) * span), as in the portable loop
[[VIPRO_AVX2]] inline __m256i jitter4(__m256i bits, __m256d span) {
  return _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(_mm256_mul_pd(uniform4(bits), span)));
}
[[VIPRO_AVX2]] inline __m256i max64(__m256i a, __m256i b) { return _mm256_blendv_epi8(a, b, _mm256_cmpgt_epi64(b, a)); }
[[VIPRO_AVX2]] inline __m256i load_i32x4(const std::int32_t* at) {
  return _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(at)));
}

[[gnu::target("avx2")]] std::int64_t exchange_avx2(const WindowStep& p, const WindowLinks& l) {
  const PortableLink tail(p, l);
  const RowPrefetch prefetch(p, tail.k_slot);
  const std::int64_t k = p.k;
  const __m256i vk = _mm256_set1_epi64x(k), zero = _mm256_setzero_si256(), one = _mm256_set1_epi64x(1);
  const __m256i key_sent = set4(tail.key_sent), key_queued = set4(tail.key_queued), key_state = set4(tail.key_state);
  const __m256d good = _mm256_set1_pd(p.threshold_good), bad = _mm256_set1_pd(p.threshold_bad);
  const __m256i seed_stream = set4(step_key(p.seed, 0, stream_message)), step_mul = set4(step_multiplier);
  const __m256i v_slot = _mm256_set1_epi64x(tail.k_slot), v_window = _mm256_set1_epi64x(p.window);
  const __m256i row_size = _mm256_set1_epi64x(p.row_size);  // below 2^32 (checked by the dispatcher)
  const __m256d span = _mm256_set1_pd(static_cast<double>(p.jitter_span));
  const __m256d threshold_all = _mm256_set1_pd(p.loss_threshold);
  const bool jitter = p.jitter_span > 1;
  const std::size_t n = p.links;
  __m256i link_golden = _mm256_set_epi64x(static_cast<long long>(3 * golden), static_cast<long long>(2 * golden),
                                          static_cast<long long>(golden), 0);
  const __m256i golden4 = set4(4 * golden);
  std::int64_t lost_now = 0;
  std::size_t e = 0;
  for (; e + 4 <= n; e += 4, link_golden = _mm256_add_epi64(link_golden, golden4)) {
    prefetch(p, e);
    const __m256i d = p.link_delay ? load_i32x4(p.link_delay + e) : _mm256_set1_epi64x(p.base);
    __m256d threshold_now = p.link_threshold ? _mm256_loadu_pd(p.link_threshold + e) : threshold_all;
    __m256d threshold_then = threshold_now;
    if (p.gilbert) {  // the chain moves; the states now and at step k - d set the two loss rates
      const __m256d flip = uniform4(mix4(key_state, link_golden));
      auto* cp = reinterpret_cast<__m256i*>(l.chain + e);
      const __m256i h = _mm256_loadu_si256(cp);
      const __m256i was_bad = _mm256_cmpeq_epi64(_mm256_and_si256(h, one), one);
      const __m256i now_bad = _mm256_or_si256(_mm256_andnot_si256(below4(flip, p.bad_to_good), was_bad),
                                              _mm256_andnot_si256(was_bad, below4(flip, p.good_to_bad)));
      const __m256i moved = _mm256_or_si256(_mm256_slli_epi64(h, 1), _mm256_and_si256(now_bad, one));
      _mm256_storeu_si256(cp, moved);
      threshold_now = _mm256_blendv_pd(good, bad, _mm256_castsi256_pd(now_bad));
      const __m256i then_bad = _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_srlv_epi64(moved, d), one), one);
      threshold_then = _mm256_blendv_pd(good, bad, _mm256_castsi256_pd(then_bad));
    }
    if (p.lossy) {  // every lane, as in the AVX-512 loop
      const __m256i gone = lost4(mix4(key_sent, link_golden), threshold_now);
      lost_now += __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(gone))));
      auto* c = reinterpret_cast<__m256i*>(l.lost + e);
      _mm256_storeu_si256(c, _mm256_sub_epi64(_mm256_loadu_si256(c), gone));
    }
    const __m256i s = _mm256_sub_epi64(vk, d);
    __m256i queued = _mm256_cmpgt_epi64(s, _mm256_set1_epi64x(-1));
    auto* qp = reinterpret_cast<__m256i*>(l.queue + e);
    __m256i q = _mm256_loadu_si256(qp);
    const __m256i bits = mix4(p.link_delay ? _mm256_xor_si256(seed_stream, mul64(s, step_mul)) : key_queued, link_golden);
    if (p.lossy) queued = _mm256_andnot_si256(lost4(bits, threshold_then), queued);
    __m256i o = zero;
    if (p.geometric_tail) {
      const __m256d u = uniform4(bits);
      for (std::int32_t t = 0; t + 1 < p.jitter_span; ++t) o = _mm256_sub_epi64(o, below4(u, p.geometric_tail[t]));
    } else if (jitter) {
      o = jitter4(bits, span);
    }
    if (p.fifo) {  // highest occupied byte: q's top byte is at most 8, so signed compares do
      __m256i last = zero;
      for (int j = 1; j < 8; ++j)
        last = _mm256_sub_epi64(last, _mm256_cmpgt_epi64(q, set4((std::uint64_t{1} << (8 * j)) - 1)));
      o = max64(o, last);
    }
    const __m256i shift = _mm256_slli_epi64(o, 3);
    const __m256i with = _mm256_or_si256(_mm256_andnot_si256(_mm256_sllv_epi64(set4(0xFF), shift), q),
                                         _mm256_sllv_epi64(_mm256_add_epi64(o, one), shift));
    q = _mm256_blendv_epi8(q, with, queued);
    const __m256i b = _mm256_and_si256(q, set4(0xFF));
    _mm256_storeu_si256(qp, _mm256_srli_epi64(q, 8));
    auto* hp = reinterpret_cast<__m256i*>(l.held_sent + e);
    __m256i held_sent = _mm256_loadu_si256(hp);
    const __m256i landed = _mm256_cmpgt_epi64(b, zero);
    const __m256i sent = _mm256_sub_epi64(s, _mm256_add_epi64(b, landed));  // s - (b - 1) where landed
    const __m256i fresher = _mm256_and_si256(landed, _mm256_cmpgt_epi64(sent, _mm256_sub_epi64(held_sent, one)));
    if (!_mm256_testz_si256(fresher, fresher)) {
      held_sent = _mm256_blendv_epi8(held_sent, sent, fresher);
      _mm256_storeu_si256(hp, held_sent);
      __m256i r = _mm256_sub_epi64(v_slot, _mm256_sub_epi64(vk, sent));
      r = _mm256_add_epi64(r, _mm256_and_si256(v_window, _mm256_cmpgt_epi64(zero, r)));
      const __m256i row = _mm256_mul_epu32(r, row_size);  // where the row starts, in doubles
      const __m256i from = _mm256_add_epi64(row, load_i32x4(p.from + e));
      const __m256i to = l.held_own ? _mm256_add_epi64(row, load_i32x4(p.to + e)) : zero;
      const __m256d take = _mm256_castsi256_pd(fresher);
      for (std::int32_t c = 0; c < p.dimensions; ++c) {
        const double* block = p.history + c * p.stride;
        double* held = l.held + c * n + e;
        _mm256_storeu_pd(held, _mm256_mask_i64gather_pd(_mm256_loadu_pd(held), block, from, take, 8));
        if (l.held_own) {
          double* own = l.held_own + c * n + e;
          _mm256_storeu_pd(own, _mm256_mask_i64gather_pd(_mm256_loadu_pd(own), block, to, take, 8));
        }
      }
    }
    const __m256i age = _mm256_sub_epi64(vk, held_sent);
    auto* sum = reinterpret_cast<__m256i*>(l.age_sum + e);
    auto* top = reinterpret_cast<__m256i*>(l.age_max + e);
    _mm256_storeu_si256(sum, _mm256_add_epi64(_mm256_loadu_si256(sum), age));
    _mm256_storeu_si256(top, max64(_mm256_loadu_si256(top), age));
  }
  for (; e < n; ++e) lost_now += tail(e);
  return lost_now;
}
#undef VIPRO_AVX2
#endif

#ifdef VIPRO_WINDOW_X86
// The same steps, eight links at a time. Every operation is an integer one or an exact conversion,
// apart from the jitter's product, which is the same IEEE multiply: the bits match the loop above.
#define VIPRO_AVX512 gnu::target("avx512f,avx512dq,avx512cd"), gnu::always_inline
[[VIPRO_AVX512]] inline __m512i mix8(__m512i key, __m512i link_golden) {
  __m512i z = _mm512_add_epi64(_mm512_xor_si512(key, link_golden), _mm512_set1_epi64(static_cast<long long>(golden)));
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 30)), _mm512_set1_epi64(static_cast<long long>(mix1)));
  z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 27)), _mm512_set1_epi64(static_cast<long long>(mix2)));
  return _mm512_xor_si512(z, _mm512_srli_epi64(z, 31));
}
[[VIPRO_AVX512]] inline __m512d uniform8(__m512i bits) {  // jitter_uniform
  return _mm512_mul_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(bits, 11)), _mm512_set1_pd(0x1.0p-53));
}
[[VIPRO_AVX512]] inline __mmask8 below8(__m512d u, double threshold) {
  return _mm512_cmp_pd_mask(u, _mm512_set1_pd(threshold), _CMP_LT_OQ);
}
[[VIPRO_AVX512]] inline __m512i jitter8(__m512i bits, __m512d span) {
  return _mm512_cvttpd_epi64(_mm512_mul_pd(uniform8(bits), span));
}
[[VIPRO_AVX512]] inline __m512i set8(std::uint64_t v) { return _mm512_set1_epi64(static_cast<long long>(v)); }
// eight 32-bit integers, widened
[[VIPRO_AVX512]] inline __m512i load_i32(__mmask8 m, const std::int32_t* at) {
  return _mm512_cvtepi32_epi64(_mm512_castsi512_si256(_mm512_maskz_loadu_epi32(m, at)));
}
[[VIPRO_AVX512]] inline __mmask8 lost8(__m512i bits, __m512d threshold) {
  const __m512d u = _mm512_cvtepu64_pd(_mm512_and_si512(bits, _mm512_set1_epi64(static_cast<long long>(loss_bits))));
  return _mm512_cmp_pd_mask(u, threshold, _CMP_LT_OQ);
}

[[gnu::target("avx512f,avx512dq,avx512cd")]] std::int64_t exchange_avx512(const WindowStep& p, const WindowLinks& l) {
  const PortableLink step(p, l);  // this step's draw keys and slot
  const std::int64_t k = p.k, k_slot = step.k_slot;
  const __m512i vk = _mm512_set1_epi64(k);
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1);
  const __m512i key_sent = set8(step.key_sent), key_queued = set8(step.key_queued), key_state = set8(step.key_state);
  const __m512d good = _mm512_set1_pd(p.threshold_good), bad = _mm512_set1_pd(p.threshold_bad);
  const __m512i seed_stream = set8(step_key(p.seed, 0, stream_message)), step_mul = set8(step_multiplier);
  const __m512i v_slot = _mm512_set1_epi64(k_slot), v_window = _mm512_set1_epi64(p.window);
  const __m512d span = _mm512_set1_pd(static_cast<double>(p.jitter_span));
  const __m512d threshold_all = _mm512_set1_pd(p.loss_threshold);
  const bool jitter = p.jitter_span > 1;
  const std::size_t n = p.links;
  __m512i link_golden = _mm512_mullo_epi64(_mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0), _mm512_set1_epi64(static_cast<long long>(golden)));
  const __m512i golden8 = _mm512_set1_epi64(static_cast<long long>(8 * golden));
  const RowPrefetch prefetch(p, k_slot);
  // where the rows of k - base - o start, o = 0 .. jitter_max, in doubles from the history's start
  alignas(64) long long candidate_rows[8] = {};
  for (std::int64_t o = 0; o < p.jitter_span; ++o) candidate_rows[o] = row_slot(k_slot, p.window, p.base + o) * p.row_size;
  const __m512i candidates = _mm512_load_si512(candidate_rows);
  const __m512i row_size = _mm512_set1_epi64(p.row_size);
  std::int64_t lost_now = 0;
  for (std::size_t e = 0; e < n; e += 8, link_golden = _mm512_add_epi64(link_golden, golden8)) {
    prefetch(p, e);
    const __mmask8 m = n - e >= 8 ? __mmask8{0xFF} : static_cast<__mmask8>((1u << (n - e)) - 1);
    const __m512i d = p.link_delay ? load_i32(m, p.link_delay + e) : _mm512_set1_epi64(p.base);
    __m512d threshold_now = p.link_threshold ? _mm512_maskz_loadu_pd(m, p.link_threshold + e) : threshold_all;
    __m512d threshold_then = threshold_now;
    if (p.gilbert) {  // the chain moves; the states now and at step k - d set the two loss rates
      const __m512d flip = uniform8(mix8(key_state, link_golden));
      const __m512i h = _mm512_maskz_loadu_epi64(m, l.chain + e);
      const __mmask8 was_bad = _mm512_test_epi64_mask(h, one);
      const __mmask8 now_bad = (was_bad & ~below8(flip, p.bad_to_good)) | (~was_bad & below8(flip, p.good_to_bad));
      const __m512i moved = _mm512_or_si512(_mm512_slli_epi64(h, 1), _mm512_maskz_mov_epi64(now_bad, one));
      _mm512_mask_storeu_epi64(l.chain + e, m, moved);
      threshold_now = _mm512_mask_blend_pd(now_bad, good, bad);
      threshold_then = _mm512_mask_blend_pd(_mm512_test_epi64_mask(_mm512_srlv_epi64(moved, d), one), good, bad);
    }
    if (p.lossy) {
      const __mmask8 gone = m & lost8(mix8(key_sent, link_golden), threshold_now);
      // every lane, lost or not: a dense stream the hardware prefetcher follows
      lost_now += __builtin_popcount(gone);
      const __m512i c = _mm512_maskz_loadu_epi64(m, l.lost + e);
      _mm512_mask_storeu_epi64(l.lost + e, m, _mm512_mask_add_epi64(c, gone, c, one));
    }
    const __m512i s = _mm512_sub_epi64(vk, d);
    __mmask8 queued = m & _mm512_cmpge_epi64_mask(s, zero);
    __m512i q = _mm512_maskz_loadu_epi64(m, l.queue + e);
    if (queued) {
      const __m512i key = p.link_delay ? _mm512_xor_si512(seed_stream, _mm512_mullo_epi64(s, step_mul)) : key_queued;
      const __m512i bits = mix8(key, link_golden);
      if (p.lossy) queued &= ~lost8(bits, threshold_then);
      __m512i o = zero;
      if (p.geometric_tail) {
        const __m512d u = uniform8(bits);
        for (std::int32_t t = 0; t + 1 < p.jitter_span; ++t) o = _mm512_mask_add_epi64(o, below8(u, p.geometric_tail[t]), o, one);
      } else if (jitter) {
        o = jitter8(bits, span);
      }
      if (p.fifo)  // highest occupied byte; lzcnt(0) = 64 gives -1
        o = _mm512_max_epi64(o, _mm512_srai_epi64(_mm512_sub_epi64(_mm512_set1_epi64(63), _mm512_lzcnt_epi64(q)), 3));
      const __m512i shift = _mm512_slli_epi64(o, 3);
      const __m512i cleared = _mm512_andnot_si512(_mm512_sllv_epi64(_mm512_set1_epi64(0xFF), shift), q);
      q = _mm512_mask_mov_epi64(q, queued, _mm512_or_si512(cleared, _mm512_sllv_epi64(_mm512_add_epi64(o, one), shift)));
    }
    const __m512i b = _mm512_and_si512(q, _mm512_set1_epi64(0xFF));
    _mm512_mask_storeu_epi64(l.queue + e, m, _mm512_srli_epi64(q, 8));
    __m512i held_sent = _mm512_maskz_loadu_epi64(m, l.held_sent + e);
    const __mmask8 landed = m & _mm512_cmpneq_epi64_mask(b, zero);
    if (landed) {
      const __m512i sent = _mm512_sub_epi64(s, _mm512_sub_epi64(b, one));
      const __mmask8 fresher = landed & _mm512_cmpge_epi64_mask(sent, held_sent);
      if (fresher) {
        held_sent = _mm512_mask_mov_epi64(held_sent, fresher, sent);
        _mm512_mask_storeu_epi64(l.held_sent + e, fresher, held_sent);
        __m512i row;  // where the row of `sent` starts, in doubles
        if (p.link_delay) {
          __m512i r = _mm512_sub_epi64(v_slot, _mm512_sub_epi64(vk, sent));
          r = _mm512_mask_add_epi64(r, _mm512_cmplt_epi64_mask(r, zero), r, v_window);
          row = _mm512_mullo_epi64(r, row_size);
        } else {  // one of the jitter_max + 1 rows k - base - o, o = b - 1
          row = _mm512_permutexvar_epi64(_mm512_sub_epi64(b, one), candidates);
        }
        const __m512i from = _mm512_add_epi64(row, load_i32(fresher, p.from + e));
        const __m512i to = l.held_own ? _mm512_add_epi64(row, load_i32(fresher, p.to + e)) : zero;
        for (std::int32_t c = 0; c < p.dimensions; ++c) {
          const double* block = p.history + c * p.stride;
          const __m512d v = _mm512_mask_i64gather_pd(_mm512_setzero_pd(), fresher, from, block, 8);
          _mm512_mask_storeu_pd(l.held + c * n + e, fresher, v);
          if (l.held_own) {
            const __m512d w = _mm512_mask_i64gather_pd(_mm512_setzero_pd(), fresher, to, block, 8);
            _mm512_mask_storeu_pd(l.held_own + c * n + e, fresher, w);
          }
        }
      }
    }
    const __m512i age = _mm512_sub_epi64(vk, held_sent);
    _mm512_mask_storeu_epi64(l.age_sum + e, m, _mm512_add_epi64(_mm512_maskz_loadu_epi64(m, l.age_sum + e), age));
    _mm512_mask_storeu_epi64(l.age_max + e, m, _mm512_max_epi64(_mm512_maskz_loadu_epi64(m, l.age_max + e), age));
  }
  return lost_now;
}
#undef VIPRO_AVX512
#endif

}  // namespace

std::int64_t window_exchange_traced(const WindowStep& p, const WindowLinks& l, MessageObserver& observer) {
  const PortableLink link(p, l);
  ObserverTrace trace{p, observer};
  std::int64_t lost_now = 0;
  for (std::size_t e = 0; e < p.links; ++e) lost_now += link.step(e, trace);
  return lost_now;
}

bool window_isa_supported(int isa) {
  if (isa == 0) return true;
#ifdef VIPRO_WINDOW_X86
  __builtin_cpu_init();
  if (isa == 1) return __builtin_cpu_supports("avx2");
  if (isa == 2)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd");
#endif
  return false;
}

int window_best_isa() {
  static const int best = window_isa_supported(2) ? 2 : window_isa_supported(1) ? 1 : 0;
  return best;
}

#ifdef VIPRO_WINDOW_X86
namespace {
[[gnu::target("avx2")]] std::int64_t jitter_avx2(std::uint64_t bits, std::int32_t span) {
  return _mm256_extract_epi64(jitter4(set4(bits), _mm256_set1_pd(span)), 0);
}
[[gnu::target("avx512f,avx512dq,avx512cd")]] std::int64_t jitter_avx512(std::uint64_t bits, std::int32_t span) {
  alignas(64) long long o[8];
  _mm512_store_si512(o, jitter8(_mm512_set1_epi64(static_cast<long long>(bits)), _mm512_set1_pd(span)));
  return o[0];
}
}  // namespace
#endif

std::int64_t window_jitter(int isa, std::uint64_t bits, std::int32_t span) {
#ifdef VIPRO_WINDOW_X86
  if (isa == 2) return jitter_avx512(bits, span);
  if (isa == 1) return jitter_avx2(bits, span);
#endif
  (void)isa;
  return static_cast<std::int64_t>(jitter_uniform(bits) * static_cast<double>(span));
}

std::int64_t window_exchange(int isa, const WindowStep& p, const WindowLinks& l) {
#ifdef VIPRO_WINDOW_X86
  if (isa == 2) return exchange_avx512(p, l);
  if (isa == 1 && p.row_size < (std::int64_t{1} << 32)) return exchange_avx2(p, l);  // 32-bit row offsets
#endif
  (void)isa;
  return exchange_portable(p, l);
}

}  // namespace vipro::core::detail
