#include "vipro/core/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace vipro::core {

namespace {

struct Pair {
  std::int32_t a, b;
};

// the undirected edges i < j whose two directed links both work
std::vector<Pair> mutual_edges(const Graph& g, std::span<const std::uint8_t> works) {
  std::vector<Pair> out;
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    const auto nb = g.neighbours(i);
    const std::int64_t base = g.offsets()[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const std::int32_t j = nb[k];
      if (j <= i || !works[static_cast<std::size_t>(base) + k]) continue;
      // the link j hears i on: in j's row
      const auto back = g.neighbours(j);
      const auto it = std::find(back.begin(), back.end(), i);
      if (it == back.end()) continue;
      const auto e = static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(j)] + (it - back.begin()));
      if (works[e]) out.push_back({i, j});
    }
  }
  return out;
}

std::int32_t count_components(std::int32_t n, const std::vector<Pair>& edges) {
  std::vector<std::int32_t> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  std::int32_t components = n;
  for (const Pair& e : edges) {
    const std::int32_t ra = find(e.a), rb = find(e.b);
    if (ra != rb) parent[static_cast<std::size_t>(ra)] = rb, --components;
  }
  return components;
}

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

double lambda2_of(std::int32_t n, const std::vector<Pair>& edges) {
  const auto size = static_cast<std::size_t>(n);
  std::vector<double> degree(size, 0.0);
  for (const Pair& e : edges) degree[static_cast<std::size_t>(e.a)] += 1.0, degree[static_cast<std::size_t>(e.b)] += 1.0;
  auto laplacian = [&](const std::vector<double>& v, std::vector<double>& out) {
    for (std::size_t i = 0; i < size; ++i) out[i] = degree[i] * v[i];
    for (const Pair& e : edges) {
      out[static_cast<std::size_t>(e.a)] -= v[static_cast<std::size_t>(e.b)];
      out[static_cast<std::size_t>(e.b)] -= v[static_cast<std::size_t>(e.a)];
    }
  };
  auto deflate = [&](std::vector<double>& v) {  // orthogonal to the all-ones vector
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(size);
    for (double& x : v) x -= mean;
  };
  auto norm = [](const std::vector<double>& v) { return std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0)); };
  const std::size_t steps = std::min<std::size_t>(size - 1, lanczos_steps);
  std::vector<std::vector<double>> q;
  std::vector<double> v(size), w(size), alpha, beta;
  for (std::size_t i = 0; i < size; ++i) v[i] = std::sin(1.0 + 1.618033988749895 * static_cast<double>(i));  // fixed, generic
  deflate(v);
  double len = norm(v);
  for (double& x : v) x /= len;
  for (std::size_t j = 0; j < steps; ++j) {
    q.push_back(v);
    laplacian(v, w);
    alpha.push_back(std::inner_product(w.begin(), w.end(), v.begin(), 0.0));
    for (int pass = 0; pass < 2; ++pass) {  // full reorthogonalisation, twice is enough
      deflate(w);
      for (const std::vector<double>& b : q) {
        const double c = std::inner_product(w.begin(), w.end(), b.begin(), 0.0);
        for (std::size_t i = 0; i < size; ++i) w[i] -= c * b[i];
      }
    }
    len = norm(w);
    if (j + 1 == steps || len <= 1e-12 * std::max(1.0, std::fabs(alpha.back()))) break;  // an invariant subspace
    beta.push_back(len);
    for (std::size_t i = 0; i < size; ++i) v[i] = w[i] / len;
  }
  beta.resize(alpha.size() > 0 ? alpha.size() - 1 : 0);
  return std::max(0.0, smallest_eigenvalue(alpha, beta));
}

}  // namespace

Connectivity connectivity(const Graph& graph, std::span<const std::uint8_t> works, bool with_lambda2) {
  Connectivity c;
  for (std::uint8_t w : works) c.links += w != 0;
  const std::vector<Pair> edges = mutual_edges(graph, works);
  c.components = count_components(graph.agents(), edges);
  if (!with_lambda2)
    c.lambda2 = std::numeric_limits<double>::quiet_NaN();
  else
    c.lambda2 = c.components > 1 || graph.agents() < 2 ? 0.0 : lambda2_of(graph.agents(), edges);
  return c;
}

}  // namespace vipro::core
