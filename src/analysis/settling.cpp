// The settling step predicted from the scene's own initial state (docs/analysis.md, "Predicted
// settling step"), and the slowest disagreement mode in words.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vipro/core/factor_text.hpp"
#include "vipro/core/stop.hpp"

#include "delay_system.hpp"
#include "lifted_modes.hpp"
#include "period.hpp"
#include "settling_modes.hpp"
#include "settling_search.hpp"
#include "vipro/analysis/spectrum.hpp"

namespace vipro::analysis {

namespace {

using detail::cd;
using detail::fmt;

// the dense path's limits: the lifted matrix's rows, and for the prediction, which takes an SVD of
// the N x N matrix P(z) for each of its N(d + 1) roots, rows x N³ (N = 64 at d = 38 is 6.5e8)
constexpr std::size_t max_lifted = 2500;
constexpr double max_prediction_work = 1e9;
// above this many agents a graph that decouples takes the modes (settling_modes.cpp), whose cost is
// one eigen-decomposition of L, instead of an SVD of P(z) per root
constexpr std::int32_t max_dense_agents = 64;

// one mode's part of the state, per coordinate: x(k) += weight · Re(z^k y)
struct Term {
  cd z;
  double weight = 1.0;            // 2 for a conjugate pair
  std::vector<Eigen::VectorXcd> y;  // per coordinate: V c, N entries
  double bound = 0.0;             // its largest possible part of δ at k = 0: weight · 2 max |y_i|
};

double bound_at(const std::vector<Term>& terms, std::int64_t k) {
  double b = 0.0;
  for (const Term& t : terms) b += t.bound * std::pow(std::abs(t.z), static_cast<double>(k));
  return b;
}

double predicted_delta(const std::vector<Term>& terms, std::int64_t k, std::int32_t dims, std::int32_t n,
                       double floor) {
  double delta = 0.0;
  std::vector<double> x(static_cast<std::size_t>(n));
  for (std::int32_t c = 0; c < dims; ++c) {
    std::fill(x.begin(), x.end(), 0.0);
    for (const Term& t : terms) {
      const double size = t.bound * std::pow(std::abs(t.z), static_cast<double>(k));
      if (size < floor) continue;
      const cd zk = std::pow(t.z, static_cast<double>(k));
      for (std::int32_t i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] += t.weight * (zk * t.y[static_cast<std::size_t>(c)](i)).real();
    }
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    delta = std::max(delta, *hi - *lo);
  }
  return delta;
}

// the terms at the slowest root z0 (of those with a part in δ̂) and at its conjugate: their summed part
// of the state per coordinate, Re(z0^k w); `slow` marks them
detail::Envelope slowest_envelope(const std::vector<Term>& terms, std::int32_t dims, std::int32_t n,
                                  std::vector<bool>& slow) {
  cd z0 = 0.0;
  for (const Term& t : terms)
    if (t.bound > 0.0 && std::abs(t.z) > std::abs(z0)) z0 = t.z;
  std::vector<Eigen::VectorXcd> w(static_cast<std::size_t>(dims), Eigen::VectorXcd::Zero(n));
  slow.assign(terms.size(), false);
  std::vector<double> bounds;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const Term& t = terms[i];
    const bool same = t.z == z0, mirrored = !same && t.z == std::conj(z0);
    if (!same && !mirrored) continue;
    slow[i] = true, bounds.push_back(t.bound);
    for (std::size_t c = 0; c < w.size(); ++c) w[c] += t.weight * (same ? t.y[c] : t.y[c].conjugate());
  }
  return detail::envelope_of(z0, w, std::move(bounds));
}

std::string beyond_dense(const detail::DelaySystem& sys) {
  return "the lifted matrix has " + std::to_string(sys.lifted_size()) + " rows, above the dense limit of " +
         std::to_string(max_lifted);
}

SettlingPrediction predict_settling_dense(const LinearModel& lm, double a, std::span<const double> x0, std::int32_t dims,
                                          double threshold) {
  SettlingPrediction out;
  const auto sys = detail::DelaySystem::of(*lm.graph, lm.rule, a, lm.delay, lm.link_delay);
  const double agents = sys.agents;
  if (sys.lifted_size() > max_lifted) return out.note = beyond_dense(sys), out;
  if (static_cast<double>(sys.lifted_size()) * agents * agents * agents > max_prediction_work) {
    out.note = "not predicted: " + std::to_string(sys.lifted_size()) + " roots, each an SVD of a " +
               std::to_string(sys.agents) + " x " + std::to_string(sys.agents) +
               " matrix, is beyond the dense prediction's work limit (rows x N³ <= 1e9)";
    return out;
  }
  const std::int32_t n = sys.agents;
  std::vector<Term> terms;
  for (const detail::Root& r : detail::lifted_roots(sys)) {
    stop::throw_if_requested();  // a mode is an SVD of the agents' matrix; there are N(d+1) of them
    const detail::Mode m = detail::mode_of(sys, r.z, r.multiplicity, x0, dims);
    if (detail::consensus_only(m.v)) {  // moves every agent alike: not in δ, but it moves their common value
      if (std::abs(r.z - 1.0) > 1e-9) out.common_growth = std::max(out.common_growth, std::abs(r.z));
      continue;
    }
    Term t;
    t.z = r.z;
    t.weight = r.pair ? 2.0 : 1.0;
    for (std::int32_t c = 0; c < dims; ++c) {
      t.y.push_back(m.v * m.coefficient[static_cast<std::size_t>(c)]);
      t.bound = std::max(t.bound, t.weight * 2.0 * t.y.back().cwiseAbs().maxCoeff());
    }
    terms.push_back(std::move(t));
  }
  out.modes = static_cast<std::int32_t>(terms.size());
  double rho = 0.0;
  for (const Term& t : terms)
    if (t.bound > 0.0) rho = std::max(rho, std::abs(t.z));
  if (!(rho < 1.0)) {
    out.note = "ρ = " + core::factor_text(rho) + " >= 1: δ does not settle";
    return out;
  }
  if (!(threshold > 0.0)) {
    out.note = "τ = 0: δ never falls to it";
    return out;
  }
  std::vector<bool> slow;
  const detail::Envelope slowest = slowest_envelope(terms, dims, n, slow);
  const auto rest = [&](std::int64_t k) {  // the bound of every other term
    double b = 0.0;
    for (std::size_t i = 0; i < terms.size(); ++i)
      if (!slow[i]) b += terms[i].bound * std::pow(std::abs(terms[i].z), static_cast<double>(k));
    return b;
  };
  const auto step = detail::settling_step([&](std::int64_t k) { return bound_at(terms, k); }, slowest, rest,
                                          [&](std::int64_t k, double floor) { return predicted_delta(terms, k, dims, n, floor); },
                                          threshold, std::numeric_limits<std::int64_t>::max(), out.note);
  return detail::with_settling_step(std::move(out), step);
}

// Whether roots of distinct λ come closer than the dense path's grouping (lifted_modes.cpp: roots
// within 1e-7, relative, are one eigenvalue of multiplicity > 1) in a model that decouples. At a tiny
// gain the roots near 1, about 1 − aλ/(1 + ad), crowd: the ring of 12 at d = 2 and a = 3.7e-7 (1 − ρ
// = 1e-7) had its six λ's roots near 1 merged, and the dense path predicted step 18894444 where the
// lifted matrix's own powers settle at 86610670. The modes keep each λ's roots apart.
bool roots_crowd(const LinearModel& lm, const Spectrum& s, double a) {
  std::vector<std::pair<cd, std::size_t>> roots;  // each root with its λ's index
  double last = 0.0;
  for (std::size_t m = 0; m < s.laplacian.size(); ++m) {
    if (m > 0 && std::fabs(s.laplacian[m] - last) < 1e-9) continue;  // a repeated λ: the same polynomial
    last = s.laplacian[m];
    for (const cd& z : mode_roots(lm.rule, a, lm.delay, s.degree_max, last)) roots.emplace_back(z, m);
  }
  for (std::size_t i = 0; i < roots.size(); ++i)
    for (std::size_t j = i + 1; j < roots.size(); ++j)
      if (roots[i].second != roots[j].second &&
          std::abs(roots[i].first - roots[j].first) <= 1e-7 * std::max(1.0, std::abs(roots[i].first)))
        return true;
  return false;
}

// the slowest mode in words: its pattern on the graph, its motion, its speed
std::string describe_mode(const SlowestMode& m, const Spectrum& s) {
  const double span = s.lambda_max - s.lambda2;
  const double where = span > 1e-12 ? (m.pattern - s.lambda2) / span : 0.0;
  std::string shape = span <= 1e-9 * s.lambda_max ? "any disagreement alike (every nonzero eigenvalue of L is equal)"
                      : where < 0.25   ? "a smooth, large-scale disagreement (groups of agents far apart on the graph "
                                       "against each other, like λ₂'s eigenvector)"
                      : where > 0.75 ? "neighbours against each other (like λ_max's eigenvector)"
                                     : "a disagreement of medium scale on the graph";
  std::string motion = m.period > 0.0 ? "oscillating with a period of " + fmt("%.4g", m.period) + " steps"
                       : m.root.real() < 0.0 ? "flipping sign every step"
                                             : "without oscillating";
  const double rate = m.rho < 1.0 ? std::log(2.0) / std::log(1.0 / m.rho) : 0.0;
  std::string speed = m.rho < 1.0 ? "δ halves every " + fmt("%.4g", rate) + " steps"
                                  : "it grows by " + core::factor_text(m.rho) + " per step";
  return shape + ", " + motion + "; " + speed + " (vᴴLv / vᴴv = " + fmt("%.4g", m.pattern) + ")";
}

}  // namespace

SettlingPrediction predict_settling(const LinearModel& lm, double a, std::span<const double> x0, std::int32_t dims,
                                    double threshold) {
  return predict_settling_dense(lm, a, x0, dims, threshold);
}

SettlingPrediction predict_settling(const LinearModel& lm, const Spectrum& s, double a, std::span<const double> x0,
                                    std::int32_t dims, double threshold) {
  if (decouples(lm, s) && (lm.graph->agents() > max_dense_agents || roots_crowd(lm, s, a)))
    return detail::predict_settling_modes(lm, s, a, x0, dims, threshold);
  return predict_settling_dense(lm, a, x0, dims, threshold);
}

SlowestMode slowest_mode(const LinearModel& lm, double a, const Spectrum& s) {
  SlowestMode out;
  if (decouples(lm, s) && lm.graph->agents() > max_dense_agents) {
    // the slowest mode's root and λ from the scalar recursions: its eigenvector is one of L's, whose
    // Rayleigh quotient is λ itself (no N x N SVD per root)
    const Radius r = spectral_radius(lm, s, a);
    out.rho = r.rho;
    out.root = r.root;
    out.period = std::fabs(r.root.imag()) > 1e-7 * std::max(1.0, std::abs(r.root)) ? detail::period_of(r.root) : 0.0;
    out.pattern = r.mode_laplacian;
    out.description = describe_mode(out, s);
    return out;
  }
  const auto sys = detail::DelaySystem::of(*lm.graph, lm.rule, a, lm.delay, lm.link_delay);
  if (sys.lifted_size() > max_lifted) return out.description = "not described: " + beyond_dense(sys), out;
  const std::vector<double> zeros(static_cast<std::size_t>(sys.agents), 0.0);
  if (const auto slowest = detail::slowest_disagreement(sys, detail::lifted_roots(sys))) {
    const detail::Root& r = *slowest;
    const detail::Mode m = detail::mode_of(sys, r.z, r.multiplicity, zeros, 1);
    out.rho = std::abs(r.z);
    out.root = r.z;
    out.period = r.pair ? detail::period_of(r.z) : 0.0;
    // the pattern: how far along the Laplacian's spectrum its eigenvector lies
    const core::Graph& g = *lm.graph;
    Eigen::MatrixXcd l = Eigen::MatrixXcd::Zero(sys.agents, sys.agents);
    for (std::int32_t i = 0; i < g.agents(); ++i) {
      const auto nb = g.neighbours(i);
      const auto w = g.weights(i);
      for (std::size_t k = 0; k < nb.size(); ++k) l(i, nb[k]) -= w[k] / 2, l(nb[k], i) -= w[k] / 2, l(i, i) += w[k] / 2,
                                                  l(nb[k], nb[k]) += w[k] / 2;
    }
    const Eigen::VectorXcd v = m.v.col(0);
    out.pattern = (v.adjoint() * l * v)(0).real() / v.squaredNorm();
    out.description = describe_mode(out, s);
    return out;
  }
  out.description = "no mode carries disagreement";
  return out;
}

}  // namespace vipro::analysis
