// sim::Radio::only_receivers and hear_only, the hooks the split disk run gives each MPI rank's radio
// (src/distributed/disk_run.hpp): the pairs it lists are exactly the whole radio's pairs whose
// receiver is in the set (and whose sender it hears), in the same order, at every step, across the
// Verlet list's rebuilds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "../../src/sim/radio.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

// 40 agents over a few of the radio's cells, drifting across them (the candidates are rebuilt many
// times), a wall in the middle, path loss with shadowing: some pairs in range are not carried
const std::string spread = R"(
name = "receivers"
seed = 9
steps = 120
[network]
agents = 40
topology = "disk"
dimensions = 2
delay = 2
[network.radio]
range = 2.0
line_of_sight = true
sensitivity_dbm = -48.0
shadowing_db = 3.0
[[obstacle]]
shape = "box"
center = [0.0, 0.0]
size = [0.2, 8.0]
[initial]
low = -20.0
high = 20.0
[gain]
mode = "constant"
value = 0.004
[physics]
enabled = false
[robots]
mapping = "plane"
scale = 0.25
formation = "none"
[render]
enabled = false
)";

bool same(const core::Reach& a, const core::Reach& b) { return a.to == b.to && a.from == b.from && a.carried == b.carried; }

}  // namespace

std::vector<std::int32_t> agents_where(std::int32_t n, bool (*keep)(std::int32_t)) {
  std::vector<std::int32_t> v;
  for (std::int32_t i = 0; i < n; ++i)
    if (keep(i)) v.push_back(i);
  return v;
}

TEST_CASE("radio only_receivers: the whole radio's pairs of those receivers, in order, at every step", "[sim][radio]") {
  const scene::Model m = scene::load_string(spread, "receivers.toml", {});
  const std::int32_t n = m.consensus.agents();
  sim::Radio whole(m, nullptr);
  core::ConsensusState state(m.consensus, {.gate = &whole});
  // index blocks, scattered sets (a disk's strips are any set of ids), everyone, one agent
  const std::vector<std::vector<std::int32_t>> sets = {
      agents_where(n, [](std::int32_t i) { return i < 13; }), agents_where(n, [](std::int32_t i) { return i % 2 == 0; }),
      agents_where(n, [](std::int32_t i) { return (i * 7) % 11 < 4; }), agents_where(n, [](std::int32_t) { return true; }),
      {5}, {39}};
  std::vector<sim::Radio> parts;
  for (const auto& set : sets) {
    parts.emplace_back(m, nullptr);
    parts.back().only_receivers(set);
  }
  std::vector<core::Reach> all, mine;
  std::int64_t carried = 0, blocked = 0;
  for (std::int64_t k = 0; k < m.steps; ++k) {
    whole.reach(k, state.history(), all);
    for (const core::Reach& p : all) (p.carried ? carried : blocked) += 1;
    for (std::size_t q = 0; q < parts.size(); ++q) {
      parts[q].reach(k, state.history(), mine);
      std::vector<core::Reach> expected;
      for (const core::Reach& p : all)
        if (std::binary_search(sets[q].begin(), sets[q].end(), p.to)) expected.push_back(p);
      REQUIRE(mine.size() == expected.size());
      for (std::size_t e = 0; e < mine.size(); ++e) REQUIRE(same(mine[e], expected[e]));
    }
    core::step(m.consensus, state);
  }
  CHECK(carried > 0);
  CHECK(blocked > 0);  // the wall and the fading cut some pairs in range
}

TEST_CASE("radio hear_only: the whole radio's pairs but those from the senders it is told not to hear", "[sim][radio]") {
  const scene::Model m = scene::load_string(spread, "heard.toml", {});
  const std::int32_t n = m.consensus.agents();
  sim::Radio whole(m, nullptr), part(m, nullptr);
  core::ConsensusState state(m.consensus, {.gate = &whole});
  std::vector<std::uint8_t> present(static_cast<std::size_t>(n), 1);
  part.hear_only(present.data());
  std::vector<core::Reach> all, mine;
  std::int64_t unheard = 0;
  for (std::int64_t k = 0; k < m.steps; ++k) {
    // a different set unheard at each step, as a split run's ghosts come and go
    for (std::int32_t i = 0; i < n; ++i) present[static_cast<std::size_t>(i)] = (i + k) % 3 == 0 ? 0 : 1;
    whole.reach(k, state.history(), all);
    part.reach(k, state.history(), mine);
    std::vector<core::Reach> expected;
    for (const core::Reach& p : all) {
      if (present[static_cast<std::size_t>(p.from)] != 0) expected.push_back(p);
      else ++unheard;
    }
    REQUIRE(mine.size() == expected.size());
    for (std::size_t e = 0; e < mine.size(); ++e) REQUIRE(same(mine[e], expected[e]));
    core::step(m.consensus, state);
  }
  CHECK(unheard > 0);
}
