// The radius tracker's root sets are checked (src/analysis/lifted_aberth.hpp): a set that lost a
// root, or kept a root without its conjugate, must never give ρ. These are the cases where it did.
#include <catch2/catch.hpp>
#include <cmath>

#include "vipro/analysis/spectrum.hpp"

using namespace vipro;
using core::UpdateRule;

TEST_CASE("the tracker gives the dense ρ on 10-agent random graphs along rows of gains", "[analysis][tracker]") {
  // 6 of 6000 such gains (d in {5, 12, 20}) were wrong before the check (e.g. seed 18, d = 12, a = 0.0225: 1.003171
  // for 0.976486, a stable gain called unstable)
  int wrong = 0;
  double worst = 0.0;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const core::Graph g = core::Graph::erdos_renyi(10, 0.4, seed, 100);
    const analysis::Spectrum s = analysis::laplacian_spectrum(g);
    for (std::int32_t d : {12}) {
      analysis::RadiusTracker tracker({&g, UpdateRule::neighbor, d, {}}, s);
      for (int i = 1; i <= 50; ++i) {
        const double a = 0.0015 * i;
        const double got = tracker.at(a).rho, dense = analysis::radius_lifted(g, UpdateRule::neighbor, a, d).rho;
        const double diff = std::fabs(got - dense);
        worst = std::max(worst, diff);
        if (!(diff <= 1e-8)) {
          ++wrong;
          UNSCOPED_INFO("seed " << seed << " d " << d << " a " << a << ": tracker " << got << ", dense " << dense);
        }
      }
    }
  }
  INFO("largest |tracker - dense| = " << worst);
  CHECK(wrong == 0);
}

TEST_CASE("the stability limit on the built-in grids at d = 0 is 2 / λ_max", "[analysis]") {
  // on the 3 x 4 grid the search stepped from 0.25 to 0.3125 and the warm roots lost λ_max's, so
  // it reported 0.3125 against 2 / λ_max = 0.311808
  for (const auto& [rows, cols] : {std::pair{3, 4}, {2, 5}, {4, 5}, {1, 7}, {5, 5}, {3, 7}}) {
    const core::Graph g = core::Graph::grid(rows, cols);
    const analysis::Spectrum s = analysis::laplacian_spectrum(g);
    const analysis::LinearModel model{&g, UpdateRule::neighbor, 0, {}};
    const double stable = analysis::best_constant_gain(model, s, analysis::convexity_bound(g)).gain;
    const analysis::CriticalGain c = analysis::critical_gain(model, s, stable);
    INFO(rows << " x " << cols);
    REQUIRE(c.gain);
    CHECK(c.resolved);
    CHECK(*c.gain == Approx(2.0 / s.lambda_max).epsilon(1e-9));
    CHECK(c.below < 1.0);
    CHECK(c.above >= 1.0);
  }
}
