#include "vipro/core/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "vipro/core/large_pages.hpp"

namespace vipro::core {

namespace {

// the smallest eigenvalue of the symmetric tridiagonal (alpha, beta) by bisection on Sturm counts
double smallest_eigenvalue(const std::vector<double>& alpha, const std::vector<double>& beta) {
  const std::size_t m = alpha.size();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < m; ++i) {  // Gershgorin
    const double r = (i > 0 ? std::fabs(beta[i - 1]) : 0.0) + (i + 1 < m ? std::fabs(beta[i]) : 0.0);
    lo = std::min(lo, alpha[i] - r), hi = std::max(hi, alpha[i] + r);
  }
  auto below = [&](double x) {  // eigenvalues below x
    std::int32_t count = 0;
    double d = 1.0;
    for (std::size_t i = 0; i < m; ++i) {
      d = alpha[i] - x - (i > 0 ? beta[i - 1] * beta[i - 1] / d : 0.0);
      if (d == 0.0) d = -1e-300;
      if (d < 0.0) ++count;
    }
    return count;
  };
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::fabs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (below(mid) >= 1 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double dot(const double* a, const double* b, std::size_t n) { return std::inner_product(a, a + n, b, 0.0); }

// the last component of the unit eigenvector of the tridiagonal (alpha, beta) for its eigenvalue
// theta, by two steps of inverse iteration (the tridiagonal solve of Thomas' algorithm)
double last_component(const std::vector<double>& alpha, const std::vector<double>& beta, double theta,
                      std::vector<double>& x, std::vector<double>& c) {
  const std::size_t m = alpha.size();
  x.assign(m, 1.0);
  c.resize(m);
  const double shift = theta - 1e-10 * std::max(1.0, std::fabs(theta));  // keeps the solve away from singular
  for (int pass = 0; pass < 2; ++pass) {
    double d = alpha[0] - shift;  // forward sweep
    if (d == 0.0) d = 1e-300;
    c[0] = m > 1 ? beta[0] / d : 0.0;
    x[0] /= d;
    for (std::size_t i = 1; i < m; ++i) {
      d = alpha[i] - shift - beta[i - 1] * c[i - 1];
      if (d == 0.0) d = 1e-300;
      c[i] = i + 1 < m ? beta[i] / d : 0.0;
      x[i] = (x[i] - beta[i - 1] * x[i - 1]) / d;
    }
    for (std::size_t i = m - 1; i-- > 0;) x[i] -= c[i] * x[i + 1];
    const double len = std::sqrt(dot(x.data(), x.data(), m));
    for (double& v : x) v /= len;
  }
  return x[m - 1];
}

}  // namespace

ConnectivityMeter::ConnectivityMeter(const Graph& graph)
    : graph_(&graph), back_(static_cast<std::size_t>(graph.edge_count()), -1) {
  // the reverse of every link, once: the mutual test per step is then a lookup
  for (std::int32_t i = 0; i < graph.agents(); ++i) {
    const auto nb = graph.neighbours(i);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const auto back = graph.neighbours(nb[k]);
      const auto it = std::find(back.begin(), back.end(), i);
      if (it != back.end())
        back_[static_cast<std::size_t>(graph.offsets()[static_cast<std::size_t>(i)]) + k] =
            graph.offsets()[static_cast<std::size_t>(nb[k])] + (it - back.begin());
    }
  }
  parent_.resize(static_cast<std::size_t>(graph.agents()));
}

// the undirected edges i < j whose two directed links both work, in rows whose senders ascend
// (changing rows: no reverse links kept). Row j's links j <- i are met in the order of i, as the
// receivers i are visited, so one cursor per row finds each link's reverse: O(E) a measurement,
// however many links changed since the last one.
void ConnectivityMeter::mutual_edges_sorted(std::span<const std::uint8_t> works) {
  const Graph& g = *graph_;
  const std::int64_t* offsets = g.offsets().data();
  const std::int32_t* senders = g.neighbours().data();
  cursor_.assign(g.offsets().begin(), g.offsets().end() - 1);
  edges_.clear();
  const auto links = static_cast<std::int64_t>(g.neighbours().size());
  // row j's cursor, its end and the link it points at are anywhere in memory (the senders of a row
  // are near in space, not in index): asked for ahead, the cursor and end 16 links ahead, the link
  // 8 ahead (by then its cursor has arrived)
  const auto prefetch = [&](std::int64_t e) {
    if (e + 16 < links) {
      const auto j = static_cast<std::size_t>(senders[e + 16]);
      const void *at = cursor_.data() + j, *end = offsets + j + 1;
      __builtin_prefetch(at);
      __builtin_prefetch(end);
      asm volatile("" : : "r"(at), "r"(end));  // (as in the disk exchange: else gcc 12 drops them)
    }
    if (e + 8 < links) {
      const auto c = static_cast<std::size_t>(cursor_[static_cast<std::size_t>(senders[e + 8])]);
      const void *link = senders + c, *up = works.data() + c;
      __builtin_prefetch(link);
      __builtin_prefetch(up);
      asm volatile("" : : "r"(link), "r"(up));
    }
  };
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::int64_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      prefetch(e);
      const std::int32_t j = senders[static_cast<std::size_t>(e)];
      if (j <= i || !works[static_cast<std::size_t>(e)]) continue;
      std::int64_t& c = cursor_[static_cast<std::size_t>(j)];
      while (c < offsets[j + 1] && senders[static_cast<std::size_t>(c)] < i) ++c;
      if (c < offsets[j + 1] && senders[static_cast<std::size_t>(c)] == i && works[static_cast<std::size_t>(c)]) edges_.push_back({i, j});
    }
}

// the undirected edges i < j whose two directed links both work
void ConnectivityMeter::mutual_edges(std::span<const std::uint8_t> works) {
  edges_.clear();
  for (std::int32_t i = 0; i < graph_->agents(); ++i) {
    const auto nb = graph_->neighbours(i);
    const auto base = static_cast<std::size_t>(graph_->offsets()[static_cast<std::size_t>(i)]);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const std::int64_t back = back_[base + k];
      if (nb[k] > i && works[base + k] && back >= 0 && works[static_cast<std::size_t>(back)]) edges_.push_back({i, nb[k]});
    }
  }
}

std::int32_t ConnectivityMeter::components() {
  std::iota(parent_.begin(), parent_.end(), 0);
  auto find = [&](std::int32_t x) {
    while (parent_[static_cast<std::size_t>(x)] != x)
      x = parent_[static_cast<std::size_t>(x)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(x)])];
    return x;
  };
  std::int32_t count = graph_->agents();
  for (const Pair& e : edges_) {
    const std::int32_t ra = find(e.a), rb = find(e.b);
    if (ra != rb) parent_[static_cast<std::size_t>(ra)] = rb, --count;
  }
  return count;
}

double ConnectivityMeter::lambda2(std::int32_t& steps_taken, bool& converged) {
  const auto n = static_cast<std::size_t>(graph_->agents());
  const auto budget = static_cast<std::size_t>(std::sqrt(lanczos_work / static_cast<double>(n)));
  const std::size_t steps = std::min<std::size_t>(n - 1, std::max<std::size_t>(64, std::min<std::size_t>(lanczos_max_steps, budget)));
  degree_.assign(n, 0.0);
  for (const Pair& e : edges_) degree_[static_cast<std::size_t>(e.a)] += 1.0, degree_[static_cast<std::size_t>(e.b)] += 1.0;
  v_.resize(n), w_.resize(n), basis_.resize(steps * n);
  alpha_.clear(), beta_.clear();
  auto laplacian = [&](const double* v, double* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = degree_[i] * v[i];
    for (const Pair& e : edges_) {
      out[static_cast<std::size_t>(e.a)] -= v[static_cast<std::size_t>(e.b)];
      out[static_cast<std::size_t>(e.b)] -= v[static_cast<std::size_t>(e.a)];
    }
  };
  auto deflate = [&](double* v) {  // orthogonal to the all-ones vector
    const double mean = std::accumulate(v, v + n, 0.0) / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) v[i] -= mean;
  };
  double len = 0.0;
  auto unit = [&] {  // v_ deflated and of length 1
    deflate(v_.data());
    len = std::sqrt(dot(v_.data(), v_.data(), n));
    for (double& x : v_) x /= len;
  };
  for (std::size_t i = 0; i < n; ++i) v_[i] = std::sin(1.0 + 1.618033988749895 * static_cast<double>(i));  // fixed, generic
  unit();
  if (warm_.size() == n) {  // warm: the last graph's Fiedler vector, with some of the generic one
    for (std::size_t i = 0; i < n; ++i) v_[i] = warm_[i] + lanczos_warm_mix * v_[i];
    unit();
  }
  converged = false;
  double theta = 0.0;
  for (std::size_t j = 0; j < steps; ++j) {
    double* q = basis_.data() + j * n;
    std::copy(v_.begin(), v_.end(), q);
    laplacian(q, w_.data());
    alpha_.push_back(dot(w_.data(), q, n));
    for (int pass = 0; pass < 2; ++pass) {  // full reorthogonalisation, twice is enough
      deflate(w_.data());
      for (std::size_t b = 0; b <= j; ++b) {
        const double* qb = basis_.data() + b * n;
        const double c = dot(w_.data(), qb, n);
        for (std::size_t i = 0; i < n; ++i) w_[i] -= c * qb[i];
      }
    }
    len = std::sqrt(dot(w_.data(), w_.data(), n));
    steps_taken = static_cast<std::int32_t>(j + 1);
    if (len <= 1e-12 * std::max(1.0, std::fabs(alpha_.back()))) {  // an invariant subspace: exact
      converged = true;
      theta = smallest_eigenvalue(alpha_, beta_);
      last_component(alpha_, beta_, theta, ritz_, sweep_);
      keep_ritz_vector(n);
      return std::max(0.0, theta);
    }
    // every 8 steps (and at the last): has the smallest Ritz value converged?
    if ((j + 1) % 8 == 0 || j + 1 == steps) {
      theta = smallest_eigenvalue(alpha_, beta_);
      const double residual = len * std::fabs(last_component(alpha_, beta_, theta, ritz_, sweep_));
      if (residual <= lambda2_tolerance * std::fabs(theta) || j + 1 == n - 1) {
        converged = true;
        keep_ritz_vector(n);
        return std::max(0.0, theta);
      }
    }
    if (j + 1 == steps) {
      keep_ritz_vector(n);  // not converged, but still nearer the Fiedler vector than a generic start
      break;
    }
    beta_.push_back(len);
    for (std::size_t i = 0; i < n; ++i) v_[i] = w_[i] / len;
  }
  return std::max(0.0, theta);
}

void ConnectivityMeter::keep_ritz_vector(std::size_t n) {
  warm_.assign(n, 0.0);
  for (std::size_t b = 0; b < ritz_.size(); ++b) {
    const double s = ritz_[b];
    const double* q = basis_.data() + b * n;
    for (std::size_t i = 0; i < n; ++i) warm_[i] += s * q[i];
  }
}

Connectivity ConnectivityMeter::measure(std::span<const std::uint8_t> works, bool with_lambda2) {
  // the same links as last time: the same answer (a pure function of the rows and `works`)
  if (last_valid_ && (last_has_lambda2_ || !with_lambda2) && works.size() == last_works_.size() &&
      std::equal(works.begin(), works.end(), last_works_.begin())) {
    Connectivity c = last_;
    if (!with_lambda2) c.lambda2 = std::numeric_limits<double>::quiet_NaN(), c.lanczos_steps = 0, c.lambda2_unresolved = false;
    return c;
  }
  Connectivity c;
  for (std::uint8_t w : works) c.links += w != 0;
  // the mutual edges are at most half the links: room for that once, on huge pages, so that the
  // list never grows by doubling into fresh 4 KiB pages as a swarm's links grow
  if (edges_.capacity() < works.size() / 2) {
    edges_ = {};
    reserve_on_huge_pages(edges_, works.size() / 2 + works.size() / 8);
  }
  if (changing_rows_) mutual_edges_sorted(works);
  else mutual_edges(works);
  c.components = components();
  if (!with_lambda2)
    c.lambda2 = std::numeric_limits<double>::quiet_NaN();
  else if (c.components > 1 || graph_->agents() < 2)
    c.lambda2 = 0.0;
  else {
    bool converged = false;
    const double l2 = lambda2(c.lanczos_steps, converged);
    c.lambda2 = converged ? l2 : std::numeric_limits<double>::quiet_NaN();
    c.lambda2_unresolved = !converged;
  }
  if (last_works_.capacity() < works.size()) {
    last_works_ = {};
    reserve_on_huge_pages(last_works_, works.size() + works.size() / 4);
  }
  last_works_.assign(works.begin(), works.end());
  last_ = c;
  last_valid_ = true;
  last_has_lambda2_ = with_lambda2;
  return c;
}

Connectivity ConnectivityMeter::measure(const Graph& rows, std::int64_t version, std::span<const std::uint8_t> works,
                                        bool with_lambda2) {
  if (graph_ != &rows || version != rows_version_) {
    graph_ = &rows;
    rows_version_ = version;
    changing_rows_ = true;
    last_valid_ = false;
  }
  return measure(works, with_lambda2);
}

Connectivity connectivity(const Graph& graph, std::span<const std::uint8_t> works, bool with_lambda2) {
  return ConnectivityMeter(graph).measure(works, with_lambda2);
}

}  // namespace vipro::core
