// The band kernel of a ring's or a path's block (band_law.hpp).
#include "band_law.hpp"

// The vector helpers below are inlined where they are used; GCC's note that passing 32-byte
// vectors by value changed ABI does not apply to them.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <limits>

namespace vipro::distributed::detail {

namespace {

using core::UpdateRule;

// W doubles in one vector (GCC/Clang's vector extension; without AVX the compiler splits it into
// SSE2 pairs). Every operation is element-wise and min/max are exact, so the bits are the scalar
// code's.
constexpr int W = 4;
typedef double vec __attribute__((vector_size(W * sizeof(double))));
[[gnu::always_inline]] inline vec load(const double* p) {
  vec v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, vec v) { __builtin_memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline vec splat(double x) { return vec{} + x; }

// The row's range: lo, hi and `bad`, which turns NaN once a value is inf or NaN (v - v is 0 only
// for finite v), as core's row range does; in vectors, folded at the end
struct Lanes {
  vec lo = splat(std::numeric_limits<double>::infinity());
  vec hi = splat(-std::numeric_limits<double>::infinity());
  vec bad = splat(0.0);
  [[gnu::always_inline]] void add(vec v) {
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    bad += v - v;
  }
  [[gnu::always_inline]] void add(double x) { add(splat(x)); }
  core::RowRange fold() const {
    core::RowRange r{lo[0], hi[0], true};
    double b = 0.0;
    for (int j = 0; j < W; ++j) {
      r.lo = lo[j] < r.lo ? lo[j] : r.lo;
      r.hi = hi[j] > r.hi ? hi[j] : r.hi;
      b += bad[j];
    }
    r.finite = b == 0.0;
    return r;
  }
};

// the CSR kernel's arithmetic for one agent with unit weights: c + a Σ (x_j(k - d) - own term)
template <UpdateRule R>
double one_neighbour(double c, double self, double x, double a) {
  return c + a * (x - (R == UpdateRule::neighbor ? c : self));
}
template <UpdateRule R, class T>
[[gnu::always_inline]] inline T two_neighbours(T c, T self, T left, T right, T a) {
  if constexpr (R == UpdateRule::neighbor) return c + a * ((left - c) + (right - c));
  else return c + a * ((left - self) + (right - self));
}

// Agents [first, last) of the band, each with both neighbours (the first's left one and the last's
// right one given, as they were before any store). x(k - d) goes through a small buffer a chunk at
// a time, so that the loop that stores reads its neighbours from the buffer alone: it may then
// store into the row it reads (out = del; and = cur when d = 0: each x_i(k) is loaded before its
// slot is stored).
template <UpdateRule R>
[[gnu::always_inline]] inline void interior_body(const double* cur, const double* del, double* out, std::int32_t first,
                                                 std::int32_t last, double left, double right, double a, Lanes& out_range) {
  Lanes range = out_range;  // in registers through the loop (through the reference it went to memory every block)
  constexpr std::int32_t chunk = 1024;
  alignas(64) double d[chunk + 2];  // d[j + 1] = del[s + j]; d[0] and d[m + 1] its neighbours
  const vec av = splat(a);
  double carry = left;  // del[s - 1] as it was before the previous chunk's stores
  for (std::int32_t s = first; s < last; s += chunk) {
    const std::int32_t m = std::min(chunk, last - s);
    d[0] = carry;
    std::copy(del + s, del + s + m, d + 1);
    d[m + 1] = s + m < last ? del[s + m] : right;
    carry = d[m];
    const double* c = cur + s;
    double* o = out + s;
    std::int32_t j = 0;
    for (; j + W <= m; j += W) {
      const vec v = two_neighbours<R>(load(c + j), load(d + j + 1), load(d + j), load(d + j + 2), av);
      store(o + j, v);
      range.add(v);
    }
    for (; j < m; ++j) {
      const double v = two_neighbours<R>(c[j], d[j + 1], d[j], d[j + 2], a);
      o[j] = v;
      range.add(v);
    }
  }
  out_range = range;
}

// the loop compiled for AVX2 where the processor has it (4 doubles a vector: the same bits as the
// SSE2 pairs of the portable build, only faster), chosen once
template <UpdateRule R>
void interior_portable(const double* cur, const double* del, double* out, std::int32_t first, std::int32_t last,
                       double left, double right, double a, Lanes& range) {
  interior_body<R>(cur, del, out, first, last, left, right, a, range);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
template <UpdateRule R>
[[gnu::target("avx2")]] void interior_avx2(const double* cur, const double* del, double* out, std::int32_t first,
                                           std::int32_t last, double left, double right, double a, Lanes& range) {
  interior_body<R>(cur, del, out, first, last, left, right, a, range);
}
#endif
template <UpdateRule R>
void interior(const double* cur, const double* del, double* out, std::int32_t first, std::int32_t last, double left,
              double right, double a, Lanes& range) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return interior_avx2<R>(cur, del, out, first, last, left, right, a, range);
#endif
  interior_portable<R>(cur, del, out, first, last, left, right, a, range);
}

template <UpdateRule R>
core::RowRange band_kernel(const Band& b, const double* cur, const double* del, double* out, std::int32_t local,
                           double a) {
  const std::int32_t n = b.own, last = n - 1;
  // everything the ends read, before any store
  const double halo_left = b.left >= 0 ? del[b.left] : 0.0, halo_right = b.right >= 0 ? del[b.right] : 0.0;
  const double c0 = cur[0], d0 = del[0], d1 = del[1], cn = cur[last], dn = del[last], dp = del[last - 1];
  // a path's end agent hears one neighbour; it is left out of the run of agents with two
  const std::int32_t first = b.left >= 0 ? 0 : 1, end = b.right >= 0 ? n : last;
  Lanes range;
  interior<R>(cur, del, out, first, end, first == 0 ? halo_left : d0, end == n ? halo_right : dn, a, range);
  if (first == 1) {
    out[0] = one_neighbour<R>(c0, d0, d1, a);
    range.add(out[0]);
  }
  if (end == last) {
    out[last] = one_neighbour<R>(cn, dn, dp, a);
    range.add(out[last]);
  }
  // the halo hears nobody: its slots keep x(k), as the CSR kernel's (their owners' values replace them)
  for (std::int32_t h = n; h < local; ++h) out[h] = cur[h];
  return range.fold();
}

// A law whose kernel is the band's: the neighbor or the full law, one gain, the uniform delay
template <UpdateRule R>
class BandLaw final : public core::Protocol {
 public:
  explicit BandLaw(Band band) : Protocol(&advance_band), band_(band) {}
  UpdateRule rule() const override { return R; }
  bool writes_in_place() const override { return true; }

 private:
  static core::RowRange advance_band(const Protocol& self, const core::Graph& g, const core::Delivered& in,
                                     double* next) {
    return band_kernel<R>(static_cast<const BandLaw&>(self).band_, in.current, in.delayed, next, g.agents(), in.gain);
  }
  Band band_;
};

// whether local agent i's row is exactly {expected...} (in any order) with unit weights
bool row_is(const core::Graph& g, std::int32_t i, std::int32_t a, std::int32_t b) {
  const auto row = g.neighbours(i);
  for (double w : g.weights(i))
    if (w != 1.0) return false;
  if (b < 0) return row.size() == 1 && row[0] == a;
  return row.size() == 2 && ((row[0] == a && row[1] == b) || (row[0] == b && row[1] == a));
}

}  // namespace

std::optional<Band> band_of(const core::Graph& local, std::int32_t own) {
  if (own < 2 || own > local.agents()) return std::nullopt;
  Band band{.own = own};
  // the end agents' outer neighbours: a halo agent (local id >= own), or none
  auto outer = [&](std::int32_t i, std::int32_t inner) -> std::optional<std::int32_t> {
    const auto row = local.neighbours(i);
    if (row.size() == 1) return row[0] == inner ? std::optional<std::int32_t>(-1) : std::nullopt;
    if (row.size() != 2) return std::nullopt;
    const std::int32_t other = row[0] == inner ? row[1] : row[0];
    return other >= own ? std::optional<std::int32_t>(other) : std::nullopt;
  };
  const auto left = outer(0, 1), right = outer(own - 1, own - 2);
  if (!left || !right) return std::nullopt;
  band.left = *left;
  band.right = *right;
  if (!row_is(local, 0, 1, band.left) || !row_is(local, own - 1, own - 2, band.right)) return std::nullopt;
  for (std::int32_t i = 1; i + 1 < own; ++i)
    if (!row_is(local, i, i - 1, i + 1)) return std::nullopt;
  for (std::int32_t h = own; h < local.agents(); ++h)  // the halo hears nobody
    if (!local.neighbours(h).empty()) return std::nullopt;
  return band;
}

core::LawFactory band_law(UpdateRule rule, std::optional<Band> band) {
  if (!band) return nullptr;
  return [rule, b = *band](const core::Graph& g, const core::ProtocolInputs& in) -> std::unique_ptr<const core::Protocol> {
    if (in.per_link || in.per_agent_gain || in.switching || in.own_broadcast) return core::make_protocol(rule, g, in);
    if (rule == UpdateRule::neighbor) return std::make_unique<BandLaw<UpdateRule::neighbor>>(b);
    return std::make_unique<BandLaw<UpdateRule::full>>(b);
  };
}

core::RowRange band_step(UpdateRule rule, const Band& band, const double* cur, const double* del, double* out,
                         std::int32_t local_agents, double gain) {
  if (rule == UpdateRule::neighbor) return band_kernel<UpdateRule::neighbor>(band, cur, del, out, local_agents, gain);
  return band_kernel<UpdateRule::full>(band, cur, del, out, local_agents, gain);
}

}  // namespace vipro::distributed::detail
