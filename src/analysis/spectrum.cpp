#include "vipro/analysis/spectrum.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "delay_system.hpp"
#include "lifted_modes.hpp"
#include "period.hpp"
#include "vipro/core/rng.hpp"

namespace vipro::analysis {

namespace {

using cd = std::complex<double>;
using detail::period_of;
using std::numbers::pi;
// the stability limit's search: the gain grows by this factor until ρ >= 1, and the crossing found
// is checked at this relative distance either side
constexpr double bracket_step = 1.05;
constexpr double verify_margin = 1e-6;

Eigen::MatrixXd adjacency(const core::Graph& g) {
  const std::int32_t n = g.agents();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (std::int32_t i = 0; i < n; ++i) {
    auto nb = g.neighbours(i);
    auto w = g.weights(i);
    for (std::size_t k = 0; k < nb.size(); ++k) a(i, nb[k]) = w[k];
  }
  return a;
}

}  // namespace

Spectrum laplacian_spectrum(const core::Graph& g) {
  Spectrum s;
  const Eigen::MatrixXd a = adjacency(g);
  Eigen::MatrixXd l = -a;
  for (std::int32_t i = 0; i < g.agents(); ++i) l(i, i) += g.degree(i);
  s.symmetric = g.symmetric();
  if (!s.symmetric) l = (l + l.transpose()) / 2.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(l, Eigen::EigenvaluesOnly);
  s.laplacian.assign(eig.eigenvalues().data(), eig.eigenvalues().data() + eig.eigenvalues().size());
  s.lambda2 = s.laplacian.size() > 1 ? s.laplacian[1] : 0.0;
  s.lambda_max = s.laplacian.back();
  s.degree_min = std::numeric_limits<double>::infinity();
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    s.degree_min = std::min(s.degree_min, g.degree(i));
    s.degree_max = std::max(s.degree_max, g.degree(i));
  }
  s.regular = g.regular();
  return s;
}

std::vector<cd> mode_roots(core::UpdateRule rule, double a, std::int32_t d, double degree, double lambda) {
  // monic p(z) = z^{d+1} + c_d z^d + c_0
  const double c_d = rule == core::UpdateRule::neighbor ? -(1.0 - a * degree) : -1.0;
  const double c_0 = rule == core::UpdateRule::neighbor ? -a * (degree - lambda) : a * lambda;
  const int n = d + 1;
  std::vector<cd> roots;
  if (n == 1) {
    roots.push_back(-(c_d + c_0));
    return roots;
  }
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  comp(0, n - 1) = -c_0;  // last column: -c_0 .. -c_{n-1}
  comp(n - 1, n - 1) = -c_d;
  Eigen::EigenSolver<Eigen::MatrixXd> eig(comp, false);
  for (int i = 0; i < n; ++i) {
    cd z = eig.eigenvalues()[i];
    auto poly = [&](cd x) { const cd xn1 = std::pow(x, n - 1); return xn1 * x + c_d * xn1 + c_0; };
    for (int it = 0; it < 4; ++it) {  // Newton: p(z) = z^n + c_d z^{n-1} + c_0
      const cd p = poly(z);
      const cd dp = static_cast<double>(n) * std::pow(z, n - 1) + c_d * static_cast<double>(n - 1) * (n > 1 ? std::pow(z, n - 2) : cd(0));
      if (std::abs(dp) < 1e-300) break;
      const cd step = p / dp;
      // a step that does not lower |p| is not taken: at a multiple root (c_0 = 0 makes 0 one of
      // order d) p' vanishes with p, and the step blew a root near 0 up to 1e31 (the 4-ring, d = 4)
      if (!(std::abs(poly(z - step)) < std::abs(p))) break;
      z -= step;
      if (std::abs(step) < 1e-15 * std::max(1.0, std::abs(z))) break;
    }
    roots.push_back(z);
  }
  return roots;
}

Radius radius_from_modes(const Spectrum& s, core::UpdateRule rule, double a, std::int32_t d) {
  Radius r;
  r.method = "modes";
  r.accuracy = 1e-12;
  const double degree = s.degree_max;
  double last = -1.0;
  for (std::size_t m = 1; m < s.laplacian.size(); ++m) {  // m = 0 is the consensus mode (λ = 0)
    const double lambda = s.laplacian[m];
    if (std::fabs(lambda - last) < 1e-9) continue;  // repeated eigenvalue: same polynomial
    last = lambda;
    for (const cd& z : mode_roots(rule, a, d, degree, lambda))
      if (std::abs(z) > r.rho) {
        r.rho = std::abs(z);
        r.root = z;
        r.mode_laplacian = lambda;
      }
  }
  r.period = period_of(r.root);
  return r;
}

Radius radius_lifted(const core::Graph& g, core::UpdateRule rule, double a, std::int32_t d) {
  const std::int32_t n = g.agents();
  const Eigen::MatrixXd adj = adjacency(g);
  Eigen::VectorXd deg(n);
  for (std::int32_t i = 0; i < n; ++i) deg(i) = g.degree(i);
  // blocks of x(k+1): B0 multiplies x(k), Bd multiplies x(k-d)
  Eigen::MatrixXd b0 = Eigen::MatrixXd::Identity(n, n), bd = Eigen::MatrixXd::Zero(n, n);
  if (rule == core::UpdateRule::neighbor) {
    b0.diagonal() -= a * deg;
    bd = a * adj;
  } else {
    bd = a * adj;
    bd.diagonal() -= a * deg;
  }
  // On a regular symmetric graph every block keeps 1^⊥ invariant: work in an orthonormal basis P
  // of 1^⊥, which removes the whole consensus direction of every delay slot. Otherwise keep all
  // of R^N and drop the simple eigenvalue at 1.
  const bool reduce = g.regular() && g.symmetric();
  Eigen::MatrixXd p;
  std::int32_t m = n;
  if (reduce) {
    Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(n, n);
    basis.col(0).setOnes();
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
    p = (qr.householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - 1);
    b0 = p.transpose() * b0 * p;
    bd = p.transpose() * bd * p;
    m = n - 1;
  }
  const std::int32_t size = m * (d + 1);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(size, size);
  big.topLeftCorner(m, m) += b0;
  big.block(0, m * d, m, m) += bd;
  for (std::int32_t s = 1; s <= d; ++s) big.block(m * s, m * (s - 1), m, m).setIdentity();
  Eigen::EigenSolver<Eigen::MatrixXd> eig(big, false);
  Radius r;
  r.method = reduce ? "lifted (dense, 1^⊥ per slot)" : "lifted (dense)";
  r.accuracy = 1e-9;
  bool dropped_one = reduce;  // the reduced matrix has no consensus eigenvalue
  std::vector<cd> ev(eig.eigenvalues().data(), eig.eigenvalues().data() + size);
  if (!dropped_one) {  // drop the eigenvalue nearest 1 (the consensus mode)
    auto it = std::min_element(ev.begin(), ev.end(), [](cd x, cd y) { return std::abs(x - 1.0) < std::abs(y - 1.0); });
    ev.erase(it);
  }
  for (const cd& z : ev)
    if (std::abs(z) > r.rho) r.rho = std::abs(z), r.root = z;
  r.period = period_of(r.root);
  return r;
}

bool decouples(const LinearModel& m, const Spectrum& s) {
  // the full law's blocks are I and L: any symmetric graph decouples by L's eigenvectors; the
  // neighbor law's B₀ = I − aD does so only when D is a multiple of I, or when d = 0 merges the
  // blocks into I − aL (its mode root −(c_d + c_0) = 1 − aλ does not depend on the degree)
  return m.link_delay.empty() && s.symmetric && (s.regular || m.rule == core::UpdateRule::full || m.delay == 0);
}

namespace {
constexpr double max_general_work = 3e7;
}  // namespace

std::int32_t longest_general_delay(std::int32_t agents) {
  const double n = agents;
  return static_cast<std::int32_t>(std::max(0.0, std::floor(max_general_work / (n * n * n * n)) - 1.0));
}

std::string beyond_general_path(const LinearModel& m) {
  const core::Graph& g = *m.graph;
  const bool symmetric_modes = g.symmetric() && (g.regular() || m.rule == core::UpdateRule::full || m.delay == 0);
  if (m.link_delay.empty() && symmetric_modes) return "";
  std::int32_t depth = m.link_delay.empty() ? m.delay : 0;  // per-link delays replace the uniform one
  for (const std::int32_t s : m.link_delay) depth = std::max(depth, s);
  const double n = g.agents(), work = n * (depth + 1.0) * n * n * n;
  if (depth == 0 || work <= max_general_work) return "";
  const std::string why = !m.link_delay.empty() ? "per-link delays"
                          : !g.symmetric()      ? "a directed graph"
                                                : "the neighbor law on an irregular graph at d > 0";
  char work_text[32];
  std::snprintf(work_text, sizeof work_text, "%.2g", work);
  return "analyze's general path (" + why + ": no mode decomposition) takes at most rows x N³ = 3e7 of the lifted "
         "matrix, about 45 CPU s (62 agents at d = 1, 30 at d = 36, 12 at d = 1445); this model has " + std::to_string(g.agents()) +
         " agents and delays up to " + std::to_string(depth) + " (" + work_text +
         "), beyond it. The modes path has no such limit up to 4000 agents: d = 0 on any undirected graph, the full "
         "law on any undirected graph, or a regular graph";
}

Radius spectral_radius(const core::Graph& g, const Spectrum& s, core::UpdateRule rule, double a, std::int32_t d) {
  if (decouples(LinearModel{&g, rule, d, {}}, s)) return radius_from_modes(s, rule, a, d);
  if (static_cast<std::int64_t>(g.agents()) * (d + 1) <= 2500) return radius_lifted(g, rule, a, d);
  return RadiusTracker(LinearModel{&g, rule, d, {}}, s).at(a);  // Aberth on det P, or Arnoldi
}

Radius spectral_radius(const LinearModel& m, const Spectrum& s, double a) {
  // long delays: the modes' polynomials by Aberth from a circle (O(d²) a sweep) rather than their
  // (d+1)-square companion matrices (O(d³)), which take seconds each from d ~ 500
  if (m.delay > 200 && decouples(m, s)) return RadiusTracker(m, s).at(a);
  if (m.link_delay.empty()) return spectral_radius(*m.graph, s, m.rule, a, m.delay);
  const auto sys = detail::DelaySystem::of(*m.graph, m.rule, a, m.delay, m.link_delay);
  if (sys.lifted_size() > 2500) return RadiusTracker(m, s).at(a);  // Aberth on det P, or Arnoldi
  Radius r;
  r.method = "lifted (dense, per-link delays)";
  r.accuracy = 1e-9;
  if (const auto slow = detail::slowest_disagreement(sys, detail::lifted_roots(sys)))
    r.rho = std::abs(slow->z), r.root = slow->z;
  r.period = period_of(r.root);
  return r;
}

CriticalGain critical_gain(const LinearModel& m, const Spectrum& s, double stable) {
  RadiusTracker tracker(m, s);
  CriticalGain c;
  auto unstable = [&](double a) {  // ρ >= 1; a ρ that is not resolved ends the search
    const Radius r = tracker.at(a);
    if (std::isnan(r.rho)) c.resolved = false;
    c.method = r.method;
    return !(r.rho < 1.0);
  };
  if (unstable(stable) || !c.resolved) return c.resolved = false, c;
  double lo = stable, hi = stable;
  for (;;) {  // bracket: ρ(lo) < 1 <= ρ(hi), in steps small enough not to step over a narrow window
    hi = lo * bracket_step;
    if (unstable(hi)) break;
    lo = hi;
    if (lo > 1e3 * stable) return c;
  }
  while (c.resolved && hi - lo > 1e-12 * hi) {
    const double mid = (lo + hi) / 2.0;
    (unstable(mid) ? hi : lo) = mid;
  }
  if (!c.resolved) return c;
  // the crossing, checked afresh: ρ just below and just above it from a cold start each (the dense
  // eigenvalues, or a new root set), not from the continuation that found it
  c.below = RadiusTracker(m, s).at(hi * (1.0 - verify_margin)).rho;
  c.above = RadiusTracker(m, s).at(hi * (1.0 + verify_margin)).rho;
  c.resolved = c.below < 1.0 && c.above >= 1.0;
  if (c.resolved) c.gain = hi;
  return c;
}

double critical_gain_full(double lambda_max, std::int32_t d) {
  return 2.0 * std::sin(pi / (2.0 * (2.0 * d + 1.0))) / lambda_max;
}

double convexity_bound(const core::Graph& g) { return 1.0 / g.max_degree(); }

BestGain best_constant_gain(const core::Graph& g, const Spectrum& s, core::UpdateRule rule, std::int32_t d,
                            double upper) {
  return best_constant_gain(LinearModel{&g, rule, d, {}}, s, upper);
}

BestGain best_constant_gain(const LinearModel& m, const Spectrum& s, double upper) {
  RadiusTracker tracker(m, s);
  auto rho = [&](double a) { return tracker.at(a).rho; };
  const int grid = 80;
  std::vector<double> on_grid;  // ascending, so that each gain starts from its neighbour's roots
  for (int i = 1; i <= grid; ++i) on_grid.push_back(rho(i == grid ? upper : upper * i / grid));
  double best_a = upper, best = on_grid.back();
  for (int i = 1; i < grid; ++i)
    if (on_grid[static_cast<std::size_t>(i - 1)] < best) best = on_grid[static_cast<std::size_t>(i - 1)], best_a = upper * i / grid;
  // golden section inside the best grid cell's neighbours
  double lo = std::max(upper / grid * 0.5, best_a - upper / grid), hi = std::min(upper, best_a + upper / grid);
  const double phi = 0.6180339887498949;
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo), f1 = rho(x1), f2 = rho(x2);
  for (int it = 0; it < 50 && hi - lo > 1e-10 * upper; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - phi * (hi - lo), f1 = rho(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + phi * (hi - lo), f2 = rho(x2);
    }
  }
  const double a = f1 < f2 ? x1 : x2;
  BestGain b;
  b.gain = rho(a) < best ? a : best_a;
  b.radius = spectral_radius(m, s, b.gain);
  return b;
}

double predicted_steps(double rho, double initial_disagreement, double threshold) {
  if (!(rho < 1.0) || !(threshold > 0.0)) return std::numeric_limits<double>::infinity();
  if (initial_disagreement <= threshold) return 0.0;
  if (rho <= 0.0) return 1.0;
  return std::log(initial_disagreement / threshold) / std::log(1.0 / rho);
}

}  // namespace vipro::analysis
