// scene::memory_estimate: what the memory budget counts, one process or per rank of a split run
// (docs/distributed.md), against the formula written out here, and the fewest ranks it reports
// against the estimates of its neighbours.
#include <catch2/catch.hpp>

#include "vipro/core/history.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

constexpr double gib = 1024.0 * 1024.0 * 1024.0;

std::vector<std::string> ring_keys(std::int32_t agents, std::int32_t delay, double limit_gib) {
  return {"physics.enabled=false", "render.enabled=false", "output.states=false",
          "network.agents=" + std::to_string(agents), "network.delay=" + std::to_string(delay),
          "memory_limit_gib=" + std::to_string(limit_gib)};
}
// loaded as a split run over `ranks` (the budget per rank), so that a limit one process is above loads
scene::Model ring(std::int32_t agents, std::int32_t delay, double limit_gib, int ranks = 1) {
  return scene::load_default(ring_keys(agents, delay, limit_gib), scene::Purpose::run, ranks);
}

}  // namespace

TEST_CASE("memory_estimate: one process is the history, three copies of x(0) and 40 B a link") {
  const scene::MemoryEstimate e = scene::memory_estimate(ring(10000, 30, 16.0), 1);
  const double expected = static_cast<double>(core::History::bytes(10000, 1, 30, true)) + 3.0 * 10000 * 8 + 20000 * 40.0;
  CHECK(e.ranks == 1);
  CHECK(e.load_gib == 0.0);
  CHECK(e.rank_gib == Approx(expected / gib).epsilon(1e-12));
  CHECK(e.ranks_needed == 1);
}

TEST_CASE("memory_estimate: a rank loads the whole graph and x(0), then holds the largest block") {
  // 10001 agents over 3 ranks: blocks of 3333 and 3334; the estimate takes ⌈N / R⌉ = 3334
  const scene::MemoryEstimate e = scene::memory_estimate(ring(10001, 30, 16.0), 3);
  const double load = 3.0 * 10001 * 8 + 20002 * 40.0;
  const double run = static_cast<double>(core::History::bytes(3334, 1, 30, true)) + 3.0 * 3334 * 8 +
                     20002 * 40.0 * 3334.0 / 10001.0;
  CHECK(e.load_gib == Approx(load / gib).epsilon(1e-12));
  CHECK(e.run_gib == Approx(run / gib).epsilon(1e-12));
  CHECK(e.rank_gib == Approx(std::max(load, run) / gib).epsilon(1e-12));
}

TEST_CASE("memory_estimate: the fewest ranks within memory_limit_gib, and none when the load is above it") {
  const double limit = 0.001;
  const scene::Model m = ring(10000, 30, limit, 8);
  const int n = scene::memory_estimate(m, 1).ranks_needed;
  REQUIRE(n > 1);
  CHECK(scene::memory_estimate(m, n).rank_gib <= limit);
  CHECK(scene::memory_estimate(m, n - 1).rank_gib > limit);
  // the whole graph and x(0) alone (3 x 8 B + 2 x 40 B per ring agent) above the limit: refused
  // over any number of ranks, and the refusal says so
  const double below_load = 104.0 * 20000 * 0.9 / gib;
  CHECK_THROWS_WITH(scene::load_default(ring_keys(20000, 30, below_load), scene::Purpose::run, 64),
                    Catch::Contains("no number of MPI ranks fits it"));
}

TEST_CASE("memory_estimate: the loader's budget holds per rank") {
  const std::vector<std::string> sets = {"physics.enabled=false", "render.enabled=false", "output.states=false",
                                         "network.agents=10000", "network.delay=30", "memory_limit_gib=0.002"};
  CHECK_THROWS_WITH(scene::load_default(sets), Catch::Contains("or split it over 2 MPI ranks"));
  CHECK_NOTHROW(scene::load_default(sets, scene::Purpose::run, 2));
}

TEST_CASE("memory_estimate: a per-link network's windowed exchange is 120 B a link, whatever the window") {
  // measured 90-100 B of link state a link beside the graph's (docs/distributed.md); the window
  // term, which is the general exchange's calendar, made the estimate 1.5-2.8x the peak RSS
  auto per_link = [](const std::string& delays) {
    const scene::Model m = scene::load_default({"physics.enabled=false", "render.enabled=false", "output.states=false",
                                                "network.agents=10000", "network.delay_min=1", delays});
    const double history = static_cast<double>(core::History::bytes(10000, 1, m.consensus.history_depth(), true));
    return (scene::memory_estimate(m, 1).rank_gib * gib - history - 3.0 * 10000 * 8) / 20000.0;
  };
  CHECK(per_link("network.delay_max=8") == Approx(120.0));
  CHECK(per_link("network.delay_max=100") == Approx(120.0));
  // jitter: the general exchange, with a calendar of the window's steps
  const scene::Model jittered = scene::load_default({"physics.enabled=false", "render.enabled=false",
                                                     "output.states=false", "network.agents=10000", "network.delay=20",
                                                     "network.jitter=\"uniform\"", "network.jitter_max=20"});
  const std::int32_t h = jittered.consensus.history_depth();
  const double history = static_cast<double>(core::History::bytes(10000, 1, h, true));
  CHECK((scene::memory_estimate(jittered, 1).rank_gib * gib - history - 3.0 * 10000 * 8) / 20000.0 ==
        Approx(40.0 * (3.0 + (h + 1.0) / 10.0)));
}

TEST_CASE("memory_estimate: a split disk run holds every agent's history on every rank") {
  // src/distributed/disk_run: every rank keeps every agent's rows (the radio needs every position),
  // so ranks shrink only its share of the links, and a disk one process cannot hold no rank can
  const std::vector<std::string> sets = {"physics.enabled=false", "render.enabled=false", "output.states=false",
                                         "network.topology=disk", "network.radio.range=1.0",
                                         "network.dimensions=2", "network.agents=10000", "network.delay=30"};
  const scene::Model m = scene::load_default(sets, scene::Purpose::run, 1);
  const scene::MemoryEstimate one = scene::memory_estimate(m, 1), split = scene::memory_estimate(m, 4);
  const double history = static_cast<double>(core::History::bytes(10000, 2, 30, true));
  CHECK(split.run_gib * gib >= history);
  CHECK(split.run_gib == Approx(one.rank_gib).epsilon(1e-12));  // a disk's graph has no fixed links
  std::vector<std::string> tight = sets;
  tight.push_back("memory_limit_gib=" + std::to_string(0.5 * history / gib));
  CHECK_THROWS_WITH(scene::load_default(tight, scene::Purpose::run, 4),
                    Catch::Contains("keeps every agent's delay history on every rank"));
}

TEST_CASE("output_limit_gib counts the graph file a run writes") {
  // a ring of 10^5 (2*10^5 links): graph.csv about 4 MB, graph.graphml about 13 MB, above 0.002 GiB;
  // the rest of the run (metrics.json) is a few KiB
  std::vector<std::string> sets = {"physics.enabled=false", "render.enabled=false", "output.states=false",
                                   "network.agents=100000", "steps=2", "output_limit_gib=0.002"};
  CHECK_NOTHROW(scene::load_default(sets));  // "auto": a generated graph that large is not written
  sets.push_back("output.graph=true");
  CHECK_THROWS_WITH(scene::load_default(sets), Catch::Contains("most of it graph.csv"));
  sets.push_back("output.graph_format=\"graphml\"");
  CHECK_THROWS_WITH(scene::load_default(sets), Catch::Contains("most of it graph.graphml"));
  CHECK_NOTHROW(scene::load_default(sets, scene::Purpose::no_files));  // check and sweep write none of it
}

TEST_CASE("output_limit_gib counts a disk radio's messages.csv: every pair, every step, at most") {
  // 12 agents: 132 ordered pairs x 3000 steps x about 150 B a placed row = 0.055 GiB; the rest
  // (states.csv, robots.csv, network.csv) about 0.0085 GiB. scenes/radio/disk.toml with messages
  // wrote 0.056 GiB, 0.047 of it messages.csv (its robots gather: most pairs are in range)
  auto load = [](bool messages, const char* limit) {
    return scene::load_default({"render.enabled=false", "steps=3000", "network.agents=12", "network.topology=\"disk\"",
                                "network.dimensions=2", "network.radio.range=2.0",
                                std::string("output.messages=") + (messages ? "true" : "false"),
                                std::string("output_limit_gib=") + limit});
  };
  CHECK_NOTHROW(load(false, "0.03"));
  CHECK_THROWS_WITH(load(true, "0.03"), Catch::Contains("most of it messages.csv"));
  CHECK_NOTHROW(load(true, "0.07"));
}
