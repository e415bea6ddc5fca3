// What a run reports about how it ended: robots of a run cut short are not at their targets, the
// 2-D drift is per coordinate, and the event trigger's saving is counted up to settling.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

scene::Model load(const std::string& text) { return scene::load_string(text, "s.toml", {}); }

}  // namespace

TEST_CASE("a run that diverges reports its robots as not at target, and why it ended", "[sim]") {
  // the complete graph of 32 with the default adaptive gain: a_max · 31 = 3.7, so the consensus
  // diverges; the robots are held on their own starting points, where they stay
  const scene::Model m = load("steps = 3000\n[network]\nagents = 32\ntopology = \"complete\"\ndelay = 0\n"
                              "[render]\nenabled = false\n");
  sim::Stepper run(m);
  for (std::int32_t i = 0; i < m.consensus.agents(); ++i) {
    const physics::Pose p = run.robots()[static_cast<std::size_t>(i)].pose;
    run.hold_target(i, physics::Vec2{p.x, p.y});
  }
  while (run.advance()) {
  }
  const metrics::Summary s = run.finish();
  REQUIRE(s.diverged);
  CHECK(s.end == metrics::RunEnd::diverged);
  CHECK(s.steps_run < m.steps);
  REQUIRE(s.physics);
  CHECK(s.physics->verdict == metrics::PhysicalVerdict::not_at_target);
  CHECK(s.physics->not_at_target.size() == 32);
  const std::string json = io::metrics_json(m, s, {});
  CHECK_THAT(json, Catch::Contains("\"ended\": \"diverged\""));
  CHECK_THAT(json, Catch::Contains("\"verdict\": \"not at target\""));
  // and the judgement fails it unless the scene expects the divergence
  CHECK_FALSE(metrics::judge(m.expect, s).pass);
  metrics::ExpectDef expected;
  expected.diverged = true;
  CHECK(metrics::judge(expected, s).pass);
}

TEST_CASE("a run that completes says nothing of its end, one stopped part-way says stopped", "[sim]") {
  const scene::Model m = load("steps = 300\n[network]\nagents = 6\ndelay = 5\n[physics]\nenabled = false\n");
  sim::Stepper run(m);
  for (int k = 0; k < 100; ++k) run.advance();
  CHECK(run.summary().end == metrics::RunEnd::stopped);
  CHECK_THAT(io::metrics_json(m, run.summary(), {}), Catch::Contains("\"ended\": \"stopped\""));
  while (run.advance()) {
  }
  const metrics::Summary s = run.finish();
  CHECK(s.end == metrics::RunEnd::completed);
  CHECK_THAT(io::metrics_json(m, s, {}), !Catch::Contains("\"ended\""));
}

TEST_CASE("in 2-D the drift is per coordinate", "[sim]") {
  const scene::Model m = load("steps = 400\n[network]\nagents = 6\ndelay = 3\ndimensions = 2\n[physics]\nenabled = false\n");
  const metrics::Summary s = sim::run(m);
  REQUIRE(s.coordinate_drift.size() == 2);
  for (std::size_t c = 0; c < 2; ++c)
    CHECK(s.coordinate_drift[c] == std::fabs(s.consensus_value[c] - s.initial_mean[c]));
  CHECK(s.drift == std::fmax(s.coordinate_drift[0], s.coordinate_drift[1]));
  CHECK_THAT(io::metrics_json(m, s, {}), Catch::Contains("\"drift\": ["));
}

TEST_CASE("events with c0 = c1 = 0 save nothing up to settling, whatever they save after", "[sim]") {
  // the periodic run bit for bit: every agent moves, and so broadcasts, at every step until it
  // agrees; after settling the states stop changing and the whole-run fraction rises with the run
  const scene::Model m = load("steps = 4000\n[network]\nagents = 6\ndelay = 0\n[gain]\nmode = \"constant\"\n"
                              "value = 0.2\n[protocol]\ntrigger = \"event\"\n[physics]\nenabled = false\n");
  const metrics::Summary s = sim::run(m);
  REQUIRE(s.settling_step);
  REQUIRE(s.trigger);
  REQUIRE(s.trigger->saved_until_settled);
  const std::int64_t links = m.consensus.graph().edge_count();
  CHECK(*s.trigger->messages_until_settled == (*s.settling_step + 1) * links);
  CHECK(*s.trigger->saved_until_settled == 0.0);
  CHECK(s.trigger->saved_fraction > 0.5);
}
