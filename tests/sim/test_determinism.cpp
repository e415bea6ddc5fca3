// The same scene gives the same trajectory, bit for bit: fixed hashes of the paper's run, and the
// paper's table of first-hit and settled steps.
#include <catch2/catch.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trajectory_hash.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;
using test::TrajectoryHash;

TEST_CASE("the paper's default run has a fixed trajectory hash", "[sim][determinism]") {
  for (const char* physics : {"physics.enabled=false", "physics.enabled=true"}) {
    const scene::Model m = scene::load_default({physics});
    TrajectoryHash h;
    sim::StepObserver* obs[] = {&h};
    const metrics::Summary s = sim::run(m, obs);
    CHECK(s.convergence_step == 800);
    CHECK(s.settling_step == 1419);
    // Changing this number means every published result of vipro changes: do it only on purpose.
    // (The same with and without robots: reference coupling leaves the consensus alone.)
    CHECK(h.hash == 0xfc316038cc5e46f2ull);
  }
}

TEST_CASE("the robots of the paper's default run have a fixed trajectory hash", "[sim][determinism][physics]") {
  const scene::Model m = scene::load_default();
  std::uint64_t first = 0;
  for (int run = 0; run < 2; ++run) {
    TrajectoryHash h;
    h.robots = true;
    sim::StepObserver* obs[] = {&h};
    sim::run(m, obs);
    if (run == 0) first = h.hash;
    CHECK(h.hash == first);  // bit-identical over two runs in one process
  }
  // Box2D 2.4.1 from Debian 12 on x86-64; a different Box2D build may legitimately change it.
  CHECK(first == 0x15b07adc6def23aeull);
}

TEST_CASE("the paper's table: first-hit and settled for the eight runs", "[sim]") {
  struct Case { const char* mode; int d; std::optional<std::int64_t> hit, settled; };
  const Case cases[] = {{"constant", 0, 58, 58},     {"constant", 10, 250, 381},
                        {"constant", 20, 890, 1816}, {"constant", 50, {}, {}},
                        {"constant", 70, {}, {}},    {"adaptive", 20, 463, 463},
                        {"adaptive", 50, 800, 1419}, {"adaptive", 70, 1117, {}}};
  for (const Case& c : cases) {
    const std::vector<std::string> sets{std::string("gain.mode=") + c.mode,
                                        "network.delay=" + std::to_string(c.d)};
    const metrics::Summary s = sim::run(scene::load_default(sets));
    INFO(c.mode << " d = " << c.d);
    CHECK(s.convergence_step == c.hit);
    CHECK(s.settling_step == c.settled);
    CHECK(s.drift < 1e-14);  // the ring is regular: the mean is kept
  }
}
