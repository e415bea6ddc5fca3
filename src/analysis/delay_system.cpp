#include "delay_system.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace vipro::analysis::detail {

DelaySystem DelaySystem::of(const core::Graph& g, core::UpdateRule rule, double a, std::int32_t d,
                            std::span<const std::int32_t> link_delay) {
  const std::int32_t n = g.agents();
  std::map<std::int32_t, Eigen::MatrixXd> by_delay;
  auto block = [&](std::int32_t s) -> Eigen::MatrixXd& {
    auto it = by_delay.find(s);
    if (it == by_delay.end()) it = by_delay.emplace(s, Eigen::MatrixXd::Zero(n, n)).first;
    return it->second;
  };
  block(0).diagonal().setOnes();
  for (std::int32_t i = 0; i < n; ++i) {
    const auto nb = g.neighbours(i);
    const auto w = g.weights(i);
    const std::int64_t first = g.offsets()[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const std::int32_t s = link_delay.empty() ? d : link_delay[static_cast<std::size_t>(first) + k];
      // neighbor: a w (x_j(k−s) − x_i(k));  full: a w (x_j(k−s) − x_i(k−s))
      block(s)(i, nb[k]) += a * w[k];
      block(rule == core::UpdateRule::neighbor ? 0 : s)(i, i) -= a * w[k];
    }
  }
  DelaySystem sys;
  sys.agents = n;
  for (auto& [s, b] : by_delay) {
    sys.depth = std::max(sys.depth, s);
    sys.blocks.emplace_back(s, std::move(b));
  }
  return sys;
}

Eigen::MatrixXd DelaySystem::lifted() const {
  const auto n = static_cast<Eigen::Index>(agents);
  const auto size = static_cast<Eigen::Index>(lifted_size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(size, size);
  for (const auto& [s, b] : blocks) m.block(0, n * s, n, n) = b;
  for (Eigen::Index s = 1; s <= depth; ++s) m.block(n * s, n * (s - 1), n, n).setIdentity();
  return m;
}

Eigen::MatrixXcd DelaySystem::polynomial(cd z) const {
  const auto n = static_cast<Eigen::Index>(agents);
  Eigen::MatrixXcd p = Eigen::MatrixXcd::Identity(n, n) * std::pow(z, depth + 1);
  for (const auto& [s, b] : blocks) p -= std::pow(z, depth - s) * b.cast<cd>();
  return p;
}

namespace {

// bases of the right and left null spaces of p: the singular vectors of its smallest singular
// values. A root of multiplicity m has at most min(m, N) independent eigenvectors (fewer when it is
// defective, as the multiple root at 0 of a singular adjacency matrix is): the count is those
// singular values below 1e-8 of the largest, at least one.
void null_spaces(const Eigen::MatrixXcd& p, std::int32_t m, Eigen::MatrixXcd& right, Eigen::MatrixXcd& left) {
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(p, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();  // descending
  const Eigen::Index n = sv.size();
  const Eigen::Index most = std::min<Eigen::Index>(m, n);
  Eigen::Index k = 1;
  while (k < most && sv(n - 1 - k) <= 1e-8 * sv(0)) ++k;
  right = svd.matrixV().rightCols(k);
  left = svd.matrixU().rightCols(k);
}

}  // namespace

Mode mode_of(const DelaySystem& sys, cd z, std::int32_t multiplicity, std::span<const double> x0, std::int32_t dims) {
  Mode mode;
  mode.z = z;
  Eigen::MatrixXcd left;
  null_spaces(sys.polynomial(z), multiplicity, mode.v, left);
  const Eigen::MatrixXcd u = left.adjoint();  // rows: uᴴ P(z) = 0
  const auto n = static_cast<std::size_t>(sys.agents);
  // (WᴴV)_pq = u_p v_q + Σ_t t z^{−(t+1)} u_p B_t v_q;  (WᴴX0)_p = u_p x0 + Σ_t G_t u_p B_t x0,
  // G_t = Σ_{j=1}^{t} z^{−j} (docs/analysis.md, "Predicted settling step")
  Eigen::MatrixXcd wv = u * mode.v;
  std::vector<Eigen::MatrixXcd> ub;
  std::vector<cd> g;
  for (const auto& [t, b] : sys.blocks) {
    if (t == 0) continue;
    ub.push_back(u * b.cast<cd>());
    wv += static_cast<double>(t) * std::pow(z, -(t + 1)) * (ub.back() * mode.v);
    cd sum = 0.0, zj = 1.0;
    for (std::int32_t j = 1; j <= t; ++j) zj /= z, sum += zj;
    g.push_back(sum);
  }
  const Eigen::FullPivLU<Eigen::MatrixXcd> solve(wv);
  for (std::int32_t c = 0; c < dims; ++c) {
    const Eigen::Map<const Eigen::VectorXd> x(x0.data() + static_cast<std::size_t>(c) * n, static_cast<Eigen::Index>(n));
    const Eigen::VectorXcd xc = x.cast<cd>();
    Eigen::VectorXcd wx = u * xc;
    for (std::size_t q = 0; q < ub.size(); ++q) wx += g[q] * (ub[q] * xc);
    mode.coefficient.push_back(solve.solve(wx));
  }
  return mode;
}

}  // namespace vipro::analysis::detail
