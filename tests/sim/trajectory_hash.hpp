#pragma once
// FNV-1a over the bytes of every state of a run, as Box2D's determinism test hashes a trajectory
#include <cstddef>
#include <cstdint>

#include "vipro/sim/simulation.hpp"

namespace vipro::test {

class TrajectoryHash final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView& view) override {
    const core::ConsensusState& s = view.consensus;
    if (robots)
      for (const physics::RobotSample& r : view.robots)
        for (double x : {r.pose.x, r.pose.y, r.pose.theta, r.v, r.omega}) mix(&x, sizeof x);
    for (std::int32_t c = 0; c < 2 && c < static_cast<std::int32_t>(dims); ++c)
      for (double v : s.x(c)) mix(&v, sizeof v);
    const double g = s.gain(), d = s.disagreement();
    mix(&g, sizeof g);
    mix(&d, sizeof d);
  }
  std::uint64_t hash = 1469598103934665603ull;
  std::size_t dims = 1;
  bool robots = false;  // mix the robots' poses and speeds too

 private:
  void mix(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
  }
};

}  // namespace vipro::test
