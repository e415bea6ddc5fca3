// A disk's exchange runs once at step 0 whatever the gain: per-agent gains (local, age) made the
// constructor run the step-0 exchange twice, which on a disk sent step 0's messages twice and
// landed the first at once from a row before 0 (a segfault at any delay of 1 or more).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "../../src/sim/radio.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

std::string disk_scene(const std::string& gain, int delay) {
  return "steps = 30\nseed = 3\n[network]\nagents = 12\ntopology = \"disk\"\ndimensions = 2\ndelay = " +
         std::to_string(delay) + "\n[network.radio]\nrange = 1.2\n[initial]\nlow = -3.0\nhigh = 3.0\n[gain]\nmode = \"" + gain +
         "\"\n[physics]\nenabled = false\n[robots]\nscale = 0.25\nformation = \"none\"\n";
}

}  // namespace

TEST_CASE("a disk with per-agent gains sends step 0's messages once and steps on", "[sim][radio]") {
  for (const int delay : {0, 1, 3}) {
    const scene::Model constant = scene::load_string(disk_scene("constant", delay), "constant.toml", {});
    sim::Radio radio(constant, nullptr);
    const core::ConsensusState reference(constant.consensus, {.gate = &radio});
    REQUIRE(reference.messages_sent() > 0);
    for (const char* gain : {"local", "age"}) {
      INFO(gain << " gain, delay " << delay);
      const scene::Model m = scene::load_string(disk_scene(gain, delay), "gains.toml", {});
      sim::Radio gate(m, nullptr);
      core::ConsensusState state(m.consensus, {.gate = &gate});
      CHECK(state.messages_sent() == reference.messages_sent());  // the same pairs, sent once
      for (std::int64_t k = 0; k < m.steps; ++k) core::step(m.consensus, state);
      CHECK(state.finite());
      CHECK(std::isfinite(state.disagreement()));
    }
  }
}
