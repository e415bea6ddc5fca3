#include "aberth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "vipro/core/stop.hpp"

namespace vipro::analysis::detail {

namespace {

// roots below this fraction of the third largest modulus do not decide ρ (the largest may be the
// consensus root 1, the next a conjugate pair at ρ); a multiple root at 0 (a singular adjacency
// matrix makes one of order d, which round-off spreads into a ring of radius ~1e-16^(1/d)) never
// converges to 1e-14, so it is not waited for
constexpr double matters = 0.25;
// a root whose steps have stopped shrinking below this relative size for `stall_sweeps` sweeps is
// as accurate as round-off lets it be: a root of multiplicity m is found to ~1e-16^(1/m)
constexpr double stalled_at = 1e-2;
constexpr int stall_sweeps = 3;

double third_largest(const std::vector<cd>& roots) {
  double top[3] = {0.0, 0.0, 0.0};
  for (const cd& z : roots) {
    const double r = std::abs(z);
    if (r > top[0]) top[2] = top[1], top[1] = top[0], top[0] = r;
    else if (r > top[1]) top[2] = top[1], top[1] = r;
    else if (r > top[2]) top[2] = r;
  }
  return roots.size() >= 3 ? top[2] : top[0];
}

}  // namespace

bool aberth(std::vector<cd>& roots, const std::function<cd(cd)>& derivative_ratio, int max_sweeps,
            bool accept_stalled, std::vector<bool>* converged) {
  const std::size_t n = roots.size();
  std::vector<bool> done(n, false);
  std::vector<double> last_step(n, std::numeric_limits<double>::infinity());
  std::vector<int> stalls(n, 0);
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    // the place where a Ctrl-C (vipro.analyze, or the exit of the interpreter it runs in) is seen in
    // time: a root of a lifted system of N agents costs an N x N factorisation, so one sweep of its
    // N(d + 1) roots takes minutes at N = 1500; asked once a root, it waits for one factorisation
    const double cutoff = matters * third_largest(roots);
    bool all = true;
    for (std::size_t i = 0; i < n; ++i) {
      stop::throw_if_requested();
      if (done[i]) continue;
      const cd z = roots[i];
      const cd ratio = derivative_ratio(z);  // f'/f
      if (!std::isfinite(ratio.real()) || !std::isfinite(ratio.imag())) {  // on a root exactly, or lost
        if (ratio != ratio) {  // NaN: not known to be a root; it holds up convergence if it matters
          if (std::abs(z) >= cutoff) all = false;
        }
        else done[i] = true;
        continue;
      }
      const cd w = 1.0 / ratio;
      // Σ 1 / (z − z_j) as conj(δ) / |δ|²: std::complex's division (with its overflow guards)
      // would cost most of the sweep
      double re = 0.0, im = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const double dx = z.real() - roots[j].real(), dy = z.imag() - roots[j].imag();
        const double q = 1.0 / (dx * dx + dy * dy);
        re += dx * q, im -= dy * q;
      }
      const cd repel(re, im);
      const cd step = w / (1.0 - w * repel);
      if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) continue;
      roots[i] = z - step;
      const double size = std::abs(roots[i]), moved = std::abs(step);
      // converged: to 1e-14, or as far as round-off lets a multiple root go (its steps then
      // wobble instead of shrinking)
      stalls[i] = moved < stalled_at * size && moved > 0.5 * last_step[i] ? stalls[i] + 1 : 0;
      last_step[i] = moved;
      if (moved <= 1e-14 * std::max(size, 1e-300) || (accept_stalled && stalls[i] >= stall_sweeps)) done[i] = true;
      else if (size >= cutoff) all = false;
    }
    if (all) {
      if (converged) *converged = done;
      return true;
    }
  }
  if (converged) *converged = done;
  return false;
}

std::vector<cd> trinomial_start(double c_d, double c_0, std::int32_t d) {
  // |z|^{d+1} ≈ |c_d| |z|^d + |c_0|: the roots' moduli lie near the positive root of that, or
  // near |c_d| for the one that follows −c_d; a circle of the larger radius, turned off the axes
  const double r0 = std::pow(std::max(std::fabs(c_0), 1e-300), 1.0 / (d + 1));
  const double radius = std::max({r0, std::fabs(c_d), 1e-3});
  std::vector<cd> z;
  for (std::int32_t k = 0; k <= d; ++k) z.push_back(std::polar(radius, 2.0 * std::numbers::pi * (k + 0.25) / (d + 1) + 0.4));
  return z;
}

}  // namespace vipro::analysis::detail
