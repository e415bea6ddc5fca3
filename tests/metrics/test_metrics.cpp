#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "vipro/metrics/metrics.hpp"

using namespace vipro::metrics;

namespace {
Tracker feed(double tau, const std::vector<double>& deltas) {
  Tracker t(tau);
  for (std::size_t k = 0; k < deltas.size(); ++k) t.observe(static_cast<std::int64_t>(k), deltas[k]);
  return t;
}
}  // namespace

TEST_CASE("first-hit and settled differ when δ dips below τ and comes back", "[metrics]") {
  //                      k: 0    1    2    3    4    5    6
  const Tracker t = feed(1.0, {5.0, 3.0, 0.5, 2.0, 0.9, 0.2, 0.1});
  CHECK(t.first_hit() == 2);
  CHECK(t.settled() == 4);
}

TEST_CASE("no settling when the last step is above τ, first-hit ignores k = 0", "[metrics]") {
  const Tracker t = feed(1.0, {0.5, 2.0, 0.5, 3.0});
  CHECK(t.first_hit() == 2);
  CHECK_FALSE(t.settled());
  const Tracker below = feed(1.0, {0.5, 0.4});
  CHECK(below.first_hit() == 1);
  CHECK(below.settled() == 0);
  const Tracker nan = feed(1.0, {2.0, 0.5, NAN});
  CHECK_FALSE(nan.settled());
}

TEST_CASE("the threshold for each reference", "[metrics]") {
  ConvergenceDef d;
  d.tolerance = 0.001;
  CHECK(threshold(d, 0.9, 4.0) == Approx(0.0009));
  d.reference = Reference::spread;
  CHECK(threshold(d, 0.9, 4.0) == Approx(0.004));
  d.reference = Reference::absolute;
  CHECK(threshold(d, 0.9, 4.0) == 0.001);
}

TEST_CASE("expectations report what they expected and what they found", "[metrics]") {
  Summary s;
  s.convergence_step = 800;
  s.settling_step = 1419;
  s.final_disagreement = 1e-5;
  s.consensus_value = {0.92};
  s.drift = 1e-16;
  ExpectDef e;
  e.converged = true;
  e.within = 900;
  e.later_than = 700;
  e.settled = false;
  e.max_drift = 1e-12;
  e.consensus_value = 0.9;
  e.consensus_tolerance = 0.05;
  const auto checks = evaluate(e, s);
  REQUIRE(checks.size() == 6);
  for (const Check& c : checks) INFO(c.key << ": " << c.expected << " / " << c.actual);
  CHECK(checks[0].pass);
  CHECK(checks[1].pass);
  CHECK(checks[2].pass);
  CHECK_FALSE(checks[3].pass);  // it did settle
  CHECK(checks[3].actual == "settled 1419");
  CHECK(checks[4].pass);
  CHECK(checks[5].pass);
  e = ExpectDef{};
  e.within = 700;
  CHECK_FALSE(evaluate(e, s)[0].pass);
  s.convergence_step.reset();
  e.within.reset();
  e.converged = false;
  CHECK(evaluate(e, s)[0].pass);
}

TEST_CASE("min_lambda2_above never passes on a λ₂ that was not resolved", "[metrics]") {
  Summary s;
  s.network.emplace();
  s.network->connectivity = NetworkSummary::Connectivity{};
  s.network->connectivity->min_lambda2 = 0.5;
  ExpectDef e;
  e.min_lambda2_above = 0.1;
  REQUIRE(evaluate(e, s).size() == 1);
  CHECK(evaluate(e, s)[0].pass);
  s.network->connectivity->lambda2_unresolved = 2;  // two measurements gave no certain value
  CHECK_FALSE(evaluate(e, s)[0].pass);
  CHECK(evaluate(e, s)[0].actual == "λ₂ not resolved 2 times");
  s.network->connectivity->lambda2_unresolved = 0;
  s.network->connectivity->min_lambda2.reset();
  CHECK_FALSE(evaluate(e, s)[0].pass);
  CHECK(evaluate(e, s)[0].actual == "λ₂ not computed");
}
