// sim::Radio::only_receivers, the hook the split disk run gives each MPI rank's radio
// (src/distributed/disk_run.hpp): the pairs it lists are exactly the whole radio's pairs whose
// receiver is in the range, in the same order, at every step, across the Verlet list's rebuilds.
#include <catch2/catch.hpp>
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

TEST_CASE("radio only_receivers: the whole radio's pairs of those receivers, in order, at every step", "[sim][radio]") {
  const scene::Model m = scene::load_string(spread, "receivers.toml", {});
  sim::Radio whole(m, nullptr);
  core::ConsensusState state(m.consensus, {.gate = &whole});
  struct Range {
    std::int32_t begin, end;
  };
  const Range ranges[] = {{0, 13}, {13, 27}, {27, 40}, {0, 40}, {5, 6}, {39, 40}};
  std::vector<sim::Radio> parts;
  for (const Range& r : ranges) {
    parts.emplace_back(m, nullptr);
    parts.back().only_receivers(r.begin, r.end);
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
        if (p.to >= ranges[q].begin && p.to < ranges[q].end) expected.push_back(p);
      REQUIRE(mine.size() == expected.size());
      for (std::size_t e = 0; e < mine.size(); ++e) REQUIRE(same(mine[e], expected[e]));
    }
    core::step(m.consensus, state);
  }
  CHECK(carried > 0);
  CHECK(blocked > 0);  // the wall and the fading cut some pairs in range
}
