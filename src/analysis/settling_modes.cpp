// The settling step predicted from the modes of a model that decouples (settling_modes.hpp).
#include "settling_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "settling_search.hpp"
#include "vipro/core/factor_text.hpp"
#include "vipro/core/stop.hpp"

namespace vipro::analysis::detail {

namespace {

// an eigenvector of L whose spread is this small against its size moves every agent alike (the
// consensus direction): as consensus_only for the lifted matrix's modes
constexpr double alike = 1e-6;
// the walk back from the bound's crossing: at most this much work (agents x agents x dims a step)
constexpr double max_walk_work = 1e10;
// the modes' roots from their companion matrices cost (d + 1)³ each: at most this much of it
constexpr double max_root_work = 2e11;

// one root z of mode m: its part of x(k) is u_m Re(amplitude_c z^k), per coordinate c
struct ModeTerm {
  cd z;
  Eigen::Index column = 0;
  std::vector<cd> amplitude;  // per coordinate: α(z) u_mᵀ x0
  double bound = 0.0;         // its largest possible part of δ at k = 0: 2 max|u_m| max_c |amplitude|
};

Eigen::MatrixXd laplacian_of(const core::Graph& g) {
  const std::int32_t n = g.agents();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (std::int32_t i = 0; i < n; ++i) {
    const auto nb = g.neighbours(i);
    const auto w = g.weights(i);
    for (std::size_t k = 0; k < nb.size(); ++k) l(i, nb[k]) -= w[k], l(i, i) += w[k];
  }
  return l;
}

}  // namespace

cd scalar_amplitude(cd z, double b_d, std::int32_t d) {
  cd sum = 0.0, zj = 1.0;
  for (std::int32_t j = 1; j <= d; ++j) zj /= z, sum += zj;
  return (1.0 + b_d * sum) / (1.0 + static_cast<double>(d) * b_d * std::pow(z, -(d + 1)));
}

SettlingPrediction predict_settling_modes(const LinearModel& lm, const Spectrum& s, double a,
                                          std::span<const double> x0, std::int32_t dims, double threshold) {
  SettlingPrediction out;
  const std::int32_t d = lm.delay, n = lm.graph->agents();
  const double distinct = static_cast<double>(s.laplacian.size());  // at most: repeated λ share their roots
  if (distinct * std::pow(d + 1.0, 3.0) > max_root_work) {
    out.note = "not predicted: " + std::to_string(s.laplacian.size()) + " modes of " + std::to_string(d + 1) +
               " roots each, from their companion matrices, are beyond the work limit";
    return out;
  }
  stop::throw_if_requested();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(laplacian_of(*lm.graph));  // O(N³), once
  stop::throw_if_requested();
  const Eigen::MatrixXd& u = eig.eigenvectors();
  std::vector<ModeTerm> terms;
  double last = -1.0;
  std::vector<cd> roots;
  bool counted = false;  // the roots of this λ are in out.modes (once for a repeated λ, as the dense path groups them)
  for (Eigen::Index m = 0; m < n; ++m) {
    const double lambda = eig.eigenvalues()(m);
    if (std::fabs(lambda - last) >= 1e-9 || roots.empty()) {  // repeated λ: the same polynomial
      stop::throw_if_requested();
      roots = mode_roots(lm.rule, a, d, s.degree_max, lambda);
      last = lambda;
      counted = false;
    }
    const Eigen::VectorXd col = u.col(m);
    if ((col.array() - col.mean()).matrix().norm() <= alike * col.norm()) {  // the consensus direction
      for (const cd& z : roots)
        if (std::abs(z - 1.0) > 1e-9) out.common_growth = std::max(out.common_growth, std::abs(z));
      continue;
    }
    if (!counted)  // conjugate pairs once
      for (const cd& z : roots) out.modes += z.imag() >= -1e-7 * std::max(1.0, std::abs(z)) ? 1 : 0;
    counted = true;
    // b_d, the weight of x(k − d) in the mode's recursion (d = 0: any, the amplitude is 1)
    const double b_d = lm.rule == core::UpdateRule::neighbor ? a * (s.degree_max - lambda) : -a * lambda;
    const double spread = 2.0 * col.cwiseAbs().maxCoeff();
    for (const cd& z : roots) {
      if (std::abs(z) == 0.0) continue;  // a zero root is nilpotent: it adds nothing from k = d on
      const cd alpha = scalar_amplitude(z, b_d, d);
      if (!std::isfinite(alpha.real()) || !std::isfinite(alpha.imag())) continue;
      ModeTerm t;
      t.z = z;
      t.column = m;
      for (std::int32_t c = 0; c < dims; ++c) {
        const Eigen::Map<const Eigen::VectorXd> x(x0.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(n), n);
        t.amplitude.push_back(alpha * col.dot(x));
        t.bound = std::max(t.bound, spread * std::abs(t.amplitude.back()));
      }
      terms.push_back(std::move(t));
    }
  }
  double rho = 0.0;
  for (const ModeTerm& t : terms)
    if (t.bound > 0.0) rho = std::max(rho, std::abs(t.z));
  if (!(rho < 1.0)) return out.note = "ρ = " + core::factor_text(rho) + " >= 1: δ does not settle", out;
  if (!(threshold > 0.0)) return out.note = "τ = 0: δ never falls to it", out;
  // the terms at the slowest root z0 and at its conjugate (settling_envelope.hpp): their summed part of
  // the state per coordinate, u_m Re(amplitude z0^k) = Re(z0^k w)
  cd z0 = 0.0;
  for (const ModeTerm& t : terms)
    if (t.bound > 0.0 && std::abs(t.z) > std::abs(z0)) z0 = t.z;
  std::vector<Eigen::VectorXcd> w(static_cast<std::size_t>(dims), Eigen::VectorXcd::Zero(n));
  std::vector<bool> slow(terms.size(), false);
  std::vector<double> slow_bounds;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const ModeTerm& t = terms[i];
    const bool same = t.z == z0, mirrored = !same && t.z == std::conj(z0);
    if (!same && !mirrored) continue;
    slow[i] = true, slow_bounds.push_back(t.bound);
    for (std::size_t c = 0; c < w.size(); ++c)
      w[c] += (same ? t.amplitude[c] : std::conj(t.amplitude[c])) * u.col(t.column).cast<cd>();
  }
  const Envelope slowest = envelope_of(z0, w, std::move(slow_bounds));
  auto rest = [&](std::int64_t k) {  // the bound of every other term
    double b = 0.0;
    for (std::size_t i = 0; i < terms.size(); ++i)
      if (!slow[i]) b += terms[i].bound * std::pow(std::abs(terms[i].z), static_cast<double>(k));
    return b;
  };
  auto bound = [&](std::int64_t k) {
    double b = 0.0;
    for (const ModeTerm& t : terms) b += t.bound * std::pow(std::abs(t.z), static_cast<double>(k));
    return b;
  };
  std::vector<double> y(static_cast<std::size_t>(n));
  Eigen::VectorXd x(n);
  auto delta = [&](std::int64_t k, double floor) {  // x̂(k) = Σ_m u_m y_m(k), the modes that matter at k
    double widest = 0.0;
    for (std::int32_t c = 0; c < dims; ++c) {
      std::fill(y.begin(), y.end(), 0.0);
      for (const ModeTerm& t : terms) {
        if (t.bound * std::pow(std::abs(t.z), static_cast<double>(k)) < floor) continue;
        y[static_cast<std::size_t>(t.column)] += (t.amplitude[static_cast<std::size_t>(c)] * std::pow(t.z, static_cast<double>(k))).real();
      }
      x.setZero();
      for (Eigen::Index m = 0; m < n; ++m)
        if (y[static_cast<std::size_t>(m)] != 0.0) x += y[static_cast<std::size_t>(m)] * u.col(m);
      widest = std::max(widest, x.maxCoeff() - x.minCoeff());
    }
    return widest;
  };
  const double per_step = static_cast<double>(n) * static_cast<double>(n) * static_cast<double>(dims);
  const auto max_walk = static_cast<std::int64_t>(std::max(1000.0, max_walk_work / per_step));
  const auto step = settling_step(bound, slowest, rest, delta, threshold, max_walk, out.note);
  return with_settling_step(std::move(out), step);
}

}  // namespace vipro::analysis::detail
