#include "vipro/core/consensus.hpp"

#include <cmath>
#include <limits>
#include <string>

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

template <UpdateRule R>
inline double update_ring(const double* cur, const double* del, std::int64_t i, std::int64_t l,
                          std::int64_t r, double a) {
  // Σ over the two neighbours in CSR order (i-1, then i+1), as the generic kernel sums them
  if constexpr (R == UpdateRule::neighbor)
    return cur[i] + a * ((del[l] - cur[i]) + (del[r] - cur[i]));
  else
    return cur[i] + a * ((del[l] - del[i]) + (del[r] - del[i]));
}

// Ring fast path: neighbours i-1 and i+1 with unit weights; bit-identical to the generic kernel.
template <UpdateRule R>
Range ring_kernel(const double* cur, const double* del, double* out, std::int64_t n, double a) {
  LaneRange lr;
  out[0] = update_ring<R>(cur, del, 0, n - 1, 1, a);
  lr.add(0, out[0]);
  std::int64_t i = 1;
  for (; i + lanes <= n - 1; i += lanes)
    for (int j = 0; j < lanes; ++j) {
      const double v = update_ring<R>(cur, del, i + j, i + j - 1, i + j + 1, a);
      out[i + j] = v;
      lr.add(j, v);
    }
  for (; i < n - 1; ++i) {
    out[i] = update_ring<R>(cur, del, i, i - 1, i + 1, a);
    lr.add(0, out[i]);
  }
  out[n - 1] = update_ring<R>(cur, del, n - 1, n - 2, 0, a);
  lr.add(0, out[n - 1]);
  return lr.fold();
}

// Any graph: CSR rows, weights a_ij.
template <UpdateRule R, class Delivery>
Range csr_kernel(const Graph& g, const double* cur, const Delivery& held, double* out, double a) {
  const std::int64_t* off = g.offsets().data();
  const std::int32_t* nb = g.neighbours().data();
  const double* w = g.weights().data();
  const std::int32_t n = g.agents();
  LaneRange lr;
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int64_t b = off[i], e = off[i + 1];
    const double self = R == UpdateRule::neighbor ? cur[i] : held.own(i);
    double v = cur[i];
    if (b < e) {
      double acc = w[b] * (held.neighbour(b, nb[b]) - self);
      for (std::int64_t k = b + 1; k < e; ++k) acc += w[k] * (held.neighbour(k, nb[k]) - self);
      v = cur[i] + a * acc;
    }
    out[i] = v;
    lr.add(i % lanes, v);
  }
  return lr.fold();
}

template <UpdateRule R>
Range advance(const Graph& g, const double* cur, const double* del, double* out, double a) {
  if (g.topology() == Topology::ring && g.unit_weights())
    return ring_kernel<R>(cur, del, out, g.agents(), a);
  return csr_kernel<R>(g, cur, UniformDelivery{del}, out, a);
}

}  // namespace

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
  initial_disagreement_ = disagreement(initial_by_coordinate_, n, def_.dimensions);
  if (!std::isfinite(initial_disagreement_))
    throw std::invalid_argument("the initial spread overflows a double");
}

std::span<const double> Consensus::initial(std::int32_t c) const {
  const auto n = static_cast<std::size_t>(agents());
  return std::span<const double>(initial_by_coordinate_).subspan(static_cast<std::size_t>(c) * n, n);
}

std::int64_t Consensus::history_bytes() const {
  return (static_cast<std::int64_t>(delay()) + 2) * agents() * dimensions() *
         static_cast<std::int64_t>(sizeof(double));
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
  const auto row_size = static_cast<std::size_t>(agents_) * static_cast<std::size_t>(dimensions_);
  initial_.resize(row_size);
  for (std::int32_t c = 0; c < dimensions_; ++c) {
    auto x0 = model.initial(c);
    std::copy(x0.begin(), x0.end(), initial_.begin() + static_cast<std::ptrdiff_t>(c) * agents_);
  }
  history_.resize(row_size * (static_cast<std::size_t>(delay_) + 2));
  std::copy(initial_.begin(), initial_.end(), history_.begin());
  gain_ = model.def().gain.at(disagreement_, model.initial_disagreement());
}

const double* ConsensusState::row(std::int64_t k) const {
  if (k < 0) return initial_.data();
  const auto slot = static_cast<std::size_t>(k % (static_cast<std::int64_t>(delay_) + 2));
  return history_.data() + slot * static_cast<std::size_t>(agents_) * static_cast<std::size_t>(dimensions_);
}

double* ConsensusState::row(std::int64_t k) {
  return const_cast<double*>(static_cast<const ConsensusState&>(*this).row(k));
}

std::span<const double> ConsensusState::x(std::int32_t c) const {
  return {row(step_) + static_cast<std::ptrdiff_t>(c) * agents_, static_cast<std::size_t>(agents_)};
}

std::span<const double> ConsensusState::delayed(std::int32_t c) const {
  return {row(step_ - delay_) + static_cast<std::ptrdiff_t>(c) * agents_,
          static_cast<std::size_t>(agents_)};
}

void step(const Consensus& model, ConsensusState& s) {
  if (!s.finite_) return;
  const Graph& g = model.graph();
  const double* cur = s.row(s.step_);
  const double* del = s.row(s.step_ - s.delay_);
  double* out = s.row(s.step_ + 1);
  const std::ptrdiff_t n = s.agents_;
  double worst = 0.0;
  bool finite = true;
  for (std::int32_t c = 0; c < s.dimensions_; ++c) {
    const std::ptrdiff_t o = c * n;
    const Range r = model.def().rule == UpdateRule::neighbor
                        ? advance<UpdateRule::neighbor>(g, cur + o, del + o, out + o, s.gain_)
                        : advance<UpdateRule::full>(g, cur + o, del + o, out + o, s.gain_);
    const double spread = r.hi - r.lo;
    finite = finite && r.bad == 0.0 && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  ++s.step_;
  s.finite_ = finite;
  s.disagreement_ = finite ? worst : std::numeric_limits<double>::quiet_NaN();
  s.gain_ = model.def().gain.at(s.disagreement_, model.initial_disagreement());
}

}  // namespace vipro::core
