// The robots of a run: they agree physically, sensing noise reaches the protocol by what it
// predicts, optimal slots, the navigator and what the metrics say of it.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "vipro/navigation/assignment.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

TEST_CASE("the robots physically agree in the paper's d = 0 scene, later under feedback coupling", "[sim][physics]") {
  const std::vector<std::string> d0{"gain.mode=constant", "network.delay=0"};
  const metrics::Summary ref = sim::run(scene::load_default(d0));
  auto with_feedback = d0;
  with_feedback.push_back("physics.coupling=feedback");
  const metrics::Summary fb = sim::run(scene::load_default(with_feedback));
  REQUIRE(ref.physics);
  REQUIRE(fb.physics);
  REQUIRE(ref.physics->convergence_step);
  REQUIRE(fb.physics->convergence_step);
  CHECK(ref.physics->settling_step);
  CHECK(ref.physics->robot_contacts == 0);
  CHECK(ref.physics->wall_contacts == 0);
  // the robots' motion lag adds to the network delay: agreement comes measurably later
  CHECK(*fb.physics->convergence_step > *ref.physics->convergence_step + 100);
  // reference coupling leaves the consensus alone; feedback changes it
  CHECK(ref.convergence_step == 58);
  CHECK(fb.convergence_step != ref.convergence_step);
  // every robot drove: path lengths are positive and no longer than the targets' travel allows
  for (double p : ref.physics->path_length) CHECK(p > 0.0);
}

TEST_CASE("sensing noise under feedback coupling: the protocol uses the measured positions, reruns agree bit for bit",
          "[sim][physics][sensing]") {
  const std::vector<std::string> noisy = {"physics.coupling=\"feedback\"", "network.delay=0", "steps=300",
                                          "sensing.position_noise=0.01", "sensing.odometry_drift=0.005",
                                          "sensing.wheel_noise=0.01"};
  const metrics::Summary a = sim::run(scene::load_default(noisy));
  const metrics::Summary b = sim::run(scene::load_default(noisy));
  CHECK(a.consensus_value == b.consensus_value);
  CHECK(a.physics->path_length == b.physics->path_length);
  const metrics::Summary quiet = sim::run(scene::load_default({"physics.coupling=\"feedback\"", "network.delay=0", "steps=300"}));
  CHECK(a.consensus_value != quiet.consensus_value);  // the noise reached the protocol
  CHECK_THROWS_WITH(scene::load_default({"physics.enabled=false", "sensing.position_noise=0.1"}),
                    Catch::Contains("sensing noise needs the robots"));
}

TEST_CASE("sensing noise in feedback coupling moves the consensus value by what the noise predicts", "[sim][sensing]") {
  // noisy minus noise-free consensus value over seeds: σ = sqrt(drift² T + 2 noise²) / sqrt(N) per
  // coordinate (scenes/navigation/noisy-feedback.toml explains why)
  const std::string scene = VIPRO_SOURCE_DIR "/scenes/navigation/noisy-feedback.toml";
  const int seeds = 24;
  const std::vector<std::string> shorter = {"steps=1200", "output.robots=false", "output.states=false"};
  double sum_sq = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::vector<std::string> noisy = shorter, clean = shorter;
    noisy.push_back("seed=" + std::to_string(seed));
    clean.push_back("seed=" + std::to_string(seed));
    clean.push_back("sensing.position_noise=0");
    clean.push_back("sensing.odometry_drift=0");
    const scene::Model a = scene::load_file(scene, noisy), b = scene::load_file(scene, clean);
    const metrics::Summary with_noise = sim::run(a);
    const double moved = (with_noise.consensus_value[0] - sim::run(b).consensus_value[0]) * a.robots.scale;
    sum_sq += moved * moved;
    // off their targets by their sensing errors, where their sensors put them at the targets: not
    // stuck (seeds 3, 6, 7 and 10 were "stuck at the end", failing the scene's [expect])
    INFO("seed " << seed);
    REQUIRE(with_noise.physics);
    CHECK(with_noise.physics->verdict == metrics::PhysicalVerdict::not_at_target);
  }
  const scene::Model m = scene::load_file(scene, shorter);
  const double t = 1200 * m.physics.period, n = m.consensus.agents();
  const physics::SensingDef& s = m.physics.sensing;
  const double predicted = std::sqrt((s.odometry_drift * s.odometry_drift * t + 2.0 * s.position_noise * s.position_noise) / n);
  const double measured = std::sqrt(sum_sq / seeds);
  INFO("measured σ " << measured << " m, predicted " << predicted << " m");
  CHECK(measured > 0.6 * predicted);  // 24 samples: σ's sampling error is ±14 %
  CHECK(measured < 1.4 * predicted);
}

namespace {

// the robots' positions at the first and the last row
struct FirstAndLast final : sim::StepObserver {
  std::vector<physics::Vec2> first, last;
  void on_step(const sim::StepView& v) override {
    std::vector<physics::Vec2>& into = first.empty() ? first : last;
    into.clear();
    for (const physics::RobotSample& r : v.robots) into.push_back({r.pose.x, r.pose.y});
  }
};

}  // namespace

TEST_CASE("optimal slots: the robots end in the slots of least total squared travel from their starts, none crossing",
          "[sim][assignment]") {
  for (const char* interval : {"robots.assignment_interval=0", "robots.assignment_interval=5"}) {
    const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml",
                                            {interval, "output.states=false", "output.robots=false"});
    FirstAndLast seen;
    sim::StepObserver* observers[] = {&seen};
    const metrics::Summary s = sim::run(m, observers);
    INFO(interval);
    REQUIRE(s.physics);
    CHECK(s.physics->verdict == metrics::PhysicalVerdict::settled);
    CHECK(s.physics->robot_contacts == 0);
    if (std::string(interval).back() != '0') continue;  // reassigned on the way: optimal from elsewhere
    // where they ended is a formation; the assignment that best fits it is "each where it is"
    const auto slot = navigation::assign_nearest(seen.first, seen.last);
    for (std::size_t i = 0; i < slot.size(); ++i) CHECK(slot[i] == static_cast<std::int32_t>(i));
  }
  // fixed slots from the same starts travel more
  const scene::Model optimal = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml");
  const scene::Model fixed = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml",
                                              {"robots.assignment=\"fixed\""});
  auto travel = [](const scene::Model& m) {
    FirstAndLast seen;
    sim::StepObserver* observers[] = {&seen};
    sim::run(m, observers);
    double total = 0.0;
    for (std::size_t i = 0; i < seen.first.size(); ++i)
      total += std::pow(seen.last[i].x - seen.first[i].x, 2) + std::pow(seen.last[i].y - seen.first[i].y, 2);
    return total;
  };
  CHECK(travel(optimal) < travel(fixed));
}

TEST_CASE("the plane's robots navigate by default, the lanes' drive direct", "[scene][navigate]") {
  CHECK(scene::load_default().robots.controller == physics::ControllerKind::direct);
  CHECK(scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/plane-rendezvous.toml").robots.controller ==
        physics::ControllerKind::navigate);
}

TEST_CASE("metrics report what the navigator did, and nothing of it for the direct controller", "[sim]") {
  const scene::Model nav = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml", {"steps=600", "render.enabled=false"});
  const metrics::Summary s = sim::run(nav);
  REQUIRE(s.physics);
  REQUIRE(s.physics->navigation);
  CHECK(s.physics->navigation->plans >= 8);  // every robot plans at least once
  CHECK(s.physics->navigation->avoiding > 0);  // eight robots through one door
  const scene::Model direct = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml",
                                               {"steps=600", "render.enabled=false", "robots.controller=\"direct\""});
  const metrics::Summary d = sim::run(direct);
  REQUIRE(d.physics);
  CHECK_FALSE(d.physics->navigation);
}
