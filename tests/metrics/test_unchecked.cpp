// A physical expectation in a run without robots cannot be checked, and a check that did not run
// is no pass (docs/scenes.md, "[expect] with the physics off").
#include <catch2/catch.hpp>

#include "vipro/metrics/metrics.hpp"

using namespace vipro::metrics;

namespace {
Summary settled_without_robots() {
  Summary s;
  s.verdict = Verdict::settled;
  s.final_disagreement = 1e-6;
  return s;  // no physics: s.physics is empty
}
}  // namespace

TEST_CASE("physical expectations without robots are not checked, once, and the run does not pass", "[metrics][expect]") {
  ExpectDef e;
  e.final_disagreement_below = 1e-3;
  e.all_arrived = true;
  e.max_robot_contacts = 0;
  const Judgement j = judge(e, settled_without_robots());
  REQUIRE(j.checks.size() == 2);
  CHECK(j.checks[0].checked);
  CHECK(j.checks[0].pass);
  const Check& physical = j.checks[1];
  CHECK_FALSE(physical.checked);
  CHECK_FALSE(physical.pass);
  CHECK(physical.expected == "max_robot_contacts, all_arrived");
  CHECK(physical.actual == "not checked (physics off)");
  CHECK(j.unchecked);
  CHECK_FALSE(j.failed);
  CHECK_FALSE(j.pass);

  ExpectDef consensus_only;  // the same run judged on what it can check passes
  consensus_only.final_disagreement_below = 1e-3;
  CHECK(judge(consensus_only, settled_without_robots()).pass);

  e.final_disagreement_below = 1e-9;  // and a check that ran and did not hold still fails it
  const Judgement both = judge(e, settled_without_robots());
  CHECK(both.failed);
  CHECK(both.unchecked);
  CHECK_FALSE(both.pass);
}
