#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

// the error a scene text produces, as "line:column: message"
std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
  try {
    scene::load_string(text, "s.toml", sets);
  } catch (const InputError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message() +
           " @" + e.file();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the built-in default is the paper's ring of 6 with d = 50 and the adaptive gain", "[scene]") {
  const scene::Model m = scene::load_default();
  CHECK(m.name == "ring6-d50-adaptive");
  CHECK(m.seed == 302);
  CHECK(m.steps == 2000);
  CHECK(m.consensus.agents() == 6);
  CHECK(m.consensus.delay() == 50);
  CHECK(m.consensus.graph().topology() == core::Topology::ring);
  CHECK(m.consensus.def().gain.mode == core::GainMode::adaptive);
  CHECK(m.consensus.initial(0)[0] == 1.3628121215540805);
  CHECK(m.convergence.tolerance == 0.001);
  CHECK(m.physics.enabled);
  CHECK(m.render.width == 1280);
  CHECK(m.output.every == 1);
  CHECK(m.warnings.empty());
}

TEST_CASE("every section of a scene file is read", "[scene]") {
  const scene::Model m = scene::load_string(R"(
name = "x"
seed = 7
steps = 300
[network]
agents = 12
topology = "grid"
rows = 3
delay = 4
model = "full"
[initial]
low = 1.0
high = 2.0
[gain]
mode = "constant"
value = 0.05
[convergence]
tolerance = 0.01
reference = "spread"
[expect]
converged = true
within = 250
claim = "fast"
[physics]
enabled = false
coupling = "feedback"
period = 0.1
substeps = 8
[robots]
mapping = "lanes"
[render]
enabled = false
width = 640
height = 360
fps = 24
every = 2
frames = false
video = false
[output]
states = false
every = 10
)", "s.toml");
  CHECK(m.name == "x");
  CHECK(m.consensus.agents() == 12);
  CHECK(m.topology_label == "grid 3x4");
  CHECK(m.consensus.def().rule == core::UpdateRule::full);
  CHECK(m.consensus.def().gain.value == 0.05);
  CHECK(m.convergence.reference == metrics::Reference::spread);
  CHECK(m.expect.within == 250);
  CHECK(m.expect.claim == "fast");
  CHECK(m.physics.coupling == physics::Coupling::feedback);
  CHECK(m.physics.substeps == 8);
  CHECK(m.render.fps == 24);
  CHECK_FALSE(m.output.states);
  CHECK(m.output.every == 10);
  for (double v : m.consensus.initial(0)) {
    CHECK(v >= 1.0);
    CHECK(v < 2.0);
  }
}

TEST_CASE("custom graphs from a matrix or an edge list and explicit initial values", "[scene]") {
  const scene::Model a = scene::load_string(R"(
[network]
topology = "custom"
adjacency = [[0, 1, 0], [1, 0, 2], [0, 2, 0]]
[initial]
values = [1.0, 2.0, 4.0]
)", "a.toml");
  CHECK(a.consensus.agents() == 3);
  CHECK(a.consensus.graph().degree(1) == 3.0);
  CHECK(a.consensus.initial(0)[2] == 4.0);
  CHECK(a.name == "a");
  const scene::Model b = scene::load_string(R"(
[network]
topology = "custom"
edges = [[0, 1], [1, 2, 0.5], [2, 3]]
)", "b.toml");
  CHECK(b.consensus.agents() == 4);
  CHECK(b.consensus.graph().degree(2) == 1.5);
  const scene::Model c = scene::load_string(R"(
[network]
dimensions = 2
agents = 3
topology = "path"
[initial]
values = [[0, 1], [2, 3], [4, 5]]
)", "c.toml");
  CHECK(c.consensus.initial(1)[2] == 5.0);
  CHECK(c.robots.mapping == physics::Mapping::plane);
}

TEST_CASE("overrides given with --set go through the same validation as the file", "[scene]") {
  const scene::Model m = scene::load_default({"network.delay=70", "gain.mode=constant", "initial.values=[1,2,3,4,5,6]"});
  CHECK(m.consensus.delay() == 70);
  CHECK(m.consensus.def().gain.mode == core::GainMode::constant);
  CHECK(m.consensus.initial(0)[5] == 6.0);
  CHECK_THAT(error_of("", {"network.delay=-1"}), Catch::StartsWith("1:15: network.delay: expected an integer in 0..") &&
                                                    Catch::EndsWith("@--set[1] 'network.delay=-1'"));
  CHECK_THAT(error_of("", {"network.dealy=3"}), Catch::Contains("unknown key 'network.dealy' (did you mean 'network.delay'?)"));
  CHECK_THAT(error_of("", {"network.delay"}), Catch::Contains("expected KEY=VALUE"));
  CHECK_THAT(error_of("", {"gain.value=[1,"}), Catch::Contains("not a valid KEY=VALUE"));
}

TEST_CASE("bad scenes name the line, the column and the key", "[scene]") {
  CHECK_THAT(error_of("[network]\ndealy = 3\n"), Catch::StartsWith("2:1: unknown key 'network.dealy' (did you mean 'delay'?)"));
  CHECK_THAT(error_of("[netwrok]\n"), Catch::StartsWith("1:2: unknown section [netwrok] (did you mean 'network'?)"));
  CHECK_THAT(error_of("steps = \"many\"\n"), Catch::StartsWith("1:9: steps: expected an integer, found a string ('many')"));
  CHECK_THAT(error_of("[network]\nagents = 1\n"), Catch::StartsWith("2:10: network.agents: expected an integer in 2..100000000"));
  CHECK_THAT(error_of("[network]\ndelay = -5\n"), Catch::StartsWith("2:9: network.delay"));
  CHECK_THAT(error_of("[gain]\nmode = \"constant\"\nvalue = 0\n"), Catch::StartsWith("3:9: gain.value: expected a number in (0"));
  CHECK_THAT(error_of("[gain]\nmin = 0.2\nmax = 0.1\n"), Catch::StartsWith("2:7: gain: min must not exceed max"));
  CHECK_THAT(error_of("[initial]\nlow = 3\nhigh = 1\n"), Catch::StartsWith("2:7: initial: low must be below high"));
  CHECK_THAT(error_of("[initial]\nvalues = [1, 2]\n"), Catch::StartsWith("2:10: initial.values: expected 6 entries"));
  CHECK_THAT(error_of("[initial]\nlow = nan\n"), Catch::StartsWith("2:7: initial.low: expected a finite number"));
  CHECK_THAT(error_of("[gain]\nmax = inf\n"), Catch::StartsWith("2:7: gain.max: expected a finite number"));
  CHECK_THAT(error_of("steps = 1000000001\n"), Catch::StartsWith("1:9: steps: expected an integer in 1..1000000000"));
  CHECK_THAT(error_of("[network]\ntopology = \"rign\"\n"), Catch::Contains("found 'rign' (did you mean 'ring'?)"));
  CHECK_THAT(error_of("[network]\ntopology = \"custom\"\nadjacency = [[0,1,0,0],[1,0,0,0],[0,0,0,1],[0,0,1,0]]\n"),
             Catch::StartsWith("3:13: network: the graph is not connected"));
  CHECK_THAT(error_of("[network]\ntopology = \"custom\"\nadjacency = [[0,1],[2,0]]\n"),
             Catch::Contains("not symmetric"));
  CHECK_THAT(error_of("[network]\nagents = 2\n"), Catch::Contains("a ring needs at least 3 agents"));
  CHECK_THAT(error_of("[network]\nrows = 2\n"), Catch::Contains("network.rows applies to topology = \"grid\" only"));
  CHECK_THAT(error_of("network = 3\n"), Catch::StartsWith("1:11: 'network' must be a section"));
  CHECK_THAT(error_of("[network\n"), Catch::StartsWith("1:9: not valid TOML"));
  CHECK_THAT(error_of("name = \"../up\"\n"), Catch::Contains("names the output folder"));
  CHECK_THAT(error_of("[network]\ndimensions = 2\n[robots]\nmapping = \"lanes\"\n"),
             Catch::Contains("needs network.dimensions = 1"));
  CHECK_THAT(error_of("[network]\nagents = 100000000\ndelay = 1000\n"), Catch::Contains("memory_limit_gib"));
  // per-link delays set the history too (delay keeps its default): 25001 rows of 10^5 doubles,
  // 18.6 GiB (at 20000 rows, 14.9 GiB, only the links' old overcount put it above the limit)
  CHECK_THAT(error_of("[network]\nagents = 100000\ndelay_min = 25000\ndelay_max = 25000\n"),
             Catch::Contains("memory_limit_gib"));
  CHECK_THAT(error_of("x = \"\xff\xfe\"\n"), Catch::Contains("not valid TOML"));
  CHECK_THAT(error_of("[initial]\nvalues = [1.7e308, -1.7e308, 0, 0, 0, 0]\n"),
             Catch::StartsWith("2:10: initial.values: states must lie within ±1e300"));
  CHECK_THAT(error_of("[initial]\nlow = -1e308\nhigh = 1e308\n"), Catch::StartsWith("2:7: initial.low: expected a number in [-1.0000000000000001e+300"));
}

TEST_CASE("entries of [[network.link]] and [[network.schedule]] name an unknown key", "[scene]") {
  CHECK_THAT(error_of("[[network.link]]\nfrom = 0\nto = 1\ndelai = 3\n"),
             Catch::StartsWith("4:1: network.link: unknown key 'delai' (expected from, to, delay, loss)"));
  CHECK_THAT(error_of("[[network.schedule]]\nstep = 5\noff = [[0, 1]]\nstepp = 6\n"),
             Catch::StartsWith("4:1: network.schedule: unknown key 'stepp' (expected step, topology, off, on)"));
}

TEST_CASE("warnings for valid but questionable settings", "[scene]") {
  const scene::Model m = scene::load_default({"gain.max=0.6"});
  REQUIRE(m.warnings.size() == 1);
  CHECK_THAT(m.warnings[0], Catch::Contains("convex"));
}

TEST_CASE("robots that start outside a fixed arena are an error at the arena's key", "[scene][physics]") {
  CHECK_THAT(error_of("[physics]\narena_width = 0.01\n"),
             Catch::StartsWith("2:15: physics.arena_width: robot 0 starts at") && Catch::Contains("walls"));
  CHECK_THAT(error_of("[physics]\narena_height = 0.5\n"), Catch::StartsWith("2:16: physics.arena_height: robot"));
  CHECK(error_of("[physics]\narena_width = 0.01\nenabled = false\n") == "no error");  // no robots, no arena
}

TEST_CASE("warnings: overlapping formation slots or lanes, targets that may leave the arena, a servo that overshoots",
          "[scene][physics]") {
  auto warns = [](std::vector<std::string> sets, const char* text) {
    const scene::Model m = scene::load_default(sets);
    for (const std::string& w : m.warnings)
      if (w.find(text) != std::string::npos) return true;
    return false;
  };
  CHECK_FALSE(scene::load_default().warnings.size() > 0);
  CHECK(warns({"robots.lane_spacing=0.1"}, "lane_spacing = 0.1 m is below the chassis' width 0.15 m"));
  CHECK(warns({"robots.mass=1e-3"}, "wheel_gain · dt / mass = 250"));
  CHECK(warns({"network.dimensions=2", "physics.arena_margin=0"}, "can lie outside the arena"));
  CHECK_FALSE(warns({"network.dimensions=2"}, "outside the arena"));
  CHECK(warns({"network.dimensions=2", "robots.formation_spacing=0.2"}, "formation slots 0.2 m apart"));
  CHECK_FALSE(warns({"network.dimensions=2"}, "formation slots"));  // the default spacing keeps them apart
  CHECK(warns({"network.dimensions=2", "robots.formation=\"none\""}, "formation slots 0 m apart"));
}

TEST_CASE("[[obstacle]] tables: shapes read, mistakes refused at their position", "[scene][obstacles]") {
  const scene::Model m = scene::load_string(
      "[[obstacle]]\nshape = \"box\"\ncenter = [3.0, 0.0]\nsize = [0.4, 0.2]\nangle = 90\n"
      "[[obstacle]]\nshape = \"circle\"\ncenter = [-3.0, 2.0]\nradius = 0.1\n"
      "[[obstacle]]\nshape = \"polygon\"\npoints = [[3, 3], [3.5, 3], [3.2, 3.6]]\n"
      "[[obstacle]]\nshape = \"polyline\"\npoints = [[-3, -3], [-2, -3.5]]\n",
      "s.toml");
  REQUIRE(m.physics.obstacles.size() == 4);
  CHECK(m.physics.obstacles[0].points.size() == 4);
  CHECK(m.physics.obstacles[1].radius == 0.1);
  CHECK(error_of("[[obstacle]]\nshape = \"blob\"\n") ==
        "2:9: obstacle[0].shape: expected one of box | circle | polygon | polyline, found a string ('blob') @s.toml");
  CHECK_THAT(error_of("[[obstacle]]\nshape = \"polygon\"\npoints = [[0, 3], [1, 3], [1, 4], [0.9, 3.2]]\n"),
             Catch::StartsWith("3:10: obstacle[0].points: the polygon must be convex"));
  CHECK_THAT(error_of("[[obstacle]]\nshape = \"circle\"\ncenter = [0, 3]\n"),
             Catch::StartsWith("1:1: obstacle[0]: needs 'radius'"));
  CHECK_THAT(error_of("[[obstacle]]\nshape = \"box\"\ncenter = [0, 3]\nsize = [1, 1]\nradius = 2\n"),
             Catch::StartsWith("5:10: obstacle[0].radius: only for shape = \"circle\""));
  CHECK_THAT(error_of("[[obstacle]]\nshape = \"box\"\ncenter = [0, 3]\nsize = [1, 1]\nheight = 2\n"),
             Catch::Contains("unknown key"));
  // a robot may not start inside one: the error is at the obstacle's table
  CHECK_THAT(error_of("[[obstacle]]\nshape = \"circle\"\ncenter = [0.0, 0.0]\nradius = 3\n"),
             Catch::StartsWith("1:1: robot ") && Catch::Contains("cannot start inside an obstacle"));
}

TEST_CASE("a map image becomes a few merged boxes, read relative to the scene file", "[scene][obstacles]") {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/map-room.toml");
  REQUIRE(m.physics.map);
  CHECK(m.physics.map->width == 60);
  CHECK(m.physics.map->height == 40);
  CHECK(m.physics.map->occupied_cells > 300);
  CHECK(m.physics.map->boxes <= 10);  // walls, the divider's two halves, the pillar
  CHECK(m.physics.obstacles.size() == static_cast<std::size_t>(m.physics.map->boxes));
  CHECK_THAT(error_of("[physics.map]\nimage = \"no-such.pgm\"\n"), Catch::StartsWith("2:9: physics.map.image: no such file"));
  CHECK_THAT(error_of("[physics.map]\nimage = \"" VIPRO_SOURCE_DIR "/README.md\"\n"),
             Catch::Contains("is not an image stb_image reads"));
  CHECK_THAT(error_of("[physics.map]\nimage = \"x.pgm\"\nresolution = 0\n"), Catch::StartsWith("3:14: physics.map.resolution"));
}

TEST_CASE("a reseeded scene is the scene loaded with that seed: x(0), the links' draws, the sensing noise", "[scene][seed]") {
  const std::string text = "steps = 50\n[network]\nagents = 6\ndelay = 3\n";
  const scene::Model plain = scene::load_string(text, "s.toml");
  const auto again = scene::reseed(plain, 7);
  REQUIRE(again);
  const scene::Model loaded = scene::load_string(text + "", "s.toml", {"seed=7"});
  CHECK(again->consensus.def().initial == loaded.consensus.def().initial);
  CHECK(again->seed == 7);

  // a per-link network draws its losses from link_seed, which defaults to the seed: load again
  const scene::Model lossy = scene::load_string(text + "loss = 0.2\n", "s.toml");
  CHECK_FALSE(scene::reseed(lossy, 7));
  const scene::Model pinned = scene::load_string(text + "loss = 0.2\nlink_seed = 3\n", "s.toml");
  CHECK(scene::reseed(pinned, 7));

  // the sensing noise is a draw of the scene's seed
  const std::string noisy = "steps = 50\n[network]\nagents = 4\ndelay = 3\n[sensing]\nposition_noise = 0.01\n";
  const auto moved = scene::reseed(scene::load_string(noisy, "s.toml"), 9);
  REQUIRE(moved);
  CHECK(moved->physics.sensing.seed == scene::load_string(noisy, "s.toml", {"seed=9"}).physics.sensing.seed);
}
