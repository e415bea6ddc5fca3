// The ring kernel: neighbours i-1 and i+1 with unit weights, the paper's graph, at the widest
// vectors this processor has. Bit-identical to the CSR kernel of protocol.cpp (tested).
#include "kernels.hpp"
#include "isa.hpp"
#include "row_range.hpp"
#include "wide.hpp"

// The vector helpers below are always inlined into functions compiled for one instruction set;
// GCC's note that passing 32/64-byte vectors by value changed ABI does not apply to them.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

namespace vipro::core::detail {

namespace {

// How far ahead (in doubles) the stale row x(k - d) is prefetched. It was written d steps ago and
// lives in DRAM for large N; the hardware prefetcher alone leaves ~15 % on the table
// (tools/bench: BM_Step/1000000).
constexpr std::int64_t prefetch_ahead = 1024;

// Ring fast path: neighbours i-1 and i+1 with unit weights; bit-identical to the generic kernel.
//
// It writes in place: `out` may be the very row `del` (the slot of x(k-d) receives x(k+1), so the
// history needs d + 1 rows, not d + 2), and for d = 0 `cur` is that row too. Every value is read
// before its slot is overwritten: the vector loop loads each block of x(k-d) once, aligned, one
// block ahead of the store, and builds both neighbour vectors from registers by shuffles; agents 0
// and n-1, whose neighbours wrap around, are stored last. Rows start on 64-byte lines and have
// `row_padding` spare doubles at the end (the one-block-ahead load may read them).
// Writing into lines just read also saves the read-for-ownership of a fresh row: at N = 10^6 the
// step is bound by DRAM (tools/bench).
template <UpdateRule R, int W>
[[gnu::always_inline]] inline Range ring_body(const double* cur, const double* del, double* out,
                                              std::int64_t n, double a) {
  using V = Wide<W>;
  using vec = typename V::type;
  Range range;
  auto add = [&](double v) { range.add(v); };
  auto scalar = [&](double c, double self, double left, double right) {
    return R == UpdateRule::neighbor ? c + a * ((left - c) + (right - c))
                                     : c + a * ((left - self) + (right - self));
  };
  // the wrap-around agents first, from untouched rows; stored at the end
  const double first = scalar(cur[0], del[0], del[n - 1], del[1]);
  const double del_first = del[0];
  // scalar head up to the first aligned block, carrying the original left neighbour
  double left = del_first;
  std::int64_t i = 1;
  for (; i < std::min<std::int64_t>(W, n - 1); ++i) {
    const double self = del[i];
    const double v = scalar(cur[i], self, left, del[i + 1]);
    left = self;
    out[i] = v;
    add(v);
  }
  if (i + W < n - 1) {  // at least one whole block with its right neighbour inside the ring
    vec lo = V::splat(std::numeric_limits<double>::infinity());
    vec hi = V::splat(-std::numeric_limits<double>::infinity());
    vec bad = V::splat(0.0);
    const vec av = V::splat(a);
    vec prev = V::splat(left);   // last lane: the original del[i - 1]
    vec self = V::load(del + i); // the original del[i .. i + W)
    for (; i + W < n - 1; i += W) {
      __builtin_prefetch(del + i + prefetch_ahead, 1);
      const vec next = V::load(del + i + W);  // not yet overwritten; may reach into the padding
      const vec c = V::load(cur + i);
      const vec l = V::shift_in(prev, self);   // del[i - 1 .. i + W - 1)
      const vec r = V::shift_out(self, next);  // del[i + 1 .. i + W + 1)
      vec v;
      if constexpr (R == UpdateRule::neighbor)
        v = c + av * ((l - c) + (r - c));
      else
        v = c + av * ((l - self) + (r - self));
      V::store(out + i, v);
      lo = v < lo ? v : lo;
      hi = v > hi ? v : hi;
      bad += v - v;
      prev = self;
      self = next;
    }
    for (int j = 0; j < W; ++j) {
      range.lo = lo[j] < range.lo ? lo[j] : range.lo;
      range.hi = hi[j] > range.hi ? hi[j] : range.hi;
      range.bad += bad[j];
    }
    left = prev[W - 1];
  }
  // scalar tail up to n - 2
  for (; i < n - 1; ++i) {
    const double self = del[i];
    const double v = scalar(cur[i], self, left, del[i + 1]);
    left = self;
    out[i] = v;
    add(v);
  }
  // agent n - 1 hears n - 2 (original in `left`) and 0 (original saved before any store)
  const double last = scalar(cur[n - 1], del[n - 1], left, del_first);
  out[n - 1] = last;
  out[0] = first;
  add(first);
  add(last);
  return range;
}

template <UpdateRule R>
RowRange ring_generic(const double* cur, const double* del, double* out, std::int64_t n, double a) {
  return ring_body<R, 2>(cur, del, out, n, a).row_range();
}

// the AVX-512 kernel needs F only, a subset of Isa::avx512 (isa.hpp)
#if VIPRO_X86_ISAS
template <UpdateRule R>
[[gnu::target("avx2")]] RowRange ring_avx2(const double* cur, const double* del, double* out,
                                           std::int64_t n, double a) {
  return ring_body<R, 4>(cur, del, out, n, a).row_range();
}
template <UpdateRule R>
[[gnu::target("avx512f")]] RowRange ring_avx512(const double* cur, const double* del, double* out,
                                                std::int64_t n, double a) {
  return ring_body<R, 8>(cur, del, out, n, a).row_range();
}
#endif

template <UpdateRule R>
RingKernel ring_at(Isa isa) {
#if VIPRO_X86_ISAS
  if (isa == Isa::avx512) return &ring_avx512<R>;
  if (isa == Isa::avx2) return &ring_avx2<R>;
#endif
  (void)isa;
  return &ring_generic<R>;
}

}  // namespace

RingKernel ring_kernel(Isa isa, UpdateRule rule) {
  return rule == UpdateRule::neighbor ? ring_at<UpdateRule::neighbor>(isa) : ring_at<UpdateRule::full>(isa);
}

}  // namespace vipro::core::detail
