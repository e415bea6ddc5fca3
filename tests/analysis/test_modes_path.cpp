// The modes path for graphs that decouple (vipro::analysis::decouples): d = 0 on any symmetric
// graph, the full law on any symmetric graph, a regular graph. Above 64 agents the settling
// prediction and the slowest mode come from L's eigenvectors instead of an SVD of P(z) per root of
// the lifted matrix; on 66 agents both paths still run, and must agree.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;
using core::UpdateRule;

namespace {

analysis::LinearModel linear_of(const scene::Model& m) {
  return {&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(), m.consensus.def().network.link_delay};
}

scene::Model model_of(std::vector<std::string> sets) {
  sets.insert(sets.end(), {"physics.enabled=false", "render.enabled=false", "gain.mode=\"constant\"", "steps=20000"});
  return scene::load_default(sets);
}

}  // namespace

TEST_CASE("d = 0 decouples the neighbor law on an irregular graph: ρ and the limit are the dense ones", "[analysis][modes]") {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const core::Graph g = core::Graph::erdos_renyi(10, 0.4, seed, 100);
    const analysis::Spectrum s = analysis::laplacian_spectrum(g);
    REQUIRE_FALSE(s.regular);
    const analysis::LinearModel lm{&g, UpdateRule::neighbor, 0, {}};
    REQUIRE(analysis::decouples(lm, s));
    analysis::RadiusTracker tracker(lm, s);
    for (double a : {0.02, 0.1, 0.2, 0.3}) {
      const double dense = analysis::radius_lifted(g, UpdateRule::neighbor, a, 0).rho;
      CHECK(analysis::spectral_radius(lm, s, a).rho == Approx(dense).margin(1e-12));
      CHECK(tracker.at(a).rho == Approx(dense).margin(1e-12));
    }
    // M = I − aL: the limit is 2/λ_max
    const analysis::CriticalGain c = analysis::critical_gain(lm, s, 0.5 / s.degree_max);
    REQUIRE(c.gain);
    CHECK(*c.gain == Approx(2.0 / s.lambda_max).epsilon(1e-9));
  }
  // and d > 0 does not decouple it
  const core::Graph g = core::Graph::erdos_renyi(10, 0.4, 1, 100);
  CHECK_FALSE(analysis::decouples({&g, UpdateRule::neighbor, 1, {}}, analysis::laplacian_spectrum(g)));
}

TEST_CASE("above 64 agents the modes predict the dense path's settling step and slowest mode", "[analysis][modes]") {
  struct Case {
    std::string label;
    std::vector<std::string> sets;
  };
  const std::vector<Case> cases = {
      {"grid 6x11, d = 0", {"network.topology=\"grid\"", "network.agents=66", "network.delay=0", "gain.value=0.2"}},
      {"ring 66, d = 1", {"network.topology=\"ring\"", "network.agents=66", "network.delay=1", "gain.value=0.3"}},
      {"full law, random 66, d = 1",
       {"network.topology=\"random\"", "network.agents=66", "network.p=0.1", "network.model=\"full\"",
        "network.delay=1", "gain.value=0.05"}},
      {"2-D random 66, d = 0",
       {"network.topology=\"random\"", "network.agents=66", "network.p=0.1", "network.dimensions=2",
        "network.delay=0", "gain.value=0.05"}},
  };
  for (const Case& c : cases) {
    INFO(c.label);
    const scene::Model m = model_of(c.sets);
    const analysis::LinearModel lm = linear_of(m);
    const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
    REQUIRE(analysis::decouples(lm, s));
    const double a = m.consensus.def().gain.value, tau = sim::threshold(m);
    const auto modes = analysis::predict_settling(lm, s, a, m.consensus.initial(), m.consensus.dimensions(), tau);
    const auto dense = analysis::predict_settling(lm, a, m.consensus.initial(), m.consensus.dimensions(), tau);
    INFO("modes " << (modes.step ? std::to_string(*modes.step) : modes.note) << ", dense "
                  << (dense.step ? std::to_string(*dense.step) : dense.note));
    REQUIRE(modes.step);
    REQUIRE(dense.step);
    CHECK(*modes.step == *dense.step);
    const metrics::Summary measured = sim::run(m);
    REQUIRE(measured.settling_step);
    CHECK(*modes.step == *measured.settling_step);
    // the slowest mode: the dense ρ, and its eigenvector's Rayleigh quotient is its λ
    const analysis::SlowestMode slow = analysis::slowest_mode(lm, a, s);
    CHECK(slow.rho == Approx(analysis::radius_lifted(m.consensus.graph(), lm.rule, a, lm.delay).rho).margin(1e-9));
    CHECK(slow.pattern >= s.lambda2 - 1e-9);
    CHECK(slow.pattern <= s.lambda_max + 1e-9);
  }
}
