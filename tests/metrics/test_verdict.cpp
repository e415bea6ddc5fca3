#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "vipro/metrics/verdict.hpp"

using namespace vipro::metrics;

namespace {

// the envelope of a δ sequence (k = 0 .. size - 1)
Envelope envelope_of(const std::vector<double>& deltas, std::int32_t depth) {
  Envelope e(static_cast<std::int64_t>(deltas.size()) - 1, depth);
  for (std::size_t k = 0; k < deltas.size(); ++k) e.observe(static_cast<std::int64_t>(k), deltas[k]);
  return e;
}

std::vector<double> geometric(double start, double rate, int n, double oscillation = 0.0) {
  std::vector<double> out;
  for (int k = 0; k < n; ++k)
    out.push_back(start * std::pow(rate, k) * (1.0 + oscillation * std::cos(0.7 * k)));
  return out;
}

}  // namespace

TEST_CASE("the envelope's window spans the delay and a quarter of the run, within the run", "[metrics][verdict]") {
  CHECK(Envelope(999, 10).window() == 250);   // a quarter of 1000 rows
  CHECK(Envelope(999, 200).window() == 402);  // 2 (H + 1)
  CHECK(Envelope(803, 200).window() == 402);  // two windows fill the run exactly
  CHECK(Envelope(99, 200).window() == 0);     // shorter than 4(H + 1): still in the transient, no rate
  CHECK_FALSE(Envelope(0, 0).growth_rate());  // one row: nothing measured
}

TEST_CASE("the growth rate is measured through an oscillation", "[metrics][verdict]") {
  const auto grows = envelope_of(geometric(1.0, 1.001, 4000, 0.5), 5);
  REQUIRE(grows.growth_rate());
  CHECK(*grows.growth_rate() == Approx(1.001).epsilon(1e-4));
  const auto decays = envelope_of(geometric(1.0, 0.995, 4000, 0.9), 5);
  CHECK(*decays.growth_rate() == Approx(0.995).epsilon(1e-4));
}

TEST_CASE("verdicts: the precedence of failure over success", "[metrics][verdict]") {
  VerdictInputs in{.initial_disagreement = 1.0, .final_disagreement = 1e-4, .scale = 1.0, .early = 1e-4, .late = 1e-4};
  in.diverged = true;
  CHECK(classify(in) == Verdict::diverged);
  in.diverged = false;
  in.settled = in.first_hit = true;
  CHECK(classify(in) == Verdict::settled);
  in.late = 2e-4;  // below τ, but growing: unstable, not settled
  CHECK(classify(in) == Verdict::unstable);
  in.early = in.late = 1e-14;  // round-off wobbling at the floor is not growth
  in.late = 1.5e-14;
  CHECK(classify(in) == Verdict::settled);
  in = {.first_hit = true, .initial_disagreement = 1.0, .final_disagreement = 0.5, .scale = 1.0, .early = 0.6, .late = 0.5};
  CHECK(classify(in) == Verdict::oscillating);
  in.first_hit = false;
  CHECK(classify(in) == Verdict::contracting);
  in.early = in.late = 0.5;
  CHECK(classify(in) == Verdict::stalled);
  in.final_disagreement = 1.5;  // ends above δ(0)
  CHECK(classify(in) == Verdict::unstable);
}

TEST_CASE("verdict names read back", "[metrics][verdict]") {
  for (Verdict v : {Verdict::settled, Verdict::oscillating, Verdict::contracting, Verdict::stalled, Verdict::unstable,
                    Verdict::diverged})
    CHECK(parse_verdict(to_string(v)) == v);
  CHECK_FALSE(parse_verdict("converged"));
}

TEST_CASE("a robot far from a target that stays put, and not coming closer, is stuck", "[metrics][verdict]") {
  ArrivalTracker t(3, 0.01, 2.0);
  for (int k = 0; k <= 100; ++k) {
    const double time = 0.05 * k;
    t.observe(0, time, 1.0 - std::min(1.0, 0.02 * k), 0.0, 0.0, 0.0);  // arrives at step 50
    t.observe(1, time, 0.5, 0.0, 0.0, 0.0);                             // jammed 0.5 m away
    t.observe(2, time, 0.0, 0.0, 0.3 + 0.01 * k, 0.0);                  // its target runs away from it
  }
  CHECK(t.not_at_target() == std::vector<std::int32_t>{1, 2});
  CHECK(t.stuck() == std::vector<std::int32_t>{1});  // robot 2's target moves: it is not stuck
  CHECK(physical_verdict(t) == PhysicalVerdict::stuck);
  CHECK(t.distance()[1] == Approx(0.5));
}

TEST_CASE("a robot stuck for a while that then arrives is one stuck episode, not stuck at the end",
          "[metrics][verdict]") {
  ArrivalTracker t(2, 0.01, 2.0);
  for (int k = 0; k <= 300; ++k) {
    const double time = 0.05 * k;
    // jammed 0.5 m away for 5 s (stuck from 2 s on), then it drives in by 10 s and stays
    const double x = k < 100 ? 0.5 : std::max(0.0, 0.5 - 0.005 * (k - 100));
    t.observe(0, time, x, 0.0, 0.0, 0.0);
    t.observe(1, time, 0.0, 0.0, 0.0, 0.0);  // at its target throughout
  }
  CHECK(t.stuck().empty());
  CHECK(t.stuck_episodes() == 1);
  CHECK(physical_verdict(t) == PhysicalVerdict::settled);
  CHECK(to_string(PhysicalVerdict::stuck) == "stuck at the end");
}

TEST_CASE("a robot still approaching is not stuck, only not at its target", "[metrics][verdict]") {
  ArrivalTracker t(1, 0.01, 2.0);
  for (int k = 0; k <= 100; ++k) t.observe(0, 0.05 * k, 2.0 - 0.01 * k, 0.0, 0.0, 0.0);
  CHECK(t.stuck().empty());
  CHECK(physical_verdict(t) == PhysicalVerdict::not_at_target);
  ArrivalTracker home(1, 0.01, 2.0);
  home.observe(0, 0.0, 0.005, 0.0, 0.0, 0.0);
  CHECK(physical_verdict(home) == PhysicalVerdict::settled);
}

TEST_CASE("a robot its sensors put at its target is off it by their error, not stuck", "[metrics][verdict]") {
  // noisy feedback: the controller drives the measured pose to the target; the true pose stays
  // 3 cm off (the odometry's drift), no closer for 5 s
  ArrivalTracker t(2, 0.01, 2.0);
  for (int k = 0; k <= 100; ++k) {
    t.observe(0, 0.05 * k, 0.03, 0.0, 0.0, 0.0, 0.004);  // sensed at the target
    t.observe(1, 0.05 * k, 0.03, 0.0, 0.0, 0.0, 0.03);   // sensed off it too: jammed
  }
  CHECK(t.not_at_target() == std::vector<std::int32_t>{0, 1});
  CHECK(t.stuck() == std::vector<std::int32_t>{1});
  CHECK(t.stuck_episodes() == 1);
  ArrivalTracker alone(1, 0.01, 2.0);
  for (int k = 0; k <= 100; ++k) alone.observe(0, 0.05 * k, 0.03, 0.0, 0.0, 0.0, 0.004);
  CHECK(physical_verdict(alone) == PhysicalVerdict::not_at_target);
  // jammed 0.307 m from its target against a band of 0.3 m, its sensors noisy: readings on both
  // sides of the band, the last one inside it, their mean outside: stuck, whatever the last draw
  ArrivalTracker jammed(1, 0.3, 2.0);
  for (int k = 0; k <= 100; ++k) jammed.observe(0, 0.05 * k, 0.307, 0.0, 0.0, 0.0, k % 2 == 0 ? 0.217 : 0.397);
  CHECK(jammed.stuck() == std::vector<std::int32_t>{0});
}

TEST_CASE("a run too short to measure its envelope is judged by δ(K) against δ(0)", "[metrics][verdict]") {
  VerdictInputs in{.initial_disagreement = 1.0, .final_disagreement = 0.5, .scale = 1.0, .early = 0.1, .late = 0.5,
                   .measured = false};
  CHECK(classify(in) == Verdict::contracting);  // the window maxima are not compared
  in.final_disagreement = 1.0;
  CHECK(classify(in) == Verdict::stalled);
  in.final_disagreement = 1.5;
  CHECK(classify(in) == Verdict::unstable);
}

TEST_CASE("verdicts on an irregular run: a wandering envelope is not growth, a doubling one is", "[metrics][verdict]") {
  // a radio ring split in two: δ held at the groups' distance, nudged as links come and go
  VerdictInputs in{.initial_disagreement = 1.0, .final_disagreement = 0.5, .scale = 1.0, .early = 0.5, .late = 0.500025};
  CHECK(classify(in) == Verdict::unstable);  // a fixed network: any growth beyond round-off is a mode
  in.irregular = true;
  CHECK(classify(in) == Verdict::stalled);
  in.late = 1.2, in.final_disagreement = 0.9;  // more than twice: a growing mode, links or not
  CHECK(classify(in) == Verdict::unstable);
}
