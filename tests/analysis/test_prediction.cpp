// The analysis' predictions against measured runs: the settling step from the scene's own initial
// state, on regular and irregular graphs, uniform and per-link delays.

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

struct Case {
  std::string label;
  std::vector<std::string> sets;
};

analysis::LinearModel linear_of(const scene::Model& m) {
  return {&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(), m.consensus.def().network.link_delay};
}

// the bar: within 15 % or 2(d + 1) steps of the measured settling step, whichever is larger
void check_prediction(const Case& c) {
  std::vector<std::string> sets = c.sets;
  sets.insert(sets.end(), {"physics.enabled=false", "gain.mode=constant", "steps=30000"});
  const scene::Model m = scene::load_default(sets);
  const metrics::Summary measured = sim::run(m);
  INFO(c.label << ": measured verdict " << metrics::to_string(measured.verdict));
  REQUIRE(measured.settling_step);
  const analysis::SettlingPrediction p = analysis::predict_settling(
      linear_of(m), m.consensus.def().gain.value, m.consensus.initial(), m.consensus.dimensions(), measured.threshold);
  INFO(c.label << ": predicted " << (p.step ? std::to_string(*p.step) : "none (" + p.note + ")") << ", measured "
               << *measured.settling_step);
  REQUIRE(p.step);
  const std::int64_t depth = m.consensus.def().network.history_depth(m.consensus.delay());
  const double slack = std::max(0.15 * static_cast<double>(*measured.settling_step), 2.0 * static_cast<double>(depth + 1));
  CHECK(std::fabs(static_cast<double>(*p.step - *measured.settling_step)) <= slack);
}

}  // namespace

TEST_CASE("the predicted settling step matches measured runs on every kind of graph", "[analysis][prediction]") {
  std::vector<Case> cases;
  for (const char* topology : {"ring", "path", "star", "complete", "grid", "random"})
    for (int d : {0, 20, 50})
      cases.push_back({std::string(topology) + " d=" + std::to_string(d),
                       {"network.topology=\"" + std::string(topology) + "\"", "network.agents=9",
                        "network.delay=" + std::to_string(d), "gain.value=0.05"}});
  cases.push_back({"full model, random, d=10", {"network.topology=\"random\"", "network.agents=12", "network.p=0.4",
                                                "network.model=\"full\"", "network.delay=10", "gain.value=0.01"}});
  cases.push_back({"2-D random, d=15", {"network.topology=\"random\"", "network.agents=10", "network.p=0.4",
                                        "network.dimensions=2", "network.delay=15", "gain.value=0.1"}});
  cases.push_back({"per-link delays 5..20 on a random graph",
                   {"network.topology=\"random\"", "network.agents=10", "network.p=0.4", "network.delay_min=5",
                    "network.delay_max=20", "gain.value=0.05"}});
  for (const Case& c : cases) check_prediction(c);
}

TEST_CASE("the prediction uses the initial state: a start without the slow mode settles sooner", "[analysis][prediction]") {
  // the ring of 6 at d = 0: the λ = 4 mode (alternating signs) decays as |1 - 4a|, far faster than λ₂'s
  const std::vector<std::string> base = {"physics.enabled=false", "gain.mode=constant", "gain.value=0.1",
                                         "network.delay=0", "convergence.reference=\"absolute\""};
  auto with_initial = [&](const char* values) {
    std::vector<std::string> sets = base;
    sets.push_back(std::string("initial.values=") + values);
    return scene::load_default(sets);
  };
  const scene::Model smooth = with_initial("[1.0, 0.5, -0.5, -1.0, -0.5, 0.5]");
  const scene::Model alternating = with_initial("[1.0, -1.0, 1.0, -1.0, 1.0, -1.0]");
  auto predicted = [&](const scene::Model& m) {
    return analysis::predict_settling(linear_of(m), 0.1, m.consensus.initial(), 1, sim::threshold(m)).step;
  };
  REQUIRE(predicted(smooth));
  REQUIRE(predicted(alternating));
  CHECK(*predicted(alternating) < *predicted(smooth) / 3);
  CHECK(*predicted(smooth) == sim::run(smooth).settling_step);
  CHECK(*predicted(alternating) == sim::run(alternating).settling_step);
}

TEST_CASE("a common value that grows is named even though δ settles", "[analysis][prediction]") {
  // K9 at a = 0.15 > 1/8: the disagreement decays, the consensus mode's other roots lie outside
  const scene::Model m = scene::load_default({"physics.enabled=false", "gain.mode=constant", "gain.value=0.15",
                                              "network.topology=\"complete\"", "network.agents=9", "network.delay=5",
                                              "steps=20000"});
  const auto p = analysis::predict_settling(linear_of(m), 0.15, m.consensus.initial(), 1, sim::threshold(m));
  CHECK(p.common_growth > 1.0);
  CHECK_THAT(p.note, Catch::Contains("diverge together"));
  CHECK(sim::run(m).verdict == metrics::Verdict::diverged);
}

TEST_CASE("the neighbor model's stability limit: ρ = 1 there, below it stable, above it not", "[analysis]") {
  const scene::Model m = scene::load_default({"physics.enabled=false", "network.topology=\"random\"",
                                              "network.agents=10", "network.p=0.4", "network.delay=15"});
  const analysis::LinearModel lm = linear_of(m);
  const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
  const auto critical = analysis::critical_gain(lm, s, 0.05).gain;
  REQUIRE(critical);
  CHECK(analysis::spectral_radius(lm, s, *critical * 0.999).rho < 1.0);
  CHECK(analysis::spectral_radius(lm, s, *critical * 1.001).rho > 1.0);
  CHECK(analysis::spectral_radius(lm, s, *critical).rho == Approx(1.0).epsilon(1e-6));
  // at d = 0 on a ring it is 2 / λ_max
  const scene::Model ring = scene::load_default({"physics.enabled=false", "network.delay=0"});
  const analysis::Spectrum rs = analysis::laplacian_spectrum(ring.consensus.graph());
  CHECK(*analysis::critical_gain(linear_of(ring), rs, 0.1).gain == Approx(2.0 / rs.lambda_max).epsilon(1e-9));
}

TEST_CASE("the radius tracker's continuation gives the dense ρ along a row of gains", "[analysis][tracker]") {
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"network.delay=30"},  // the ring: modes
        std::vector<std::string>{"network.topology=\"random\"", "network.agents=10", "network.p=0.4",
                                 "network.delay=12"},  // irregular: det P(z)
        std::vector<std::string>{"network.topology=\"random\"", "network.agents=8", "network.p=0.5",
                                 "network.delay_min=2", "network.delay_max=9"},  // per-link delays
        std::vector<std::string>{"network.topology=\"star\"", "network.agents=7", "network.model=\"full\"",
                                 "network.delay=6"}}) {  // the full law on an irregular graph: modes
    std::vector<std::string> all = sets;
    all.push_back("physics.enabled=false");
    const scene::Model m = scene::load_default(all);
    const analysis::LinearModel lm = linear_of(m);
    const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
    analysis::RadiusTracker tracker(lm, s);
    for (int i = 1; i <= 12; ++i) {
      const double a = 0.03 * i;
      INFO(sets[0] << " a = " << a);
      CHECK(tracker.at(a).rho == Approx(analysis::spectral_radius(lm, s, a).rho).epsilon(1e-9));
    }
  }
}

TEST_CASE("the radius tracker gives the dense ρ along every row of a stability map, from its first gains on", "[analysis][tracker]") {
  // the map of `vipro analyze scenes/paper/04-constant-d50.toml --map gain=0.01:0.2:40 --map
  // delay=0:70:36`: its row d = 20 once went from a = 0.01 to 0.0149 onto a root that was none
  // (ρ = 1.0101 where the dense ρ is 0.9889)
  const scene::Model m = scene::load_default({"physics.enabled=false", "gain.mode=\"constant\""});
  const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
  for (std::int32_t d = 0; d <= 70; d += 2) {
    analysis::LinearModel lm = linear_of(m);
    lm.delay = d;
    analysis::RadiusTracker tracker(lm, s);
    for (int i = 0; i < 40; ++i) {
      const double a = 0.01 + (0.2 - 0.01) * i / 39;
      INFO("d = " << d << ", a = " << a);
      CHECK(tracker.at(a).rho == Approx(analysis::spectral_radius(lm, s, a).rho).epsilon(1e-9));
    }
  }
}
