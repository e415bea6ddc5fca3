#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro;
using core::UpdateRule;

namespace {

const double pi = 3.141592653589793;

// δ(k) of a constant-gain run from a seeded random start
std::vector<double> deltas(const core::Graph& g, UpdateRule rule, double a, std::int32_t d, int steps) {
  core::ConsensusDef def;
  def.graph = g;
  def.delay = d;
  def.rule = rule;
  def.gain = core::GainDef{core::GainMode::constant, a, a, a};
  def.initial.resize(static_cast<std::size_t>(g.agents()));
  core::NumpyRandom(17).uniform(-1.0, 1.0, def.initial);
  const core::Consensus model(def);
  core::ConsensusState s(model);
  std::vector<double> out{s.disagreement()};
  for (int k = 0; k < steps && s.finite(); ++k) {
    core::step(model, s);
    out.push_back(s.disagreement());
  }
  return out;
}

}  // namespace

TEST_CASE("ρ at d = 0 on the ring of 6 is the closed form max |1 - 2a + 2a cos(2πm/6)|", "[analysis]") {
  const core::Graph ring = core::Graph::ring(6);
  const analysis::Spectrum s = analysis::laplacian_spectrum(ring);
  CHECK(s.lambda2 == Approx(1.0));
  CHECK(s.lambda_max == Approx(4.0));
  CHECK(s.regular);
  for (double a : {0.05, 0.12, 0.2, 0.3, 0.45}) {
    double want = 0.0;
    for (int m = 1; m < 6; ++m) want = std::fmax(want, std::fabs(1.0 - 2.0 * a + 2.0 * a * std::cos(2.0 * pi * m / 6.0)));
    for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full}) {  // at d = 0 the rules coincide
      INFO("a = " << a);
      CHECK(analysis::radius_from_modes(s, rule, a, 0).rho == Approx(want).epsilon(1e-12));
      CHECK(analysis::radius_lifted(ring, rule, a, 0).rho == Approx(want).epsilon(1e-9));
    }
  }
}

TEST_CASE("the mode decomposition and the lifted matrix agree on regular graphs", "[analysis]") {
  for (const core::Graph& g : {core::Graph::ring(6), core::Graph::ring(9), core::Graph::complete(5)}) {
    const analysis::Spectrum s = analysis::laplacian_spectrum(g);
    for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
      for (std::int32_t d : {1, 3, 10})
        for (double a : {0.02, 0.08, 0.15}) {
          INFO("N = " << g.agents() << ", d = " << d << ", a = " << a);
          const auto modes = analysis::radius_from_modes(s, rule, a, d);
          const auto lifted = analysis::radius_lifted(g, rule, a, d);
          CHECK(modes.rho == Approx(lifted.rho).epsilon(1e-8));
        }
  }
}

TEST_CASE("full model: converges just below a*(d) = 2 sin(π/(2(2d+1)))/λ_max and diverges just above", "[analysis]") {
  const core::Graph ring = core::Graph::ring(6);
  const analysis::Spectrum s = analysis::laplacian_spectrum(ring);
  for (std::int32_t d : {1, 5, 10}) {
    const double star = analysis::critical_gain_full(s.lambda_max, d);
    INFO("d = " << d << ", a* = " << star);
    CHECK(analysis::radius_from_modes(s, UpdateRule::full, 0.999 * star, d).rho < 1.0);
    CHECK(analysis::radius_from_modes(s, UpdateRule::full, 1.001 * star, d).rho > 1.0);
    CHECK(analysis::radius_from_modes(s, UpdateRule::full, star, d).rho == Approx(1.0).epsilon(1e-9));
    // and in simulation: 5 % either side, over 20000 steps
    const auto below = deltas(ring, UpdateRule::full, 0.95 * star, d, 20000);
    const auto above = deltas(ring, UpdateRule::full, 1.05 * star, d, 20000);
    CHECK(below.back() < 1e-3 * below.front());
    CHECK((above.back() > 1e3 * above.front() || !std::isfinite(above.back())));
  }
}

TEST_CASE("the measured decay rate of δ agrees with ρ to 0.5 %", "[analysis]") {
  const core::Graph ring = core::Graph::ring(6);
  const analysis::Spectrum s = analysis::laplacian_spectrum(ring);
  for (std::int32_t d : {0, 5, 20}) {
    const double a = 0.06;
    const analysis::Radius r = analysis::radius_from_modes(s, UpdateRule::neighbor, a, d);
    REQUIRE(r.rho < 1.0);
    const auto delta = deltas(ring, UpdateRule::neighbor, a, d, 4000);
    // envelope: the largest δ in windows of two oscillation periods, then a least-squares line
    // through log(envelope), from when the slowest mode dominates (δ < 1e-3 δ(0)) to before
    // roundoff (δ > 1e-11 δ(0))
    const int window = std::max(20, static_cast<int>(std::ceil(2.0 * r.period)));
    std::size_t begin = 0, end = delta.size();
    while (begin < delta.size() && delta[begin] > 1e-3 * delta[0]) ++begin;
    for (std::size_t k = begin; k < delta.size(); ++k)
      if (delta[k] < 1e-11 * delta[0]) {
        end = k;
        break;
      }
    std::vector<double> xs, ys;
    for (std::size_t start = begin; start + static_cast<std::size_t>(window) <= end; start += static_cast<std::size_t>(window)) {
      double peak = 0.0;
      std::size_t at = start;
      for (std::size_t k = start; k < start + static_cast<std::size_t>(window); ++k)
        if (delta[k] > peak) peak = delta[k], at = k;
      xs.push_back(static_cast<double>(at));
      ys.push_back(std::log(peak));
    }
    REQUIRE(xs.size() >= 4);
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) mx += xs[i], my += ys[i];
    mx /= static_cast<double>(xs.size()), my /= static_cast<double>(xs.size());
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) sxy += (xs[i] - mx) * (ys[i] - my), sxx += (xs[i] - mx) * (xs[i] - mx);
    const double measured = std::exp(sxy / sxx);
    INFO("d = " << d << ": ρ = " << r.rho << ", measured " << measured << ", window " << window);
    CHECK(measured == Approx(r.rho).epsilon(0.005));
  }
}

TEST_CASE("irregular graphs: the dense lifted matrix and the measured decay of δ agree", "[analysis]") {
  const core::Graph path = core::Graph::path(5);
  const analysis::Spectrum s = analysis::laplacian_spectrum(path);
  CHECK_FALSE(s.regular);
  for (std::int32_t d : {0, 4}) {
    const auto lifted = analysis::radius_lifted(path, UpdateRule::neighbor, 0.1, d);
    const auto steps = deltas(path, UpdateRule::neighbor, 0.1, d, 600);
    const double measured = std::pow(steps[600] / steps[300], 1.0 / 300.0);  // δ still far above roundoff
    INFO("d = " << d);
    CHECK(measured == Approx(lifted.rho).epsilon(0.01));
  }
}

TEST_CASE("the best constant gain is no worse than any gain on a fine grid", "[analysis]") {
  const core::Graph ring = core::Graph::ring(6);
  const analysis::Spectrum s = analysis::laplacian_spectrum(ring);
  const double upper = analysis::convexity_bound(ring);
  CHECK(upper == 0.5);
  const analysis::BestGain best = analysis::best_constant_gain(ring, s, UpdateRule::neighbor, 20, upper);
  for (int i = 1; i <= 200; ++i) {
    const double a = upper * i / 200.0;
    CHECK(best.radius.rho <= analysis::radius_from_modes(s, UpdateRule::neighbor, a, 20).rho + 1e-12);
  }
  CHECK(analysis::predicted_steps(0.5, 8.0, 1.0) == Approx(3.0));
  CHECK(std::isinf(analysis::predicted_steps(1.0, 8.0, 1.0)));
}
