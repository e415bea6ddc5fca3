// StepView::live: what the run measured, passed to the observers once a step. Checked against the
// same numbers computed here from the view's own rows, and against the run's summary at the end.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

// recomputes, from each row, what StepView::live says, and keeps the last row's live numbers
class LiveCheck final : public sim::StepObserver {
 public:
  explicit LiveCheck(const scene::Model& m) : model_(m), delta_(sim::threshold(m)) {}

  void on_step(const sim::StepView& v) override {
    const std::int64_t k = v.consensus.step();
    delta_.observe(k, v.consensus.disagreement());
    REQUIRE(v.live.agreement != nullptr);
    if (v.live.agreement->first_hit() != delta_.first_hit() || v.live.agreement->settled() != delta_.settled())
      ++agreement_mismatches;
    last_first_hit = v.live.agreement->first_hit();
    if (v.robots.empty()) {
      if (v.live.arrival || !v.live.tracking.empty() || !v.live.positions.empty()) ++robot_mismatches;
      return;
    }
    const std::int32_t n = model_.consensus.agents(), dims = model_.consensus.dimensions();
    std::vector<double> positions(static_cast<std::size_t>(n) * static_cast<std::size_t>(dims));
    for (std::int32_t i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const physics::RobotSample& r = v.robots[u];
      double x = 0.0, y = 0.0;
      v.targets->to_state(i, r.pose, x, y);
      positions[u] = x;
      if (dims == 2) positions[u + static_cast<std::size_t>(n)] = y;
      if (v.live.tracking.size() != v.robots.size() ||
          v.live.tracking[u] != std::hypot(r.pose.x - r.target.x, r.pose.y - r.target.y))
        ++robot_mismatches;
    }
    if (!std::equal(positions.begin(), positions.end(), v.live.positions.begin(), v.live.positions.end()) ||
        v.live.physical_disagreement != core::disagreement(positions, n, dims) || v.live.arrival == nullptr)
      ++robot_mismatches;
    ++robot_rows;
    last_spread = v.live.physical_disagreement;
    if (v.live.arrival) last_stuck = v.live.arrival->stuck();
  }

  int agreement_mismatches = 0, robot_mismatches = 0, robot_rows = 0;
  std::optional<std::int64_t> last_first_hit;
  double last_spread = -1.0;
  std::vector<std::int32_t> last_stuck;

 private:
  const scene::Model& model_;
  metrics::Tracker delta_;
};

}  // namespace

TEST_CASE("the live metrics are the run's: agreement, the robots' positions, spread, tracking and arrival",
          "[sim][live]") {
  // two robots sent to one spot: one gets stuck, so the arrival tracker has something to say
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/plane-rendezvous.toml",
                                          {"network.agents=2", "network.topology=\"path\"", "robots.formation=\"custom\"",
                                           "robots.offsets=[[0.0, 0.0], [0.05, 0.0]]", "steps=800"});
  LiveCheck check(m);
  sim::StepObserver* obs[] = {&check};
  const metrics::Summary s = sim::run(m, obs);
  CHECK(check.agreement_mismatches == 0);
  CHECK(check.robot_mismatches == 0);
  CHECK(check.robot_rows == 801);
  CHECK(check.last_first_hit == s.convergence_step);
  REQUIRE(s.physics);
  CHECK(check.last_spread == s.physics->final_disagreement);
  CHECK_FALSE(check.last_stuck.empty());
  CHECK(check.last_stuck == s.physics->stuck);
}

// with a leader the Stepper keeps a second tracker, of δ, besides the one of the tracking error
TEST_CASE("with a leader the live agreement is still δ's", "[sim][live]") {
  // the paper's ring led by agent 0 to a constant reference away from the agents' mean
  const scene::Model m = scene::load_default({"protocol.leader=0", "protocol.reference.value=4.0", "physics.enabled=false",
                                              "gain.mode=constant", "network.delay=0"});
  LiveCheck check(m);
  sim::StepObserver* obs[] = {&check};
  sim::run(m, obs);
  CHECK(check.agreement_mismatches == 0);
  CHECK(check.robot_mismatches == 0);
  CHECK(check.last_first_hit);  // the run agrees: the comparison above saw a first hit and a settling
}
