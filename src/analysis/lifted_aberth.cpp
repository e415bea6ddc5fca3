#include "lifted_aberth.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "aberth.hpp"

namespace vipro::analysis::detail {

namespace {

// an eigenvalue of B_d this small against the largest is an exact zero: a Jordan block of size m
// at 0 is spread by round-off to ~1e-16^(1/m), 1e-8 for m = 2, 6e-6 for m = 3
constexpr double zero_eigenvalue = 1e-4;

bool uniform(const DelaySystem& sys) { return sys.blocks.size() == 2 && sys.depth >= 1; }

Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& b) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(b, false);
  return eig.eigenvalues();
}

// how many of `beta` are exact zeros
std::int32_t zero_count(const Eigen::VectorXcd& beta) {
  const double largest = beta.cwiseAbs().maxCoeff();
  std::int32_t k = 0;
  for (Eigen::Index i = 0; i < beta.size(); ++i) k += std::abs(beta(i)) <= zero_eigenvalue * largest ? 1 : 0;
  return k;
}

// the d + 1 roots of z^d (z − b) − β, refined from a circle (a start only: not checked)
std::vector<cd> scalar_roots(cd b, cd beta, std::int32_t d, double turn) {
  const double radius = std::max({std::pow(std::abs(beta), 1.0 / (d + 1)), std::abs(b), 1e-3});
  std::vector<cd> z;
  for (std::int32_t k = 0; k <= d; ++k) z.push_back(std::polar(radius, 2.0 * std::numbers::pi * (k + 0.25) / (d + 1) + turn));
  auto ratio = [&](cd x) {
    if (std::abs(x) > 1.0) {  // divided through by z^d
      const cd inv = 1.0 / x;
      return (static_cast<double>(d + 1) - static_cast<double>(d) * b * inv) / (x - b - beta * std::pow(inv, d));
    }
    const cd xd1 = std::pow(x, d - 1);
    return (static_cast<double>(d + 1) * xd1 * x - static_cast<double>(d) * b * xd1) / (xd1 * x * (x - b) - beta);
  };
  aberth(z, ratio, 100, false);
  return z;
}

}  // namespace

std::int32_t exact_zero_roots(const DelaySystem& sys) {
  if (!uniform(sys)) return 0;
  return sys.depth * zero_count(eigenvalues_of(sys.blocks.back().second));
}

cd deflated_ratio(const DelaySystem& sys, cd z, std::int32_t zeros) {
  const auto n = static_cast<Eigen::Index>(sys.agents);
  if (std::abs(z) > 1.0) {  // with P̃ = P / z^{H+1} = I − Σ z^{−(s+1)} B_s, so that nothing overflows
    const cd inv = 1.0 / z;
    Eigen::MatrixXcd pt = Eigen::MatrixXcd::Identity(n, n), dpt = Eigen::MatrixXcd::Zero(n, n);
    for (const auto& [s, b] : sys.blocks) {
      pt -= std::pow(inv, s + 1) * b.cast<cd>();
      dpt += (static_cast<double>(s + 1) * std::pow(inv, s + 2)) * b.cast<cd>();
    }
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(pt);
    return lu.solve(dpt).trace() + static_cast<double>(n * (sys.depth + 1) - zeros) * inv;  // + trace((H+1)/z I)
  }
  Eigen::MatrixXcd dp = Eigen::MatrixXcd::Identity(n, n) * (static_cast<double>(sys.depth + 1) * std::pow(z, sys.depth));
  for (const auto& [s, b] : sys.blocks)
    if (s < sys.depth) dp -= (static_cast<double>(sys.depth - s) * std::pow(z, sys.depth - s - 1)) * b.cast<cd>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(sys.polynomial(z));
  return lu.solve(dp).trace() - static_cast<double>(zeros) / z;
}

bool are_its_roots(const DelaySystem& sys, const std::vector<cd>& roots, double unconverged) {
  const Eigen::MatrixXd& b0 = sys.blocks.front().second;
  double trace2 = (b0 * b0).trace();
  for (const auto& [s, b] : sys.blocks)
    if (s == 1) trace2 += 2.0 * b.trace();
  cd sum = 0.0, sum2 = 0.0;
  double size = 0.0, size2 = 0.0, loose = 0.0, loose2 = 0.0;
  for (const cd& z : roots) {
    const double r = std::abs(z);
    sum += z, sum2 += z * z, size += r, size2 += r * r;
    if (r < unconverged) loose += r, loose2 += r * r;
  }
  // each converged root is good to ~1e-14 relative (a double root to ~1e-8); the sums of n of them
  // to n times that, against a missing root's |z| (at least a quarter of ρ: the ones that matter)
  const double n = static_cast<double>(roots.size());
  const bool first = std::abs(sum - b0.trace()) <= 1e-9 * n * std::max(1.0, size / n) + loose;
  const bool second = std::abs(sum2 - trace2) <= 1e-9 * n * std::max(1.0, size2 / n) + loose2;
  return first && second;
}

bool refine_roots(const DelaySystem& sys, std::vector<cd>& roots, std::int32_t zeros, int sweeps, bool warm) {
  // with the zeros divided out the roots that do not converge are only accidental small clusters
  // (a zero on B₀'s diagonal at this gain); they are not waited for, and the check allows for them
  std::vector<bool> converged;
  if (!aberth(roots, [&](cd z) { return deflated_ratio(sys, z, zeros); }, sweeps, warm, &converged)) return false;
  double loose = 0.0;
  for (std::size_t i = 0; i < roots.size(); ++i)
    if (!converged[i]) loose = std::max(loose, std::abs(roots[i]) * 1.0000001);
  return are_its_roots(sys, roots, loose);
}

std::vector<cd> uniform_delay_start(const DelaySystem& sys, std::int32_t zeros) {
  const Eigen::MatrixXd& b0 = sys.blocks.front().second;
  const cd b = b0.diagonal().mean();
  const std::int32_t d = sys.depth;
  const Eigen::VectorXcd beta = eigenvalues_of(sys.blocks.back().second);
  const double largest = beta.cwiseAbs().maxCoeff();
  std::vector<cd> start;
  const auto total = static_cast<std::size_t>(sys.agents) * static_cast<std::size_t>(d + 1) - static_cast<std::size_t>(zeros);
  for (Eigen::Index m = 0; m < beta.size(); ++m) {
    const double turn = 0.4 + 0.7 * static_cast<double>(m) / static_cast<double>(beta.size());  // no two starts alike
    if (zeros > 0 && std::abs(beta(m)) <= zero_eigenvalue * largest) {
      start.push_back(b + std::polar(1e-3, turn));  // z^d (z − b) = 0 without its d zeros
      continue;
    }
    for (const cd& z : scalar_roots(b, beta(m), d, turn)) start.push_back(z);
  }
  // a count that does not match (zeros not of this structure) is padded or cut: the check decides
  for (std::size_t i = start.size(); i < total; ++i) start.push_back(std::polar(0.5, 0.3 + static_cast<double>(i)));
  start.resize(total);
  return start;
}

}  // namespace vipro::analysis::detail
