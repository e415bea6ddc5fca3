#include "arnoldi.hpp"

// GCC 12 sees a use after free inside Eigen's aligned realloc as Spectra instantiates it (a false
// positive of -Wuse-after-free on Eigen/src/Core/util/Memory.h; Eigen is a system header otherwise).
// clang has no such warning and rejects the pragma under -Werror, so only GCC 12 and later see it.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#pragma GCC diagnostic ignored "-Wuse-after-free"
#endif
#include <Eigen/Sparse>
#include <Spectra/GenEigsSolver.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "lifted_modes.hpp"
#include "period.hpp"

namespace vipro::analysis::detail {

namespace {

// eigenvalues asked for: z = 1 (consensus) and its neighbours in modulus, and enough beyond that
// the slowest disagreement mode is among them; the Krylov space is several times larger, as the
// delay spreads the top roots into a ring of nearly equal moduli
constexpr Eigen::Index wanted = 12;
constexpr Eigen::Index krylov = 80;
constexpr Eigen::Index restarts = 3000;
constexpr double tolerance = 1e-12;

// y = M x for the lifted matrix: y_0 = Σ_s B_s x_s, y_s = x_{s−1}
class LiftedOperator {
 public:
  using Scalar = double;
  LiftedOperator(const LinearModel& m, double a) : n_(m.graph->agents()) {
    std::map<std::int32_t, std::vector<Eigen::Triplet<double>>> by_delay;
    by_delay[0];
    const core::Graph& g = *m.graph;
    for (std::int32_t i = 0; i < n_; ++i) {
      by_delay[0].emplace_back(i, i, 1.0);
      const auto nb = g.neighbours(i);
      const auto w = g.weights(i);
      const std::int64_t first = g.offsets()[static_cast<std::size_t>(i)];
      for (std::size_t k = 0; k < nb.size(); ++k) {
        const std::int32_t s = m.link_delay.empty() ? m.delay : m.link_delay[static_cast<std::size_t>(first) + k];
        // as DelaySystem::of: neighbor a w (x_j(k−s) − x_i(k)), full a w (x_j(k−s) − x_i(k−s))
        by_delay[s].emplace_back(i, nb[k], a * w[k]);
        by_delay[m.rule == core::UpdateRule::neighbor ? 0 : s].emplace_back(i, i, -a * w[k]);
      }
    }
    for (auto& [s, t] : by_delay) {
      Eigen::SparseMatrix<double, Eigen::RowMajor> b(n_, n_);
      b.setFromTriplets(t.begin(), t.end());
      depth_ = std::max(depth_, s);
      blocks_.emplace_back(s, std::move(b));
    }
  }
  Eigen::Index rows() const { return static_cast<Eigen::Index>(n_) * (depth_ + 1); }
  Eigen::Index cols() const { return rows(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    const Eigen::Index n = n_;
    y.head(n).setZero();
    for (const auto& [s, b] : blocks_) y.head(n) += b * x.segment(n * s, n);
    if (depth_ > 0) y.tail(n * depth_) = x.head(n * depth_);
  }

 private:
  std::int32_t n_ = 0, depth_ = 0;
  std::vector<std::pair<std::int32_t, Eigen::SparseMatrix<double, Eigen::RowMajor>>> blocks_;
};

}  // namespace

Radius radius_arnoldi(const LinearModel& m, double a) {
  LiftedOperator op(m, a);
  const Eigen::Index nev = std::min<Eigen::Index>(wanted, op.rows() - 2);
  const Eigen::Index ncv = std::min<Eigen::Index>(op.rows(), std::max<Eigen::Index>(krylov, 2 * nev + 1));
  Spectra::GenEigsSolver<LiftedOperator> eigs(op, nev, ncv);
  eigs.init();  // Spectra's own fixed-seed start: the same vector on every run
  eigs.compute(Spectra::SortRule::LargestMagn, restarts, tolerance);
  Radius r;
  r.method = "lifted (Arnoldi)";
  r.accuracy = tolerance;
  if (eigs.info() != Spectra::CompInfo::Successful) {
    r.rho = std::numeric_limits<double>::quiet_NaN();
    r.accuracy = std::numeric_limits<double>::infinity();
    r.method = "lifted (Arnoldi): not resolved";
    return r;
  }
  const Eigen::VectorXcd z = eigs.eigenvalues();  // largest modulus first
  const Eigen::MatrixXcd v = eigs.eigenvectors();
  const Eigen::Index n = m.graph->agents();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (consensus_only(v.col(i).head(n))) continue;  // moves every agent alike: not in δ
    r.rho = std::abs(z(i)), r.root = z(i);
    r.period = period_of(r.root);
    return r;
  }
  r.rho = std::numeric_limits<double>::quiet_NaN();
  r.accuracy = std::numeric_limits<double>::infinity();
  r.method = "lifted (Arnoldi): not resolved";
  return r;
}

}  // namespace vipro::analysis::detail
