#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "aberth.hpp"
#include "arnoldi.hpp"
#include "delay_system.hpp"
#include "lifted_aberth.hpp"
#include "lifted_modes.hpp"
#include "period.hpp"
#include "vipro/analysis/spectrum.hpp"

namespace vipro::analysis {

namespace {

using detail::cd;
using detail::period_of;

constexpr int warm_sweeps = 80;   // from the last gain's roots
constexpr int cold_sweeps = 600;  // from a circle
constexpr std::size_t max_dense = 2500;
// up to this many rows the dense eigenvalues are cheap (500³ flops: tens of ms a gain) and are
// taken at every gain: the warm start from the last gain's roots passed its check with the
// dominant root lost (a star of 20 at d = 1: the best gain 0.00066 at ρ 0.99934 where 0.0526 gives
// 0.947; a 7 x 7 grid at d = 1: its stability limit "not resolved", ρ 1.077 on both sides)
constexpr std::size_t always_dense = 500;
// det P(z) by LU costs N³ per root and sweep: beyond this many agents the lifted matrix is too
// large for the dense solver and det P too costly for Aberth, and Arnoldi takes over
constexpr std::int32_t max_aberth_agents = 64;

// a mode's monic polynomial z^{d+1} + c_d z^d + c_0 (docs/analysis.md)
struct Trinomial {
  double c_d = 0.0, c_0 = 0.0;
  std::int32_t d = 0;
  cd ratio(cd z) const {  // p'/p; outside the unit circle divided through by z^d, so that z^d cannot overflow
    if (std::abs(z) > 1.0) {
      const cd inv = 1.0 / z;
      return (static_cast<double>(d + 1) + static_cast<double>(d) * c_d * inv) / (z + c_d + c_0 * std::pow(inv, d));
    }
    const cd zd = std::pow(z, d);
    const cd p = zd * (z + c_d) + c_0;
    const cd dp = static_cast<double>(d + 1) * zd + (d > 0 ? static_cast<double>(d) * c_d * std::pow(z, d - 1) : cd(0.0));
    return dp / p;
  }
  // whether `roots` are all d + 1 roots, by Vieta: they sum to -c_d and their moduli multiply to
  // |c_0|. Aberth can converge with two approximations on one root and another root missed (a
  // warm start after a long step in the gain did, on the ring of 6 at d = 20: ρ 1.0101 for 0.9889);
  // each approximation then looks converged, but the set's sum is off by the difference.
  bool are_its_roots(const std::vector<cd>& roots) const {
    cd sum = 0.0;
    double log_product = 0.0;
    for (const cd& z : roots) sum += z, log_product += std::log(std::abs(z));
    const double tolerance = 1e-9 * static_cast<double>(d + 1);
    if (std::abs(sum + c_d) > tolerance * std::max(1.0, std::fabs(c_d))) return false;
    return c_0 == 0.0 || std::fabs(log_product - std::log(std::fabs(c_0))) <= tolerance;
  }
};

Trinomial trinomial(core::UpdateRule rule, double a, std::int32_t d, double degree, double lambda) {
  if (rule == core::UpdateRule::neighbor) return {-(1.0 - a * degree), -a * (degree - lambda), d};
  return {-1.0, a * lambda, d};
}

}  // namespace

RadiusTracker::RadiusTracker(const LinearModel& model, const Spectrum& s) : model_(model), spectrum_(&s) {
  modes_ = decouples(model, s);
  if (modes_) {
    double last = -1.0;
    for (std::size_t m = 1; m < s.laplacian.size(); ++m)
      if (std::fabs(s.laplacian[m] - last) >= 1e-9) lambdas_.push_back(last = s.laplacian[m]);
    mode_roots_.resize(lambdas_.size());
  } else {
    const auto sys = detail::DelaySystem::of(*model.graph, model.rule, 1.0, model.delay, model.link_delay);
    dense_ = sys.lifted_size() <= max_dense;
    zeros_ = detail::exact_zero_roots(sys);
    // without a delay (a directed graph: M = I − aL) the top of the spectrum is separated and Arnoldi
    // finds it; Aberth's N x N factorisation per root would cost O(N⁴) a sweep there
    const bool arnoldi_at_once = sys.depth == 0 && sys.agents > max_aberth_agents;
    aberth_ = (dense_ && !arnoldi_at_once) || (sys.blocks.size() == 2 && sys.agents <= max_aberth_agents);
  }
}

Radius RadiusTracker::at(double a) {
  if (modes_) return modes_at(a);
  if (aberth_) return lifted_at(a);
  return detail::radius_arnoldi(model_, a);  // many agents: the largest eigenvalues only
}

Radius RadiusTracker::modes_at(double a) {
  Radius r;
  r.method = "modes (Aberth)";
  r.accuracy = 1e-12;
  const std::int32_t d = model_.delay;
  for (std::size_t m = 0; m < lambdas_.size(); ++m) {
    const Trinomial t = trinomial(model_.rule, a, d, spectrum_->degree_max, lambdas_[m]);
    std::vector<cd>& roots = mode_roots_[m];
    if (d == 0) {  // one root, −(c_d + c_0): nothing to iterate
      roots = mode_roots(model_.rule, a, d, spectrum_->degree_max, lambdas_[m]);
      for (const cd& z : roots)
        if (std::abs(z) > r.rho) r.rho = std::abs(z), r.root = z, r.mode_laplacian = lambdas_[m];
      continue;
    }
    const bool warm = !roots.empty();
    if (!warm) roots = detail::trinomial_start(t.c_d, t.c_0, d);
    const bool converged = detail::aberth(roots, [&](cd z) { return t.ratio(z); }, warm ? warm_sweeps : cold_sweeps, warm);
    if (!converged || !t.are_its_roots(roots))
      roots = mode_roots(model_.rule, a, d, spectrum_->degree_max, lambdas_[m]);  // the dense companion
    for (const cd& z : roots)
      if (std::abs(z) > r.rho) r.rho = std::abs(z), r.root = z, r.mode_laplacian = lambdas_[m];
  }
  r.period = period_of(r.root);
  return r;
}

Radius RadiusTracker::lifted_at(double a) {
  const auto sys = detail::DelaySystem::of(*model_.graph, model_.rule, a, model_.delay, model_.link_delay);
  // from the last gain's roots; else the dense eigenvalues (small enough), else from the scalar
  // equations' roots (a uniform delay on a few agents); a set that fails the check is never used
  const bool warm = !roots_.empty() && sys.lifted_size() > always_dense;
  bool found = warm && detail::refine_roots(sys, roots_, zeros_, warm_sweeps, true);
  const char* method = "lifted (Aberth, checked)";
  if (!found && dense_) {
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(sys.lifted(), false);
    roots_.assign(eig.eigenvalues().data(), eig.eigenvalues().data() + eig.eigenvalues().size());
    std::sort(roots_.begin(), roots_.end(), [](cd x, cd y) { return std::abs(x) > std::abs(y); });
    roots_.resize(roots_.size() - static_cast<std::size_t>(zeros_));  // the exact zeros, as round-off spread them
    found = true;
    method = "lifted (dense)";
  }
  if (!found && sys.blocks.size() == 2) {
    roots_ = detail::uniform_delay_start(sys, zeros_);
    found = detail::refine_roots(sys, roots_, zeros_, cold_sweeps, false);
  }
  Radius r;
  if (!found) {  // clustered roots (a zero on B₀'s diagonal near this gain); Arnoldi, tried here on the
    // 12-agent random graph at d = 220, converged to the wrong eigenvalues, so no answer is given
    roots_.clear();
    r.rho = std::numeric_limits<double>::quiet_NaN();
    r.method = "lifted (Aberth): not resolved";
    r.accuracy = std::numeric_limits<double>::infinity();
    return r;
  }
  r.method = method;
  r.accuracy = 1e-9;
  if (const auto slow = detail::slowest_disagreement(sys, detail::group_roots(roots_)))
    r.rho = std::abs(slow->z), r.root = slow->z;
  r.period = period_of(r.root);
  return r;
}

}  // namespace vipro::analysis
