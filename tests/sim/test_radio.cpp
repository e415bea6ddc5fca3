#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "vipro/physics/obstacles.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

// every message of a run, with the positions the radio placed it at
struct Trace final : sim::StepObserver, core::MessageObserver {
  std::vector<core::MessageEvent> events;
  void on_step(const sim::StepView&) override {}
  core::MessageObserver* messages() override { return this; }
  void on_message(const core::MessageEvent& e) override { events.push_back(e); }
};

// the bits of every state of every row
struct Bits final : sim::StepObserver {
  std::vector<std::uint64_t> bits;
  void on_step(const sim::StepView& v) override {
    for (std::int32_t c = 0; c < v.consensus.history().dimensions(); ++c)
      for (double x : v.consensus.x(c)) {
        std::uint64_t b;
        std::memcpy(&b, &x, sizeof b);
        bits.push_back(b);
      }
  }
};

double distance(const core::MessageEvent& e) { return std::hypot(e.to_x - e.from_x, e.to_y - e.from_y); }

// a scene run as a disk radio and as the complete graph under the disk's link timeout: the states'
// bits of each, and their network summaries (both present)
struct DiskAgainstComplete {
  bool same_bits = false;
  metrics::NetworkSummary disk, complete;
};
DiskAgainstComplete disk_against_complete(const std::string& base) {
  const scene::Model d = scene::load_string(base, "disk.toml", {"network.topology=\"disk\""});
  const scene::Model complete = scene::load_string(
      base, "complete.toml", {"network.link_timeout=" + std::to_string(d.consensus.def().network.link_timeout)});
  Bits a, b;
  sim::StepObserver* oa[] = {&a};
  sim::StepObserver* ob[] = {&b};
  const metrics::Summary sa = sim::run(d, oa), sb = sim::run(complete, ob);
  REQUIRE(sa.network);
  REQUIRE(sb.network);
  return {a.bits == b.bits, *sa.network, *sb.network};
}

// three agents in the plane on a line at x = 0, 1 m and `far` m (scale 0.25), no formation slots;
// `extra`: the scene's last tables ([physics], [network.radio], ...)
std::string three_on_a_line(const std::string& topology, double far, int delay, const std::string& gain, int steps,
                            const std::string& extra) {
  return "name = \"three\"\nseed = 1\nsteps = " + std::to_string(steps) + "\n[network]\nagents = 3\ntopology = \"" + topology +
         "\"\ndimensions = 2\ndelay = " + std::to_string(delay) + "\n[initial]\nvalues = [[0.0, 0.0], [4.0, 0.0], [" +
         std::to_string(4.0 * far) + ", 0.0]]\n[gain]\nmode = \"constant\"\nvalue = " + gain +
         "\n[robots]\nmapping = \"plane\"\nscale = 0.25\nformation = \"none\"\n[render]\nenabled = false\n" + extra;
}

// twelve agents in the plane, no robots: they stand where their states put them
const std::string plane = R"(
name = "radio"
seed = 4
steps = 600
[network]
agents = 12
topology = "complete"
dimensions = 2
delay = 3
[initial]
low = -20.0
high = 20.0
[gain]
mode = "constant"
value = 0.0002   # slow: the agents stay spread, so every distance is tried
[physics]
enabled = false
[robots]
mapping = "plane"
scale = 0.25
formation = "none"
[render]
enabled = false
)";

Trace traced(const scene::Model& m) {
  Trace t;
  sim::StepObserver* observers[] = {&t};
  sim::run(m, observers);
  return t;
}

}  // namespace

TEST_CASE("radio range: no message arrives from beyond it, and some from within do", "[sim][radio]") {
  const scene::Model m = scene::load_string(plane + "[network.radio]\nrange = 4.0\n", "radio.toml");
  const Trace t = traced(m);
  std::int64_t inside = 0, beyond = 0;
  for (const core::MessageEvent& e : t.events) {
    REQUIRE(e.placed);
    if (distance(e) > 4.0) {
      ++beyond;
      CHECK(e.arrival < 0);
    } else if (e.arrival >= 0) {
      ++inside;
    }
  }
  CHECK(beyond > 1000);  // the case was tried
  CHECK(inside > 1000);
}

TEST_CASE("radio line of sight: no message arrives through a wall", "[sim][radio]") {
  const std::string walled = plane + R"(
[network.radio]
line_of_sight = true
[[obstacle]]
shape = "polyline"
points = [[0.0, -8.0], [0.0, 8.0]]
[[obstacle]]
shape = "circle"
center = [2.0, 2.0]
radius = 1.0
)";
  const scene::Model m = scene::load_string(walled, "radio.toml");
  const Trace t = traced(m);
  std::int64_t blocked = 0, clear = 0;
  for (const core::MessageEvent& e : t.events) {
    bool hidden = false;
    for (const physics::Obstacle& o : m.physics.obstacles) hidden = hidden || physics::crosses(o, {e.from_x, e.from_y}, {e.to_x, e.to_y});
    if (hidden) {
      ++blocked;
      CHECK(e.arrival < 0);
    } else {
      clear += e.arrival >= 0;
    }
  }
  CHECK(blocked > 1000);
  CHECK(clear > 1000);
}

TEST_CASE("radio path loss with shadowing: the delivery rate by distance is Φ of the link margin over σ", "[sim][radio]") {
  const double tx = 0.0, pl0 = 40.0, n = 3.0, sigma = 6.0, sensitivity = -60.0;
  const scene::Model m = scene::load_string(plane + "[network.radio]\ntx_power_dbm = 0.0\npath_loss_db_at_1m = 40.0\n"
                                                    "path_loss_exponent = 3.0\nshadowing_db = 6.0\nsensitivity_dbm = -60.0\n",
                                            "radio.toml");
  const Trace t = traced(m);
  // bins of 0.5 m; in each, the mean predicted rate against the delivered fraction
  const int bins = 20;
  std::vector<double> sent(bins, 0.0), got(bins, 0.0), predicted(bins, 0.0);
  for (const core::MessageEvent& e : t.events) {
    const double d = distance(e);
    const int b = static_cast<int>(d / 0.5);
    if (b >= bins) continue;
    const double margin = tx - (pl0 + 10.0 * n * std::log10(std::max(d, 1e-3))) - sensitivity;
    sent[b] += 1.0;
    got[b] += e.arrival >= 0 ? 1.0 : 0.0;
    predicted[b] += 0.5 * std::erfc(-margin / (sigma * std::sqrt(2.0)));
  }
  int tried = 0;
  for (int b = 0; b < bins; ++b) {
    if (sent[b] < 400) continue;
    ++tried;
    const double p = predicted[b] / sent[b], rate = got[b] / sent[b];
    const double se = std::sqrt(std::max(p * (1.0 - p), 1e-4) / sent[b]);
    INFO("bin " << b * 0.5 << " m: " << sent[b] << " sent, rate " << rate << ", predicted " << p);
    CHECK(std::fabs(rate - p) < 4.0 * se + 1e-3);
  }
  CHECK(tried >= 8);
}

TEST_CASE("a radio that reaches everyone, without fading, leaves the run bit for bit as it was", "[sim][radio]") {
  const scene::Model without = scene::load_string(plane, "radio.toml");
  const scene::Model with = scene::load_string(plane + "[network.radio]\nrange = 1e6\n", "radio.toml");
  Bits a, b;
  sim::StepObserver* oa[] = {&a};
  sim::StepObserver* ob[] = {&b};
  sim::run(without, oa);
  const metrics::Summary s = sim::run(with, ob);
  CHECK(a.bits == b.bits);
  REQUIRE(s.network);
  CHECK(s.network->lost == 0);
  CHECK(s.network->radio_blocked == 0);
}

TEST_CASE("a radio on robots: their positions, walls between them, the run still deterministic", "[sim][radio]") {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml",
                                          {"network.radio.line_of_sight=true", "steps=400", "output.robots=false"});
  const Trace t1 = traced(m), t2 = traced(m);
  REQUIRE(t1.events.size() == t2.events.size());
  std::int64_t blocked = 0;
  for (std::size_t i = 0; i < t1.events.size(); ++i) {
    CHECK(std::memcmp(&t1.events[i].from_x, &t2.events[i].from_x, 4 * sizeof(double)) == 0);
    bool hidden = false;
    for (const physics::Obstacle& o : m.physics.obstacles)
      hidden = hidden || physics::crosses(o, {t1.events[i].from_x, t1.events[i].from_y}, {t1.events[i].to_x, t1.events[i].to_y});
    if (hidden) {
      ++blocked;
      CHECK(t1.events[i].arrival < 0);
    }
  }
  CHECK(blocked > 0);
}

TEST_CASE("radio robots_block: a robot standing between two others cuts their line of sight", "[sim][radio]") {
  // three robots in a row, 1 m apart, barely moving: 0 and 2 see each other only past robot 1
  const std::string row = three_on_a_line("complete", 2.0, 2, "1e-9", 200, "[network.radio]\nline_of_sight = true\n");
  auto delivered = [](const Trace& t, std::int32_t a, std::int32_t b) {
    std::int64_t n = 0;
    for (const core::MessageEvent& e : t.events)
      n += e.arrival >= 0 && ((e.from == a && e.to == b) || (e.from == b && e.to == a));
    return n;
  };
  const Trace open = traced(scene::load_string(row, "row.toml"));
  const Trace cut = traced(scene::load_string(row, "row.toml", {"network.radio.robots_block=true"}));
  CHECK(delivered(open, 0, 2) > 300);
  CHECK(delivered(cut, 0, 2) == 0);
  CHECK(delivered(cut, 0, 1) == delivered(open, 0, 1));
  CHECK(delivered(cut, 1, 2) == delivered(open, 1, 2));
  CHECK_THROWS_WITH(scene::load_string(row, "row.toml", {"network.radio.robots_block=true", "network.radio.line_of_sight=false"}),
                    Catch::Contains("needs line_of_sight = true"));
  CHECK_THROWS_WITH(scene::load_string(row, "row.toml", {"network.radio.robots_block=true", "physics.enabled=false"}),
                    Catch::Contains("no robots"));
}

TEST_CASE("silent neighbours: kept at their last value by default, dropped after network.link_timeout", "[sim][radio]") {
  // two groups of three, 10 m apart, a radio range of 3 m: each group hears only itself
  const std::string two_groups = R"(
steps = 3000
[network]
agents = 6
topology = "complete"
dimensions = 2
delay = 2
[initial]
values = [[-20.0, 0.0], [-21.0, 1.0], [-19.0, -2.0], [20.0, 0.0], [21.0, 2.0], [19.5, -1.0]]
[gain]
mode = "constant"
value = 0.005
[physics]
enabled = false
[robots]
mapping = "plane"
formation = "none"
[render]
enabled = false
[network.radio]
range = 3.0
)";
  struct Final final : sim::StepObserver {
    std::vector<double> x;
    void on_step(const sim::StepView& v) override { x.assign(v.consensus.x(0).begin(), v.consensus.x(0).end()); }
  };
  auto run = [](const scene::Model& m) {
    Final f;
    sim::StepObserver* o[] = {&f};
    sim::run(m, o);
    return f.x;
  };
  // dropped after 3 silent steps (the first messages arrive at step 2): each group agrees within
  // itself, and the groups stay apart (out of reach at step 0, the far group never counts)
  const std::vector<double> dropped = run(scene::load_string(two_groups, "g.toml", {"network.link_timeout=3"}));
  for (int i = 1; i < 3; ++i) CHECK(dropped[static_cast<std::size_t>(i)] == Approx(dropped[0]).margin(1e-9));
  for (int i = 4; i < 6; ++i) CHECK(dropped[static_cast<std::size_t>(i)] == Approx(dropped[3]).margin(1e-9));
  CHECK(dropped[3] - dropped[0] > 30.0);
  // kept: every agent goes on averaging the far group's x(0), and all six end on one value
  const std::vector<double> kept = run(scene::load_string(two_groups, "g.toml"));
  CHECK(kept[3] - kept[0] == Approx(0.0).margin(1e-6));
}

TEST_CASE("topology disk: the grid's pairs in reach give the bits of a complete graph under the same radio", "[sim][radio]") {
  // the same scene: a complete graph with the radio deciding every link, against the disk, whose
  // links are only the pairs the grid finds within range; a wall cuts some pairs in range
  const std::string base = plane + "[network.radio]\nrange = 6.0\nline_of_sight = true\n"
                                   "[[obstacle]]\nshape = \"circle\"\ncenter = [0.5, 0.0]\nradius = 0.8\n";
  const scene::Model disk = scene::load_string(base, "disk.toml", {"network.topology=\"disk\""});
  REQUIRE(disk.consensus.def().network.link_timeout == disk.consensus.def().network.history_depth(disk.consensus.delay()) + 1);
  // gain 0.003: the agents cross the arena, so the disk's Verlet list is rebuilt many times over
  // the run (every range / 10 an agent moves), each time without missing a pair in range
  // (no jitter and H < 64: a link's messages in flight are one word; otherwise lists by arrival)
  for (const std::string& network :
       {std::string("network.loss=0.0"), std::string("network.loss=0.3"), std::string("network.jitter=\"uniform\""),
        std::string("gain.value=0.003"), std::string("network.delay=70"), std::string("network.model=\"full\"")}) {
    INFO(network);
    const scene::Model d = scene::load_string(base, "disk.toml", {"network.topology=\"disk\"", network});
    const scene::Model complete = scene::load_string(
        base, "complete.toml", {network, "network.link_timeout=" + std::to_string(d.consensus.def().network.link_timeout)});
    Bits a, b;
    sim::StepObserver* oa[] = {&a};
    sim::StepObserver* ob[] = {&b};
    const metrics::Summary sa = sim::run(d, oa), sb = sim::run(complete, ob);
    CHECK(a.bits == b.bits);
    REQUIRE(sa.network);
    REQUIRE(sb.network);
    // the disk counts a message per pair in range; the complete graph one per pair, out of range too
    CHECK(*sa.network->radio_blocked > 0);
    CHECK(*sa.network->radio_blocked < *sb.network->radio_blocked);
    CHECK(sa.network->messages < sb.network->messages);
    CHECK(sa.network->messages - sa.network->lost == sb.network->messages - sb.network->lost);  // the same arrive
  }
}

TEST_CASE("topology disk: spread over many cells, the pairs in reach give the bits of a complete graph", "[sim][radio]") {
  // 40 agents over about 5 x 5 of the radio's cells: the radio visits the receivers in cell order
  // and puts each step's pairs back in receiver order; a wall makes some pairs in range not carried
  std::string spread = plane;
  spread.replace(spread.find("agents = 12"), 11, "agents = 40");
  spread.replace(spread.find("steps = 600"), 11, "steps = 300");
  spread.replace(spread.find("value = 0.0002"), 14, "value = 0.004 ");
  const std::string base = spread + "[network.radio]\nrange = 2.0\nline_of_sight = true\n"
                                    "[[obstacle]]\nshape = \"box\"\ncenter = [0.0, 0.0]\nsize = [0.2, 8.0]\n";
  const auto [same_bits, disk, complete] = disk_against_complete(base);
  CHECK(same_bits);
  CHECK(*disk.radio_blocked > 0);  // the wall cut some pairs in range
  CHECK(disk.messages < complete.messages / 4);  // most pairs are out of range
  CHECK(disk.messages - disk.lost == complete.messages - complete.lost);
}

TEST_CASE("topology disk: crowded into a few cells, the pairs in reach give the bits of a complete graph", "[sim][radio]") {
  // 160 agents over 2 x 2 of the radio's cells: every receiver's 3 x 3 cells hold all of them, a
  // bound (25 600 candidates) above what the radio sizes its candidates to at once (128 per agent),
  // so they grow as the rebuild fills them; some pairs are beyond range all the same
  std::string crowd = plane;
  crowd.replace(crowd.find("agents = 12"), 11, "agents = 160");
  crowd.replace(crowd.find("steps = 600"), 11, "steps = 100");
  crowd.replace(crowd.find("value = 0.0002"), 14, "value = 0.004 ");
  const std::string base = crowd + "[network.radio]\nrange = 6.0\n";
  const auto [same_bits, disk, complete] = disk_against_complete(base);
  CHECK(same_bits);
  CHECK(disk.messages < complete.messages);  // some pairs are out of range
  CHECK(disk.messages - disk.lost == complete.messages - complete.lost);
}

TEST_CASE("topology disk: a message trace changes nothing in the run", "[sim][radio]") {
  // the trace is told in two passes where the run without one makes a single pass over the links
  const std::string base = plane + "[network.radio]\nrange = 6.0\n";
  for (const std::string& network : {std::string("network.loss=0.3"), std::string("network.jitter=\"uniform\"")}) {
    INFO(network);
    const scene::Model d = scene::load_string(base, "disk.toml", {"network.topology=\"disk\"", network});
    struct TracedBits final : sim::StepObserver, core::MessageObserver {
      Bits bits;
      std::int64_t told = 0;
      void on_step(const sim::StepView& v) override { bits.on_step(v); }
      core::MessageObserver* messages() override { return this; }
      void on_message(const core::MessageEvent&) override { ++told; }
    } traced;
    Bits plain;
    sim::StepObserver* ot[] = {&traced};
    sim::StepObserver* op[] = {&plain};
    const metrics::Summary st = sim::run(d, ot), sp = sim::run(d, op);
    CHECK(traced.bits.bits == plain.bits);
    REQUIRE(st.network);
    REQUIRE(sp.network);
    // told: every message lost at its send and every one landed; the last H steps' are in flight
    CHECK(traced.told <= st.network->messages);
    CHECK(traced.told > st.network->lost);
    CHECK(st.network->messages == sp.network->messages);
    CHECK(st.network->lost == sp.network->lost);
  }
}

TEST_CASE("topology disk: a receiver counts whom it has heard, from step 0 those in reach, and forgets the silent", "[sim][radio]") {
  // two agents 1 m apart in reach of each other, a third 10 m away: the far one is never in anyone's
  // sum, so the near two agree and it keeps its state
  const std::string three = three_on_a_line("disk", 10.0, 4, "0.1", 400, "[physics]\nenabled = false\n[network.radio]\nrange = 2.0\n");
  const scene::Model m = scene::load_string(three, "three.toml");
  Bits bits;
  sim::StepObserver* o[] = {&bits};
  const metrics::Summary s = sim::run(m, o);
  const std::size_t last = bits.bits.size() - 6;  // the final row: x0, x1, x2, then the y's
  auto value = [&](std::size_t q) {
    double v;
    std::memcpy(&v, &bits.bits[last + q], sizeof v);
    return v;
  };
  CHECK(value(0) == Approx(2.0).margin(1e-6));
  CHECK(value(1) == Approx(2.0).margin(1e-6));
  CHECK(value(2) == 40.0);  // never heard anyone: its sum is empty, it stays
  REQUIRE(s.network);
  REQUIRE(s.network->connectivity);
  CHECK(s.network->connectivity->max_components == 2);
  CHECK(s.network->connectivity->connected_fraction == 0.0);
}

TEST_CASE("topology disk needs a radio range and nothing fixed per link, it takes any number of agents", "[scene][radio]") {
  CHECK_THROWS_WITH(scene::load_string(plane, "d.toml", {"network.topology=\"disk\""}),
                    Catch::Contains("needs a radio with a range"));
  const std::string radio = plane + "[network.radio]\nrange = 1.0\n";
  for (const std::string& fixed : {std::string("network.loss_model=\"gilbert-elliott\""), std::string("network.delay_min=1"),
                                   std::string("network.link=[{from = 0, to = 1, delay = 3}]")}) {
    INFO(fixed);
    CHECK_THROWS_WITH(scene::load_string(radio, "d.toml", {"network.topology=\"disk\"", fixed}),
                      Catch::Contains("topology = \"disk\""));
  }
  const scene::Model big = scene::load_string(radio, "d.toml", {"network.topology=\"disk\"", "network.agents=100000"});
  CHECK(big.consensus.graph().edge_count() == 0);  // no fixed links: the radio finds them
}

TEST_CASE("a split radio network whose δ holds is stalled, not unstable", "[sim][radio]") {
  // the connected example with a range too short for the ring: the groups never meet, and δ is
  // nudged by the links that come and go (at 1.0 m the groups used to stay apart; since the
  // braking guard and the jam rules of issue 31 moved the robots, a robot of one passes within
  // range of the other and they meet: 0.5 m keeps them apart)
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/radio/connected.toml",
                                          {"network.radio.range=0.5", "render.enabled=false"});
  CHECK(sim::irregular(m));
  const metrics::Summary s = sim::run(m);
  CHECK(s.verdict == metrics::Verdict::stalled);
}

TEST_CASE("topology disk: agents that gather beyond the memory limit stop the run with a message", "[sim][radio]") {
  // 200 agents all within range of one another: 39 800 links, where 0.0005 GiB allows a few thousand
  const scene::Model m = scene::load_string(plane + "[network.radio]\nrange = 1000.0\n", "d.toml",
                                            {"network.topology=\"disk\"", "network.agents=200", "memory_limit_gib=0.0005"});
  REQUIRE(m.consensus.def().network.max_links < 39800);
  CHECK_THROWS_AS(sim::run(m), core::LinkLimit);
  CHECK_THROWS_WITH(sim::run(m), Catch::Contains("raise memory_limit_gib"));
}

TEST_CASE("network.connectivity_every: measured at k = 0, K and the multiples, the states as every step", "[sim][radio]") {
  // who is connected to whom is a measurement: it must not touch a state bit, and a sparse one
  // must see exactly the steps it names, with the components an every-step measurement saw there
  struct Measured final : sim::StepObserver {
    Bits bits;
    std::vector<std::int64_t> steps;
    std::vector<std::int32_t> components;
    void on_step(const sim::StepView& v) override {
      bits.on_step(v);
      if (!v.connectivity) return;
      steps.push_back(v.consensus.step());
      components.push_back(v.connectivity->components);
    }
  };
  auto run = [](std::int64_t every, Measured& out) {
    const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/radio/disk.toml",
                                            {"steps=100", "render.enabled=false", "physics.enabled=false",
                                             "network.radio.range=1.6", "network.connectivity_every=" + std::to_string(every)});
    sim::StepObserver* o[] = {&out};
    return sim::run(m, o);
  };
  Measured all, sparse;
  const metrics::Summary s_all = run(1, all), s_sparse = run(7, sparse);
  CHECK(sparse.bits.bits == all.bits.bits);
  REQUIRE(all.steps.size() == 101);
  std::vector<std::int64_t> expected;
  std::int64_t connected = 0;
  for (std::int64_t k = 0; k <= 100; ++k)
    if (k % 7 == 0 || k == 100) {
      expected.push_back(k);
      connected += all.components[static_cast<std::size_t>(k)] == 1;
    }
  CHECK(sparse.steps == expected);
  for (std::size_t q = 0; q < expected.size(); ++q)
    CHECK(sparse.components[q] == all.components[static_cast<std::size_t>(expected[q])]);
  REQUIRE(s_sparse.network->connectivity);
  CHECK(s_sparse.network->connectivity->connected_fraction ==
        static_cast<double>(connected) / static_cast<double>(expected.size()));
  CHECK(s_sparse.network->connectivity->every == 7);
  CHECK(s_all.network->connectivity->every == 1);
  // the default: every step up to 5000 agents, every 10 beyond
  const std::string radio = plane + "[network.radio]\nrange = 1.0\n";
  CHECK(scene::load_string(radio, "d.toml", {"network.topology=\"disk\"", "network.agents=5000"})
            .consensus.def().network.connectivity_every == 1);
  CHECK(scene::load_string(radio, "d.toml", {"network.topology=\"disk\"", "network.agents=5001"})
            .consensus.def().network.connectivity_every == 10);
}
