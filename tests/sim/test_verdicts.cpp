// The verdicts of measured runs: contracting, oscillating, diverged, settled, unstable; and the
// physical verdict of robots that cannot all arrive.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "vipro/sim/simulation.hpp"

using namespace vipro;

TEST_CASE("verdicts of measured runs: contracting, oscillating, diverged, settled", "[sim][verdict]") {
  // the paper's constant gain at d = 70: still decaying after 2000 steps, never below τ
  const metrics::Summary slow = sim::run(scene::load_default({"physics.enabled=false", "network.delay=70", "gain.mode=constant"}));
  CHECK(slow.verdict == metrics::Verdict::contracting);
  REQUIRE(slow.growth_rate);
  CHECK(*slow.growth_rate < 1.0);
  CHECK(slow.growth_window >= 2 * (70 + 1));
  // the adaptive gain at d = 70: below τ at times, above it at the end
  const metrics::Summary osc = sim::run(
      scene::load_default({"physics.enabled=false", "network.delay=70", "gain.mode=adaptive"}));
  CHECK(osc.converged());
  CHECK_FALSE(osc.settled());
  CHECK(osc.verdict == metrics::Verdict::oscillating);
  const metrics::Summary gone = sim::run(scene::load_default(
      {"physics.enabled=false", "network.model=full", "gain.mode=constant", "gain.value=0.5", "steps=20000"}));
  CHECK(gone.verdict == metrics::Verdict::diverged);
  CHECK_FALSE(gone.growth_rate);
  const metrics::Summary fine = sim::run(scene::load_default({"physics.enabled=false", "network.delay=0"}));
  CHECK(fine.verdict == metrics::Verdict::settled);
}

TEST_CASE("an unstable run is not called settled, and fails unless expected", "[sim][verdict]") {
  // a path of three at a gain past 2/λ_max: one mode grows by 1.1 per step from 1e-6, below τ
  const std::string text = R"(steps = 60
[network]
agents = 3
topology = "path"
delay = 0
[initial]
values = [1.000001, -0.000002, -0.999999]
[gain]
mode = "constant"
value = 0.7
[convergence]
reference = "spread"
[physics]
enabled = false
)";
  const scene::Model m = scene::load_string(text, "grows.toml");
  const metrics::Summary s = sim::run(m);
  CHECK(s.settled());  // δ <= τ from step 6 to the end ...
  CHECK(s.verdict == metrics::Verdict::unstable);  // ... while it grows
  CHECK(*s.growth_rate == Approx(1.1).epsilon(1e-3));
  CHECK_FALSE(metrics::judge(m.expect, s).pass);
  const scene::Model expected = scene::load_string(text + "[expect]\nverdict = \"unstable\"\n", "grows.toml");
  CHECK(metrics::judge(expected.expect, sim::run(expected)).pass);
}

TEST_CASE("two robots sent to one spot: one is stuck, and the physics says so", "[sim][verdict][physics]") {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/plane-rendezvous.toml",
                                          {"network.agents=2", "network.topology=\"path\"", "robots.formation=\"custom\"",
                                           "robots.offsets=[[0.0, 0.0], [0.05, 0.0]]", "steps=800"});
  const metrics::Summary s = sim::run(m);
  CHECK(s.verdict == metrics::Verdict::settled);  // the consensus agrees ...
  REQUIRE(s.physics);
  CHECK(s.physics->verdict == metrics::PhysicalVerdict::stuck);  // ... the robots cannot both get there
  CHECK_FALSE(s.physics->stuck.empty());
  for (std::int32_t i : s.physics->stuck) CHECK(s.physics->final_distance[static_cast<std::size_t>(i)] > m.robots.at_target());
}
