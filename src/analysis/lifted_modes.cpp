#include "lifted_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vipro/core/stop.hpp"

namespace vipro::analysis::detail {

namespace {

// roots this close (relative) are one eigenvalue of multiplicity > 1: a semisimple double
// eigenvalue is perturbed by round-off (~1e-15), the next distinct one lies much farther
constexpr double same_root = 1e-7;

}  // namespace

std::vector<Root> group_roots(std::vector<cd> all) {
  std::sort(all.begin(), all.end(), [](cd x, cd y) {
    if (std::abs(x) != std::abs(y)) return std::abs(x) > std::abs(y);
    return x.imag() > y.imag();
  });
  std::vector<Root> out;
  std::vector<bool> used(all.size(), false);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (used[i]) continue;
    const cd z = all[i];
    const double tol = same_root * std::max(1.0, std::abs(z));
    if (z.imag() < -tol) continue;  // the conjugate of one kept (or to be kept) with Im > 0
    Root r;
    r.z = std::abs(z.imag()) <= tol ? cd(z.real(), 0.0) : z;
    r.pair = std::abs(z.imag()) > tol;
    r.multiplicity = 0;
    for (std::size_t j = i; j < all.size(); ++j)
      if (!used[j] && std::abs(all[j] - z) <= tol) used[j] = true, ++r.multiplicity;
    out.push_back(r);
  }
  return out;
}

std::vector<Root> lifted_roots(const DelaySystem& sys) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(sys.lifted(), false);
  std::vector<cd> all(eig.eigenvalues().data(), eig.eigenvalues().data() + eig.eigenvalues().size());
  return group_roots(std::move(all));
}

bool consensus_only(const Eigen::MatrixXcd& v) {
  const Eigen::RowVectorXcd mean = v.colwise().mean();
  const Eigen::MatrixXcd spread = v.rowwise() - mean;
  return spread.norm() <= 1e-6 * v.norm();
}

std::optional<Root> slowest_disagreement(const DelaySystem& sys, const std::vector<Root>& roots) {
  const std::vector<double> zeros(static_cast<std::size_t>(sys.agents), 0.0);
  for (const Root& root : roots) {
    stop::throw_if_requested();  // a mode is an SVD of an N x N matrix: seconds each for thousands of agents
    if (!consensus_only(mode_of(sys, root.z, root.multiplicity, zeros, 1).v)) return root;
  }
  return std::nullopt;
}

}  // namespace vipro::analysis::detail
