#include "vipro/core/consensus.hpp"

#include "counter.hpp"
#include "exchange.hpp"
#include "kernels.hpp"

// The vector helpers below are always inlined into functions compiled for one instruction set;
// GCC's note that passing 32/64-byte vectors by value changed ABI does not apply to them.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace vipro::core {

namespace {

// Range of a freshly written row, gathered in the same pass that writes it (the row is then still in
// registers). Lanes keep the loop vectorisable without -ffast-math: min/max are exact in any order,
// and `bad` turns NaN once any value is inf or NaN (v - v is 0 only for finite v).
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double bad = 0.0;
};

constexpr int lanes = 8;

struct LaneRange {
  double lo[lanes], hi[lanes], bad[lanes];
  LaneRange() {
    for (int j = 0; j < lanes; ++j) {
      lo[j] = std::numeric_limits<double>::infinity();
      hi[j] = -std::numeric_limits<double>::infinity();
      bad[j] = 0.0;
    }
  }
  void add(int j, double v) {
    lo[j] = v < lo[j] ? v : lo[j];
    hi[j] = v > hi[j] ? v : hi[j];
    bad[j] += v - v;
  }
  Range fold() const {
    Range r;
    for (int j = 0; j < lanes; ++j) {
      r.lo = lo[j] < r.lo ? lo[j] : r.lo;
      r.hi = hi[j] > r.hi ? hi[j] : r.hi;
      r.bad += bad[j];
    }
    return r;
  }
};

// What agent i holds of its neighbours: under a uniform delay, the row x(k - d).
// The network-realism work replaces this policy (per-link delays, loss) behind the same calls.
struct UniformDelivery {
  const double* delayed;  // x_c(k - d)   (N)
  double neighbour(std::int64_t /*edge*/, std::int32_t j) const { return delayed[j]; }
  double own(std::int32_t i) const { return delayed[i]; }
};

// W doubles in one register (GCC/Clang vector extension: SSE2, AVX2, AVX-512 or NEON). Every
// operation is element-wise and min/max are exact, so each width gives the same bits.
typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));
typedef long long m2 __attribute__((vector_size(16)));  // shuffle masks
typedef long long m4 __attribute__((vector_size(32)));
typedef long long m8 __attribute__((vector_size(64)));
template <int W> struct WideType;
template <> struct WideType<2> { using type = v2d; using mask = m2; };
template <> struct WideType<4> { using type = v4d; using mask = m4; };
template <> struct WideType<8> { using type = v8d; using mask = m8; };

template <int W>
struct Wide {
  using type = typename WideType<W>::type;
  [[gnu::always_inline]] static type load(const double* p) {
    type v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
  }
  [[gnu::always_inline]] static void store(double* p, type v) { __builtin_memcpy(p, &v, sizeof v); }
  // W consecutive lanes of the concatenation (a, b), from lane Start: one shuffle
  template <int Start, int... I>
  [[gnu::always_inline]] static type window(type a, type b, std::integer_sequence<int, I...>) {
#if defined(__clang__)
    return __builtin_shufflevector(a, b, (Start + I)...);
#else
    using mask = typename WideType<W>::mask;
    return __builtin_shuffle(a, b, mask{(Start + I)...});
#endif
  }
  // (p[W-1], s[0], ..., s[W-2]): the left neighbours of block s
  [[gnu::always_inline]] static type shift_in(type p, type s) {
    return window<W - 1>(p, s, std::make_integer_sequence<int, W>{});
  }
  // (s[1], ..., s[W-1], q[0]): the right neighbours of block s
  [[gnu::always_inline]] static type shift_out(type s, type q) {
    return window<1>(s, q, std::make_integer_sequence<int, W>{});
  }
  [[gnu::always_inline]] static type splat(double x) {
    type v;
    for (int j = 0; j < W; ++j) v[j] = x;
    return v;
  }
};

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
  auto add = [&](double v) {
    range.lo = v < range.lo ? v : range.lo;
    range.hi = v > range.hi ? v : range.hi;
    range.bad += v - v;
  };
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
Range ring_generic(const double* cur, const double* del, double* out, std::int64_t n, double a) {
  return ring_body<R, 2>(cur, del, out, n, a);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
template <UpdateRule R>
[[gnu::target("avx2")]] Range ring_avx2(const double* cur, const double* del, double* out,
                                        std::int64_t n, double a) {
  return ring_body<R, 4>(cur, del, out, n, a);
}
template <UpdateRule R>
[[gnu::target("avx512f")]] Range ring_avx512(const double* cur, const double* del, double* out,
                                             std::int64_t n, double a) {
  return ring_body<R, 8>(cur, del, out, n, a);
}
#endif

// The widest vectors this processor has, chosen once; every choice gives the same bits.
template <UpdateRule R>
Range ring_kernel(const double* cur, const double* del, double* out, std::int64_t n, double a) {
  using Kernel = Range (*)(const double*, const double*, double*, std::int64_t, double);
  static const Kernel kernel = [] {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return static_cast<Kernel>(&ring_avx512<R>);
    if (__builtin_cpu_supports("avx2")) return static_cast<Kernel>(&ring_avx2<R>);
#endif
    return static_cast<Kernel>(&ring_generic<R>);
  }();
  return kernel(cur, del, out, n, a);
}

// Any graph: CSR rows, weights a_ij.
// What agent i holds when links differ: the values the network delivered, per link.
struct NetworkDelivery {
  const double* held;  // per link, this coordinate   (E)
  const double* own;   // the receiver's value at the held message's send step   (E)
  const std::uint8_t* up = nullptr;  // switching topologies: which links exist now; null: all
  bool link_up(std::int64_t edge) const { return up == nullptr || up[edge] != 0; }
  double neighbour(std::int64_t edge, std::int32_t /*j*/) const { return held[edge]; }
  double own_at(std::int64_t edge) const { return own[edge]; }
};

// the gain of agent i's update: one for all, or one each (local and age gains)
struct ScalarGain {
  double a;
  double operator()(std::int32_t) const { return a; }
};
struct AgentGain {
  const double* a;  // (N)
  double operator()(std::int32_t i) const { return a[i]; }
};

template <UpdateRule R, class Delivery, class Gain = ScalarGain>
Range csr_kernel(const Graph& g, const double* cur, const Delivery& held, double* out, Gain a) {
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const double* w = g.weights().data();
  const std::int32_t n = g.agents();
  LaneRange lr;
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int64_t b = off[i], e = off[i + 1];
    double v = cur[i];
    // the full rule subtracts the receiver's own value as of the held message (x_i(k - d))
    auto self = [&](std::int64_t k) {
      if constexpr (R == UpdateRule::neighbor) return cur[i];
      else if constexpr (requires { held.own_at(k); }) return held.own_at(k);
      else return held.own(i);
    };
    bool masked = false;  // links may be down (switching topologies)
    if constexpr (requires { held.up; }) {
      if (held.up != nullptr) {
        masked = true;
        bool any = false;
        double acc = 0.0;
        for (std::int64_t k = b; k < e; ++k) {
          if (!held.link_up(k)) continue;
          const double term = w[k] * (held.neighbour(k, nb[k]) - self(k));
          acc = any ? acc + term : term;  // the first term alone, as the plain sum starts
          any = true;
        }
        if (any) v = cur[i] + a(i) * acc;
      }
    }
    if (!masked && b < e) {
      double acc = w[b] * (held.neighbour(b, nb[b]) - self(b));
      for (std::int64_t k = b + 1; k < e; ++k) acc += w[k] * (held.neighbour(k, nb[k]) - self(k));
      v = cur[i] + a(i) * acc;
    }
    out[i] = v;
    lr.add(i % lanes, v);
  }
  return lr.fold();
}

// The ring over a per-link network, neighbor rule, one gain: agent i holds held[2i] from i-1 and
// held[2i+1] from i+1 (the ring's CSR order); the same arithmetic as csr_kernel, in blocks.
Range ring_held_kernel(const double* cur, const double* held, double* out, std::int64_t n, double a) {
  LaneRange lr;
  std::int64_t i = 0;
  for (; i + lanes <= n; i += lanes)
    for (int j = 0; j < lanes; ++j) {
      const std::int64_t q = i + j;
      const double c = cur[q];
      const double v = c + a * ((held[2 * q] - c) + (held[2 * q + 1] - c));
      out[q] = v;
      lr.add(j, v);
    }
  for (; i < n; ++i) {
    const double c = cur[i];
    const double v = c + a * ((held[2 * i] - c) + (held[2 * i + 1] - c));
    out[i] = v;
    lr.add(0, v);
  }
  return lr.fold();
}

// the ring kernel may write over the row it reads x(k - d) from; the generic one may not
bool writes_in_place(const Graph& g) { return g.topology() == Topology::ring && g.unit_weights(); }
// Whether x(k+1) goes straight into the slot of x(k - H), with no spare row. Under a per-link
// network it always can: its kernels read x(k) and the held values only, and the exchange of step
// k was the last to read x(k - H). The rows then never move (the windowed exchange relies on it).
bool writes_in_place(const Consensus& m) {
  if (m.def().network.active()) return true;
  return !m.def().gain.per_agent() && writes_in_place(m.graph());
}

template <UpdateRule R>
Range advance(const Graph& g, const double* cur, const double* del, double* out, double a) {
  if (writes_in_place(g)) return ring_kernel<R>(cur, del, out, g.agents(), a);
  return csr_kernel<R>(g, cur, UniformDelivery{del}, out, ScalarGain{a});
}

}  // namespace

namespace detail {

bool ring_width_supported(int width) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (width == 8) return __builtin_cpu_supports("avx512f");
  if (width == 4) return __builtin_cpu_supports("avx2");
#endif
  return width == 2;
}

RowRange ring_update(int width, UpdateRule rule, const double* cur, const double* del, double* out,
                     std::int64_t n, double a) {
  Range r;
  const bool nb = rule == UpdateRule::neighbor;
  switch (width) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    case 8: r = nb ? ring_avx512<UpdateRule::neighbor>(cur, del, out, n, a)
                   : ring_avx512<UpdateRule::full>(cur, del, out, n, a); break;
    case 4: r = nb ? ring_avx2<UpdateRule::neighbor>(cur, del, out, n, a)
                   : ring_avx2<UpdateRule::full>(cur, del, out, n, a); break;
#endif
    default: r = nb ? ring_generic<UpdateRule::neighbor>(cur, del, out, n, a)
                    : ring_generic<UpdateRule::full>(cur, del, out, n, a); break;
  }
  return {r.lo, r.hi, r.bad == 0.0};
}

}  // namespace detail

Consensus::Consensus(ConsensusDef def) : def_(std::move(def)) {
  const std::int32_t n = def_.graph.agents();
  if (n < 2) throw std::invalid_argument("the network needs at least 2 agents");
  if (def_.delay < 0) throw std::invalid_argument("network.delay must be >= 0");
  if (def_.dimensions < 1 || def_.dimensions > max_dimensions)
    throw std::invalid_argument("network.dimensions must be 1 or 2");
  def_.gain.validate();
  const auto dims = static_cast<std::size_t>(def_.dimensions);
  if (def_.initial.size() != static_cast<std::size_t>(n) * dims)
    throw std::invalid_argument("initial state has " + std::to_string(def_.initial.size()) +
                                " values, expected agents x dimensions = " +
                                std::to_string(static_cast<std::size_t>(n) * dims));
  for (double v : def_.initial)
    if (!std::isfinite(v)) throw std::invalid_argument("initial states must be finite");
  initial_by_coordinate_.resize(def_.initial.size());
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    for (std::size_t c = 0; c < dims; ++c)
      initial_by_coordinate_[c * static_cast<std::size_t>(n) + i] = def_.initial[i * dims + c];
  const NetworkDef& net = def_.network;
  history_delay_ = def_.delay;
  if (net.active()) {
    if (!net.link_delay.empty() && net.link_delay.size() != static_cast<std::size_t>(def_.graph.edge_count()))
      throw std::invalid_argument("network: one delay per link expected");
    if (!net.link_loss.empty() && net.link_loss.size() != static_cast<std::size_t>(def_.graph.edge_count()))
      throw std::invalid_argument("network: one loss rate per link expected");
    std::int32_t top = net.link_delay.empty() ? def_.delay : 0;  // per-link delays replace `delay`
    for (std::int32_t d : net.link_delay) {
      if (d < 0) throw std::invalid_argument("network: link delays must be >= 0");
      top = std::max(top, d);
    }
    if (net.jitter_max < 0) throw std::invalid_argument("network.jitter_max must be >= 0");
    auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };  // false for NaN too
    for (double p : {net.jitter_p, net.loss, net.ge_good_to_bad, net.ge_bad_to_good, net.ge_loss_good, net.ge_loss_bad})
      if (!probability(p)) throw std::invalid_argument("network: probabilities must be in [0, 1]");
    for (double p : net.link_loss)
      if (!probability(p)) throw std::invalid_argument("network: probabilities must be in [0, 1]");
    for (const NetworkDef::Phase& p : net.schedule)
      if (p.links.size() != static_cast<std::size_t>(def_.graph.edge_count()))
        throw std::invalid_argument("network.schedule: one entry per link expected");
    history_delay_ = top + (net.jitter == Jitter::none ? 0 : net.jitter_max);
  }
  initial_disagreement_ = disagreement(initial_by_coordinate_, n, def_.dimensions);
  if (!std::isfinite(initial_disagreement_))
    throw std::invalid_argument("the initial spread overflows a double");
}

std::span<const double> Consensus::initial(std::int32_t c) const {
  const auto n = static_cast<std::size_t>(agents());
  return std::span<const double>(initial_by_coordinate_).subspan(static_cast<std::size_t>(c) * n, n);
}

std::int64_t Consensus::history_bytes() const {
  const std::int64_t rows = static_cast<std::int64_t>(history_delay()) + (writes_in_place(*this) ? 1 : 2);
  return rows * agents() * dimensions() * static_cast<std::int64_t>(sizeof(double));
}

double disagreement(std::span<const double> x, std::int32_t agents, std::int32_t dimensions) {
  double worst = 0.0;
  for (std::int32_t c = 0; c < dimensions; ++c) {
    LaneRange lr;
    const double* v = x.data() + static_cast<std::ptrdiff_t>(c) * agents;
    for (std::int32_t i = 0; i < agents; ++i) lr.add(i % lanes, v[i]);
    const Range r = lr.fold();
    const double spread = r.bad == 0.0 ? r.hi - r.lo : std::numeric_limits<double>::quiet_NaN();
    if (!(spread <= worst)) worst = spread;  // NaN wins
  }
  return worst;
}

ConsensusState::ConsensusState(const Consensus& model)
    : agents_(model.agents()),
      dimensions_(model.dimensions()),
      delay_(model.delay()),
      disagreement_(model.initial_disagreement()) {
  // rows of D coordinate blocks, each starting on a 64-byte line, with row_padding spare doubles
  constexpr std::size_t line = 64 / sizeof(double);
  const std::size_t n = static_cast<std::size_t>(agents_);
  stride_ = static_cast<std::int64_t>((n + line - 1) / line * line + row_padding);
  const std::size_t row_size = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(dimensions_);
  delay_ = model.history_delay();
  const std::size_t slots = static_cast<std::size_t>(delay_) + 1;
  const bool spare = !writes_in_place(model);
  const std::size_t rows = slots + (spare ? 1 : 0) + 1;  // + x(0)
  history_.assign(rows * row_size + line, 0.0);
  double* base = history_.data();
  while (reinterpret_cast<std::uintptr_t>(base) % 64 != 0) ++base;
  for (std::size_t k = 0; k < slots; ++k) ring_.push_back(base + k * row_size);
  if (spare) spare_ = base + slots * row_size;
  initial_ = base + (rows - 1) * row_size;
  for (std::int32_t c = 0; c < dimensions_; ++c) {
    auto x0 = model.initial(c);
    std::copy(x0.begin(), x0.end(), initial_ + c * stride_);
    std::copy(x0.begin(), x0.end(), ring_[0] + c * stride_);
  }
  gain_ = model.def().gain.at(disagreement_, model.initial_disagreement());

  if (model.def().network.active()) {  // every link starts out holding x_j(0)
    const Graph& g = model.graph();
    const auto e = static_cast<std::size_t>(g.edge_count());
    const std::size_t window = slots;  // arrivals up to H steps ahead
    held_.resize(e * static_cast<std::size_t>(dimensions_));
    held_own_.resize(held_.size());
    receiver_.resize(e);
    for (std::int32_t i = 0; i < agents_; ++i)
      for (auto k = g.offsets()[static_cast<std::size_t>(i)]; k < g.offsets()[static_cast<std::size_t>(i) + 1]; ++k)
        receiver_[static_cast<std::size_t>(k)] = i;
    for (std::int32_t c = 0; c < dimensions_; ++c)
      for (std::size_t k = 0; k < e; ++k) {
        held_[c * e + k] = initial_[c * stride_ + g.neighbours()[k]];
        held_own_[c * e + k] = initial_[c * stride_ + receiver_[k]];
      }
    held_sent_.assign(e, 0);
    const NetworkDef& net = model.def().network;
    std::int32_t longest = model.delay();
    for (std::int32_t d : net.link_delay) longest = std::max(longest, d);
    const bool gilbert = net.loss_model == LossModel::gilbert_elliott;
    windowed_ = !net.trace && net.schedule.empty() &&
                (net.jitter == Jitter::none || net.jitter_max <= detail::window_jitter_max) &&
                (!gilbert || longest <= detail::window_chain_delay_max);
    if (windowed_) {
      queue_.assign(e, 0);
      if (gilbert) chain_.assign(e, 0);  // every link starts good
      for (double p : net.link_loss) loss_threshold_.push_back(detail::loss_threshold(p));
      if (net.jitter == Jitter::geometric)  // the general loop's tails: p, p*p, ... by products
        for (double tail = net.jitter_p; geometric_tail_.size() < static_cast<std::size_t>(net.jitter_max); tail *= net.jitter_p)
          geometric_tail_.push_back(tail);
    } else {
      calendar_.assign(e * window, -1);  // link-major: a link's window of arrivals on one or two lines
      last_arrival_.assign(e, 0);
      bad_.assign(e, 0);
    }
    age_sum_.assign(e, 0);
    age_max_.assign(e, 0);
    link_down_.assign(e, 0);
    link_lost_.assign(e, 0);
    if (model.def().network.trace) events_.reserve(3 * e);
  }
  if (model.def().gain.per_agent()) {
    gains_.assign(static_cast<std::size_t>(agents_), 0.0);
    initial_spread_.assign(static_cast<std::size_t>(agents_), 0.0);
  }
  prepare(model);
  if (model.def().gain.per_agent()) initial_spread_ = seen_spread_;  // s_i(0)
  if (model.def().gain.per_agent()) prepare(model);
}

const double* ConsensusState::row(std::int64_t k) const {
  if (k < 0) return initial_;
  return ring_[static_cast<std::size_t>(k % (static_cast<std::int64_t>(delay_) + 1))];
}

double* ConsensusState::row(std::int64_t k) {
  return const_cast<double*>(static_cast<const ConsensusState&>(*this).row(k));
}

std::span<const double> ConsensusState::x(std::int32_t c) const {
  return {row(step_) + c * stride_, static_cast<std::size_t>(agents_)};
}

std::span<const double> ConsensusState::delayed(std::int32_t c) const {
  return {row(step_ - delay_) + c * stride_, static_cast<std::size_t>(agents_)};
}

void step(const Consensus& model, ConsensusState& s) {
  if (!s.finite_) return;
  const Graph& g = model.graph();
  const double* cur = s.row(s.step_);
  const double* del = s.row(s.step_ - s.delay_);
  // x(k+1) takes the slot of x(k - d): in place for the ring kernel, else through the spare row
  double* out = s.spare_ ? s.spare_ : s.row(s.step_ + 1);
  const bool networked = model.def().network.active();
  const bool agent_gains = model.def().gain.per_agent();
  const auto links = static_cast<std::ptrdiff_t>(g.edge_count());
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < s.dimensions_; ++c) {
    const std::ptrdiff_t o = c * s.stride_;
    Range r;
    const bool nb_rule = model.def().rule == UpdateRule::neighbor;
    if (networked) {
      const NetworkDelivery held{s.held_.data() + c * links, s.held_own_.data() + c * links, s.link_up_};
      if (agent_gains) {
        const AgentGain a{s.gains_.data()};
        r = nb_rule ? csr_kernel<UpdateRule::neighbor>(g, cur + o, held, out + o, a)
                    : csr_kernel<UpdateRule::full>(g, cur + o, held, out + o, a);
      } else if (nb_rule && !s.link_up_ && g.topology() == Topology::ring && g.unit_weights()) {
        r = ring_held_kernel(cur + o, held.held, out + o, g.agents(), s.gain_);
      } else {
        const ScalarGain a{s.gain_};
        r = nb_rule ? csr_kernel<UpdateRule::neighbor>(g, cur + o, held, out + o, a)
                    : csr_kernel<UpdateRule::full>(g, cur + o, held, out + o, a);
      }
    } else if (agent_gains) {
      const UniformDelivery held{del + o};
      const AgentGain a{s.gains_.data()};
      r = nb_rule ? csr_kernel<UpdateRule::neighbor>(g, cur + o, held, out + o, a)
                  : csr_kernel<UpdateRule::full>(g, cur + o, held, out + o, a);
    } else {
      r = model.def().rule == UpdateRule::neighbor
              ? advance<UpdateRule::neighbor>(g, cur + o, del + o, out + o, s.gain_)
              : advance<UpdateRule::full>(g, cur + o, del + o, out + o, s.gain_);
    }
    const double spread = r.hi - r.lo;
    finite = finite && r.bad == 0.0 && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  if (s.spare_) {
    const auto slot = static_cast<std::size_t>((s.step_ + 1) % (static_cast<std::int64_t>(s.delay_) + 1));
    std::swap(s.ring_[slot], s.spare_);
  }
  ++s.step_;
  s.finite_ = finite;
  s.disagreement_ = finite ? worst : std::numeric_limits<double>::quiet_NaN();
  s.gain_ = model.def().gain.at(s.disagreement_, model.initial_disagreement());
  if (finite) s.prepare(model);
}

}  // namespace vipro::core

namespace vipro::core {

void overwrite_current(const Consensus& model, ConsensusState& s, std::span<const double> values) {
  const std::int32_t n = s.agents_;
  double* row = s.row(s.step_);
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < s.dimensions_; ++c) {
    const double* v = values.data() + static_cast<std::ptrdiff_t>(c) * n;
    double* dst = row + c * s.stride_;
    for (std::int32_t i = 0; i < n; ++i) dst[i] = v[i];
    const double spread = disagreement(values.subspan(static_cast<std::size_t>(c) * static_cast<std::size_t>(n),
                                                      static_cast<std::size_t>(n)),
                                       n, 1);
    finite = finite && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  s.finite_ = finite;
  s.disagreement_ = finite ? worst : std::numeric_limits<double>::quiet_NaN();
  s.gain_ = model.def().gain.at(s.disagreement_, model.initial_disagreement());
  if (model.def().network.active()) {  // values delivered at once (delay 0) are the measured ones
    const auto links = s.held_sent_.size();
    const std::int32_t* from = model.graph().neighbours().data();
    for (std::size_t e = 0; e < links; ++e)
      if (s.held_sent_[e] == s.step_)
        for (std::int32_t c = 0; c < s.dimensions_; ++c) {
          s.held_[static_cast<std::size_t>(c) * links + e] = row[c * s.stride_ + from[e]];
          s.held_own_[static_cast<std::size_t>(c) * links + e] = row[c * s.stride_ + s.receiver_[e]];
        }
  }
  if (model.def().gain.per_agent() && finite) s.compute_gains(model);  // from the measured state
}

}  // namespace vipro::core

namespace vipro::core {

double counter_uniform(std::uint64_t seed, std::uint64_t link, std::uint64_t step, std::uint64_t stream) {
  return detail::jitter_uniform(counter_bits(seed, link, step, stream));  // 53 bits in [0, 1)
}

std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t link, std::uint64_t step, std::uint64_t stream) {
  return detail::mix_bits(detail::step_key(seed, step, stream), link);
}

void ConsensusState::prepare(const Consensus& model) {
  if (model.def().network.active()) exchange(model);
  if (model.def().gain.per_agent()) compute_gains(model);
}

void ConsensusState::compute_gains(const Consensus& model) {
  // what each agent sees: its own state and the neighbour values it holds, and their age
  const Graph& g = model.graph();
  const GainDef& gd = model.def().gain;
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const bool networked = model.def().network.active();
  const auto links = static_cast<std::size_t>(g.edge_count());
  const double* cur = row(step_);
  const double* del = row(step_ - delay_);
  seen_spread_.resize(static_cast<std::size_t>(agents_));
  double sum = 0.0;
  for (std::int32_t i = 0; i < agents_; ++i) {
    double spread = 0.0, age = 0.0;
    for (std::int32_t c = 0; c < dimensions_; ++c) {
      double lo = cur[c * stride_ + i], hi = lo;
      for (std::int64_t e = off[i]; e < off[i + 1]; ++e) {
        if (link_up_ && !link_up_[e]) continue;
        const double v = networked ? held_[static_cast<std::size_t>(c) * links + static_cast<std::size_t>(e)]
                                   : del[c * stride_ + nb[e]];
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
      }
      spread = std::max(spread, hi - lo);
    }
    std::int64_t deg = 0;
    for (std::int64_t e = off[i]; e < off[i + 1]; ++e) deg += (link_up_ && !link_up_[e]) ? 0 : 1;
    if (deg > 0) {
      if (networked) {
        for (std::int64_t e = off[i]; e < off[i + 1]; ++e)
          if (!link_up_ || link_up_[e]) age += static_cast<double>(step_ - held_sent_[static_cast<std::size_t>(e)]);
        age /= static_cast<double>(deg);
      } else {
        age = static_cast<double>(std::min<std::int64_t>(step_, delay_));  // x(k - d), or x(0) while k < d
      }
    }
    seen_spread_[static_cast<std::size_t>(i)] = spread;
    double a;
    if (gd.mode == GainMode::local) {
      const double s0 = initial_spread_.empty() ? 0.0 : initial_spread_[static_cast<std::size_t>(i)];
      const double e_i = s0 > 0.0 ? std::min(1.0, spread / s0) : (spread > 0.0 ? 1.0 : 0.0);
      a = gd.min + (gd.max - gd.min) * e_i;
    } else {
      a = gd.min + (gd.max - gd.min) / (1.0 + age / gd.age_scale);
    }
    gains_[static_cast<std::size_t>(i)] = a;
    sum += a;
  }
  gain_ = sum / agents_;  // reported as a(k): the mean over agents
}

// the common case: what detail::window_exchange needs of the model and the state
void ConsensusState::exchange_windowed(const Consensus& model) {
  const NetworkDef& net = model.def().network;
  const Graph& g = model.graph();
  detail::WindowStep p;
  p.seed = net.seed;
  p.k = step_;
  p.base = model.delay();
  p.link_delay = net.link_delay.empty() ? nullptr : net.link_delay.data();
  p.lossy = net.loss_model != LossModel::none;
  p.loss_threshold = detail::loss_threshold(net.loss);
  p.link_threshold = loss_threshold_.empty() ? nullptr : loss_threshold_.data();
  p.jitter_span = net.jitter == Jitter::none ? 1 : net.jitter_max + 1;
  p.geometric_tail = net.jitter == Jitter::geometric ? geometric_tail_.data() : nullptr;
  p.gilbert = net.loss_model == LossModel::gilbert_elliott;
  p.good_to_bad = net.ge_good_to_bad;
  p.bad_to_good = net.ge_bad_to_good;
  p.threshold_good = detail::loss_threshold(net.ge_loss_good);
  p.threshold_bad = detail::loss_threshold(net.ge_loss_bad);
  p.fifo = net.delivery == Delivery::fifo;
  p.history = ring_[0];  // no spare row under a network: the rows never move
  p.row_size = dimensions_ * stride_;
  p.window = static_cast<std::int64_t>(delay_) + 1;
  p.dimensions = dimensions_;
  p.stride = stride_;
  p.links = static_cast<std::size_t>(g.edge_count());
  p.from = g.neighbours().data();
  p.to = receiver_.data();
  const bool own = model.def().rule == UpdateRule::full;
  const detail::WindowLinks l{queue_.data(),   held_sent_.data(), held_.data(),      own ? held_own_.data() : nullptr,
                              age_sum_.data(), age_max_.data(),   link_lost_.data(), chain_.empty() ? nullptr : chain_.data()};
  lost_ += detail::window_exchange(detail::window_best_isa(), p, l);
  sent_ += static_cast<std::int64_t>(p.links);
  ++exchanges_;
}

void ConsensusState::exchange(const Consensus& model) {
  if (windowed_) return exchange_windowed(model);
  const NetworkDef& net = model.def().network;
  const Graph& g = model.graph();
  const std::int32_t* from = g.neighbours().data();
  const auto e_count = static_cast<std::size_t>(g.edge_count());
  const std::int64_t k = step_;
  const auto window = static_cast<std::int64_t>(delay_) + 1;
  const std::int64_t k_slot = k % window;
  const double* now = row(k);
  if (net.trace) events_.clear();
  using detail::stream_message, detail::stream_state;
  // row of step `sent` (sent >= k - H): ring slot by subtraction, no division
  auto row_of = [&](std::int64_t sent) -> const double* {
    if (sent < 0) return initial_;
    std::int64_t slot = k_slot - (k - sent);
    if (slot < 0) slot += window;
    return ring_[static_cast<std::size_t>(slot)];
  };
  const bool uniform_jitter = net.jitter == Jitter::uniform, geometric = net.jitter == Jitter::geometric;
  const double jitter_span = static_cast<double>(net.jitter_max + 1);
  std::int32_t* cal = calendar_.data();
  std::int64_t lost_here = 0, down_here = 0;

  // link e now holds the message sent at `sent`
  auto hold = [&](std::size_t e, std::int64_t sent) {
    held_sent_[e] = sent;
    const double* r = row_of(sent);
    for (std::int32_t c = 0; c < dimensions_; ++c) {
      held_[c * e_count + e] = r[c * stride_ + from[e]];
      held_own_[c * e_count + e] = r[c * stride_ + receiver_[e]];
    }
  };
  // the phase of the schedule in force at step k
  link_up_ = nullptr;
  for (const NetworkDef::Phase& p : net.schedule)
    if (p.step <= k) link_up_ = p.links.data();
  // each link on its own: the message of step k goes out, then whatever arrives at k comes in
  for (std::size_t e = 0; e < e_count; ++e) {
    if (link_up_ && !link_up_[e]) {  // a broken link carries nothing; what was in flight still lands
      std::int32_t& here = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(k_slot)];
      if (here >= 0 && here >= held_sent_[e]) hold(e, here);
      here = -1;
      ++link_down_[e];
      ++down_here;
      continue;
    }
    // one draw decides loss and jitter (counter.hpp)
    const std::uint64_t bits = counter_bits(net.seed, e, static_cast<std::uint64_t>(k), stream_message);
    const double u_jitter = detail::jitter_uniform(bits);
    const double u_loss = detail::loss_uniform(bits);
    bool lost = false;
    if (net.loss_model == LossModel::bernoulli) {
      const double p = net.link_loss.empty() ? net.loss : net.link_loss[e];
      lost = u_loss < p;
    } else if (net.loss_model == LossModel::gilbert_elliott) {
      const double flip = counter_uniform(net.seed, e, static_cast<std::uint64_t>(k), stream_state);
      bad_[e] = bad_[e] ? (flip < net.ge_bad_to_good ? 0 : 1) : (flip < net.ge_good_to_bad ? 1 : 0);
      lost = u_loss < (bad_[e] ? net.ge_loss_bad : net.ge_loss_good);
    }
    if (lost) {
      ++link_lost_[e];
      ++lost_here;
      if (net.trace) events_.push_back({k, -1, from[e], receiver_[e], now[from[e]], false});
    } else {
      std::int64_t d = net.link_delay.empty() ? model.delay() : net.link_delay[e];
      if (uniform_jitter) {
        d += static_cast<std::int64_t>(u_jitter * jitter_span);
      } else if (geometric) {  // P(extra = m) ∝ (1-p) p^m, truncated at jitter_max
        double tail = net.jitter_p;
        std::int64_t extra = 0;
        while (extra < net.jitter_max && u_jitter < tail) ++extra, tail *= net.jitter_p;
        d += extra;
      }
      std::int64_t arrival = k + d;
      if (net.delivery == Delivery::fifo) arrival = std::max(arrival, last_arrival_[e]);
      last_arrival_[e] = arrival;
      std::int64_t slot_index = k_slot + (arrival - k);
      if (slot_index >= window) slot_index -= window;
      std::int32_t& slot = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(slot_index)];
      if (slot >= 0 && net.trace)  // two messages land on one step: the older one is superseded
        events_.push_back({slot, arrival, from[e], receiver_[e], row_of(slot)[from[e]], false});
      slot = static_cast<std::int32_t>(k);  // sends come in step order: this one is the freshest
    }
    // deliveries of step k
    std::int32_t& here = cal[e * static_cast<std::size_t>(window) + static_cast<std::size_t>(k_slot)];
    if (here >= 0) {
      const std::int64_t sent = here;
      here = -1;
      const bool fresher = sent >= held_sent_[e];
      if (fresher) hold(e, sent);
      if (net.trace) events_.push_back({sent, k, from[e], receiver_[e], row_of(sent)[from[e]], fresher});
    }
    const std::int64_t age = k - held_sent_[e];
    age_sum_[e] += age;
    age_max_[e] = std::max(age_max_[e], age);
  }
  ++exchanges_;
  sent_ += static_cast<std::int64_t>(e_count) - down_here;
  lost_ += lost_here;
}

}  // namespace vipro::core
