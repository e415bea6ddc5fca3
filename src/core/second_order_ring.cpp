// The second-order law's ring kernel (second_order.cpp): neighbours i - 1 and i + 1 with unit
// weights, under the uniform delay and one gain, at the widest vectors this processor has. The same
// arithmetic, element by element, as the CSR kernel, so every width gives the same bits (tested).
//
#include "second_order_ring.hpp"

#include <algorithm>
#include <limits>

#include "wide.hpp"

namespace vipro::core::detail {

namespace {

constexpr std::int64_t prefetch_ahead = 1024;  // doubles, as the first-order ring kernel

// One agent from values already read: its own x and v, and its neighbours' delayed ones.
struct Agent {
  double x, v, xl, vl, xu, vu;
};

inline void ring_agent(const SecondOrderRing& r, std::int64_t i, const Agent& a, Range& range) {
  const double acc = ((a.xl - a.x) + r.damping * (a.vl - a.v)) + ((a.xu - a.x) + r.damping * (a.vu - a.v));
  const double vn = a.v + r.ta * acc;
  const double xn = a.x + r.dt * a.v;
  r.v_next[i] = vn;
  r.x_next[i] = xn;
  range.add(xn);
  range.bad += vn - vn;  // a velocity gone inf or NaN ends the run now, not a step later
}

// In place, as the first-order ring kernel (ring_kernel.cpp): x(k+1), v(k+1) may be written over
// x(k - d), v(k - d), and for d = 0 that is x(k), v(k) too. Every value is read before its slot
// is overwritten: each block of the delayed rows is loaded once, one block ahead of the store,
// the neighbours are built from registers by shuffles, and agents 0 and n - 1 (whose neighbours
// wrap) are computed first and stored last. Writing into lines just read saves the
// read-for-ownership a fresh row costs: at N = 10^6 the step is bound by DRAM.
template <int W>
[[gnu::always_inline]] inline Range ring_body(const SecondOrderRing& r) {
  using V = Wide<W>;
  using vec = typename V::type;
  Range range;
  const std::int64_t n = r.n;
  const double *x = r.x, *v = r.v, *xd = r.xd, *vd = r.vd;
  // agents 0 and n - 1 read from untouched rows, stored at the end
  const Agent first{x[0], v[0], xd[n - 1], vd[n - 1], xd[1], vd[1]};
  const double xd0 = xd[0], vd0 = vd[0];
  const double xn1 = x[n - 1], vn1 = v[n - 1];
  Range ends;
  double first_x, first_v;
  {
    const SecondOrderRing to_here{nullptr, nullptr, nullptr, nullptr, &first_x, &first_v, n, r.ta, r.dt, r.damping};
    ring_agent(to_here, 0, first, ends);
  }
  double xl = xd0, vl = vd0;  // the original left neighbour of agent i
  std::int64_t i = 1;
  for (; i < std::min<std::int64_t>(W, n - 1); ++i) {  // scalar head to the first aligned block
    const double xs = xd[i], vs = vd[i];
    ring_agent(r, i, {x[i], v[i], xl, vl, xd[i + 1], vd[i + 1]}, range);
    xl = xs, vl = vs;
  }
  if (i + W < n - 1) {  // whole blocks whose right neighbour is inside the ring
    vec lo = V::splat(std::numeric_limits<double>::infinity());
    vec hi = V::splat(-std::numeric_limits<double>::infinity());
    vec bad = V::splat(0.0);
    const vec ta = V::splat(r.ta), dt = V::splat(r.dt), g = V::splat(r.damping);
    vec xprev = V::splat(xl), vprev = V::splat(vl);        // last lane: the original xd[i - 1]
    vec xself = V::load(xd + i), vself = V::load(vd + i);  // the original xd[i .. i + W)
    for (; i + W < n - 1; i += W) {
      __builtin_prefetch(xd + i + prefetch_ahead, 1);  // the delayed rows were written d steps ago:
      __builtin_prefetch(vd + i + prefetch_ahead, 1);  // in DRAM for large N
      const vec xnext = V::load(xd + i + W), vnext = V::load(vd + i + W);  // may reach into the padding
      const vec xc = V::load(x + i), vc = V::load(v + i);
      const vec xlv = V::shift_in(xprev, xself), xuv = V::shift_out(xself, xnext);
      const vec vlv = V::shift_in(vprev, vself), vuv = V::shift_out(vself, vnext);
      const vec vn = vc + ta * (((xlv - xc) + g * (vlv - vc)) + ((xuv - xc) + g * (vuv - vc)));
      const vec xn = xc + dt * vc;
      V::store(r.v_next + i, vn);
      V::store(r.x_next + i, xn);
      lo = xn < lo ? xn : lo;
      hi = xn > hi ? xn : hi;
      bad += (xn - xn) + (vn - vn);
      xprev = xself, vprev = vself;
      xself = xnext, vself = vnext;
    }
    for (int j = 0; j < W; ++j) {
      range.lo = lo[j] < range.lo ? lo[j] : range.lo;
      range.hi = hi[j] > range.hi ? hi[j] : range.hi;
      range.bad += bad[j];
    }
    xl = xprev[W - 1], vl = vprev[W - 1];
  }
  for (; i < n - 1; ++i) {  // scalar tail up to n - 2
    const double xs = xd[i], vs = vd[i];
    ring_agent(r, i, {x[i], v[i], xl, vl, xd[i + 1], vd[i + 1]}, range);
    xl = xs, vl = vs;
  }
  // agent n - 1 hears n - 2 (the original in xl) and 0 (saved before any store)
  ring_agent(r, n - 1, {xn1, vn1, xl, vl, xd0, vd0}, range);
  r.x_next[0] = first_x;
  r.v_next[0] = first_v;
  range.lo = ends.lo < range.lo ? ends.lo : range.lo;
  range.hi = ends.hi > range.hi ? ends.hi : range.hi;
  range.bad += ends.bad;
  return range;
}

RowRange ring_generic(const SecondOrderRing& r) { return ring_body<2>(r).row_range(); }

// the AVX-512 kernel needs F only, a subset of Isa::avx512 (isa.hpp)
#if VIPRO_X86_ISAS
[[gnu::target("avx2")]] RowRange ring_avx2(const SecondOrderRing& r) { return ring_body<4>(r).row_range(); }
[[gnu::target("avx512f")]] RowRange ring_avx512(const SecondOrderRing& r) { return ring_body<8>(r).row_range(); }
#endif

}  // namespace

SecondOrderRingKernel second_order_ring_kernel(Isa isa) {
#if VIPRO_X86_ISAS
  if (isa == Isa::avx512) return &ring_avx512;
  if (isa == Isa::avx2) return &ring_avx2;
#endif
  (void)isa;
  return &ring_generic;
}

}  // namespace vipro::core::detail
