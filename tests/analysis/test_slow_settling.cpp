// Settling predictions where ρ is within 10⁻⁶ of 1 (docs/analysis.md, "Predicted settling step"):
// the step comes from the slowest root's envelope and a check of the steps before it, not from a
// walk back of millions of steps (which gave "not predicted"). Checked against the lifted matrix's
// own powers, M^k X(0) by repeated squaring, with no eigenvalue in sight; and the printed factors.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../../src/analysis/settling_search.hpp"
#include "vipro/analysis/spectrum.hpp"
#include "vipro/core/factor_text.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

analysis::LinearModel linear_of(const scene::Model& m) {
  return {&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(), m.consensus.def().network.link_delay};
}

// the neighbor law's lifted matrix, [x(k); …; x(k − d)] -> [x(k + 1); …], from the graph's links alone
Eigen::MatrixXd lifted(const core::Graph& g, double a, std::int32_t d) {
  const Eigen::Index n = g.agents(), rows = n * (d + 1);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, rows);
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    const auto nb = g.neighbours(i);
    const auto w = g.weights(i);
    m(i, i) += 1.0;
    for (std::size_t k = 0; k < nb.size(); ++k) m(i, i) -= a * w[k], m(i, n * d + nb[k]) += a * w[k];
  }
  for (Eigen::Index s = 1; s <= d; ++s) m.block(n * s, n * (s - 1), n, n).setIdentity();
  return m;
}

// δ(k) and δ(k + 1) of x0 (one coordinate) under the history rule: X(0) = [x0; …; x0]
std::pair<double, double> deltas_at(const Eigen::MatrixXd& m, std::span<const double> x0, std::int64_t k) {
  const Eigen::Index n = static_cast<Eigen::Index>(x0.size());
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(x0.data(), n).replicate(m.rows() / n, 1);
  Eigen::MatrixXd power = m;
  for (std::int64_t e = k; e > 0; e >>= 1, power = power * power)
    if (e & 1) x = power * x;
  const auto spread = [n](const Eigen::VectorXd& v) { return v.head(n).maxCoeff() - v.head(n).minCoeff(); };
  return {spread(x), spread(m * x)};
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

struct Slow {
  std::int32_t agents, delay;
  double gap;  // 1 − ρ wanted: the gain is gap / λ₂ (d = 0), about it at small d
};

}  // namespace

TEST_CASE("a ring with ρ within 1e-7 of 1 gets a settling step, the lifted matrix's own", "[analysis][prediction]") {
  // 100 agents: the modes path, whose walk back was at most 10⁶ steps ("not predicted" before);
  // 12 agents at d = 2: roots of distinct λ within 1e-7 of each other, which the dense path merged
  // (it predicted 18894444): the modes take it
  for (const Slow c : {Slow{100, 0, 1e-7}, Slow{12, 2, 1e-7}, Slow{100, 0, 3e-9}}) {
    const double lambda2 = 2.0 - 2.0 * std::cos(2.0 * M_PI / c.agents);
    const double a = c.gap / lambda2;
    const scene::Model m = scene::load_default({"physics.enabled=false", "gain.mode=constant", "steps=10",
                                                "network.agents=" + std::to_string(c.agents),
                                                "network.delay=" + std::to_string(c.delay),
                                                "gain.value=" + number(a)});
    const analysis::LinearModel lm = linear_of(m);
    const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
    const double rho = analysis::spectral_radius(lm, s, m.consensus.def().gain.value).rho;
    INFO(c.agents << " agents, d = " << c.delay << ", ρ = " << core::factor_text(rho));
    CHECK(1.0 - rho == Approx(c.gap).epsilon(0.05));
    const double tau = sim::threshold(m);
    const auto p = analysis::predict_settling(lm, s, m.consensus.def().gain.value, m.consensus.initial(), 1, tau);
    INFO("predicted " << (p.step ? std::to_string(*p.step) : "none (" + p.note + ")"));
    REQUIRE(p.step);
    // it settles after ln(δ(0)/τ)/(1 − ρ) steps or so, and the step is where δ crosses τ for the last time
    CHECK(static_cast<double>(*p.step) == Approx(std::log(m.consensus.initial_disagreement() / tau) / c.gap).epsilon(0.5));
    if (c.gap < 1e-8) continue;  // M^k's round-off (~1e-13) is above δ's change per step there
    const Eigen::MatrixXd big = lifted(m.consensus.graph(), m.consensus.def().gain.value, c.delay);
    const auto [before, at] = deltas_at(big, m.consensus.initial(), *p.step - 1);
    CHECK(before > tau);
    CHECK(at <= tau);
  }
}

TEST_CASE("the settling search: the last crossing of an oscillating δ̂, and a step beyond an int64", "[analysis][prediction]") {
  using analysis::detail::Envelope;
  const auto none = [](std::int64_t) { return 0.0; };
  SECTION("an oscillating slowest root: the step after the last k with δ̂ above τ, every later k checked") {
    const double rho = 1.0 - 1e-4, tau = 1e-3;
    const Envelope slowest{.rho = rho, .amplitude = 1.0, .exact = false, .bounds = {1.0}};
    const auto delta = [&](std::int64_t k, double = 0.0) {
      return std::pow(rho, static_cast<double>(k)) * std::fabs(std::cos(0.3 * static_cast<double>(k)));
    };
    const auto bound = [&](std::int64_t k) { return 2.0 * std::pow(rho, static_cast<double>(k)); };
    std::string note;
    const auto step = analysis::detail::settling_step(bound, slowest, none, delta, tau, 1000, note);
    REQUIRE(step);
    CHECK(delta(*step - 1) > tau);
    for (std::int64_t k = *step; k < 200000; ++k) REQUIRE(delta(k) <= tau);  // the envelope is below τ from 69078 on
  }
  SECTION("one real root of modulus 1 − 2⁻⁵³: 10³⁰⁰ τ settles after 6.2e18 steps, 10⁶⁰⁰ τ does not fit") {
    const double rho = std::nextafter(1.0, 0.0);
    for (const double half : {1e150, 1e300}) {
      const double tau = 1.0 / half;
      const Envelope slowest{.rho = rho, .amplitude = half, .exact = true, .bounds = {half}};
      const auto delta = [&](std::int64_t k, double = 0.0) { return half * std::pow(rho, static_cast<double>(k)); };
      const auto bound = [&](std::int64_t k) { return delta(k); };
      std::string note;
      const auto step = analysis::detail::settling_step(bound, slowest, none, delta, tau, 100000, note);
      const double closed = std::log(half / tau) / -std::log(rho);
      INFO(note);
      if (half == 1e150) {
        REQUIRE(step);
        CHECK(static_cast<double>(*step) == Approx(closed).epsilon(1e-9));
        CHECK(delta(*step - 1) > tau);
        CHECK(delta(*step) <= tau);
      } else {
        CHECK_FALSE(step);
        CHECK_THAT(note, Catch::Contains("after about 1.24e+19 steps") && Catch::Contains("beyond an int64"));
      }
    }
  }
}

TEST_CASE("a factor or a spectral radius near 1 never reads as 1", "[analysis]") {
  CHECK(core::factor_text(1.0 + 3e-6) == "1.000003");
  CHECK(core::factor_text(1.0 - 3e-6) == "0.999997");
  CHECK(core::factor_text(1.0000031) == "1.000003");  // "%.6g" printed it "1"
  CHECK(core::factor_text(1.0 + 3e-7) == "1.0000003");
  CHECK(core::factor_text(0.9999996) == "0.9999996");
  CHECK(core::factor_text(1.0) == "1");
  // where analyze prints them: the ring of 6 at d = 0 just above the limit 2/λ_max, ρ = |1 − 4a| = 1 + 3e-6
  const scene::Model m = scene::load_default({"physics.enabled=false", "gain.mode=constant", "network.delay=0"});
  const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
  const double a = 0.5 * (1.0 + 1.5e-6);
  CHECK_THAT(analysis::slowest_mode(linear_of(m), a, s).description, Catch::Contains("it grows by 1.000003 per step"));
  CHECK_THAT(analysis::predict_settling(linear_of(m), s, a, m.consensus.initial(), 1, sim::threshold(m)).note,
             Catch::Contains("ρ = 1.000003 >= 1"));
  CHECK(core::factor_text(0.992642) == "0.992642");  // away from 1: "%.6g" as before
  for (double v = 1.0, w = 1.0; v < 1.0 + 1e-5; v = std::nextafter(v, 2.0) + (v - 1.0), w = 2.0 - v) {
    INFO(core::factor_text(v) << " " << core::factor_text(w));
    if (v == 1.0) continue;
    CHECK(std::stod(core::factor_text(v)) > 1.0);
    CHECK(std::stod(core::factor_text(w)) < 1.0);
  }
}
