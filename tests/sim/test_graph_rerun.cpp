// A run's graph file feeds another run (network.edges_file), which gives the same states bit for bit:
// graph.csv for every topology, with loss and jitter (whose draws follow a link's place in its
// receiver's row, so the file must give back the rows in the order that wrote them), and
// graph.graphml where it keeps that order too (directed links, and graphs whose rows ascend).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "trajectory_hash.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  std::uint64_t hash = 0;
  metrics::Summary summary;
};

Outcome run(const scene::Model& m) {
  test::TrajectoryHash h;
  sim::StepObserver* obs[] = {&h};
  Outcome o;
  o.summary = sim::run(m, obs);
  o.hash = h.hash;
  return o;
}

// what both runs share: small, lossy, jittery, so that every link's draws show in the states
const std::string common = "steps = 80\nseed = 9\n[gain]\nmode = \"constant\"\nvalue = 0.05\n[physics]\nenabled = false\n"
                           "[render]\nenabled = false\n";
const std::string lossy = "delay = 3\nloss = 0.3\njitter = \"uniform\"\njitter_max = 4\n";

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("vipro_graph_rerun_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// the first run's graph written as `file`, and the run of a custom scene that reads it back
Outcome rerun(const scene::Model& first, const std::string& file, const std::string& text, const std::string& extra = "") {
  const fs::path path = scratch() / file;
  io::write_file(path, text);
  const std::string network_tail = lossy.substr(lossy.find("loss"));  // the file brings the delays
  const scene::Model again = scene::load_string(
      common + "[network]\ntopology = \"custom\"\nedges_file = \"" + path.string() + "\"\n" + network_tail + extra,
      "again.toml");
  CHECK(again.consensus.graph().edge_count() == first.consensus.graph().edge_count());
  return run(again);
}

void same(const Outcome& a, const Outcome& b) {
  CHECK(a.hash == b.hash);
  CHECK(a.summary.convergence_step == b.summary.convergence_step);
  CHECK(a.summary.settling_step == b.summary.settling_step);
  CHECK(a.summary.final_disagreement == b.summary.final_disagreement);
}

}  // namespace

TEST_CASE("every topology with loss and jitter runs again from its graph.csv, bit for bit", "[sim][graph]") {
  const char* networks[] = {
      "agents = 6\n",  // the ring: agent 0 hears 5 before 1
      "agents = 6\ntopology = \"path\"\n",
      "agents = 6\ntopology = \"star\"\n",
      "agents = 6\ntopology = \"complete\"\n",
      "agents = 6\ntopology = \"grid\"\nrows = 2\ncols = 3\n",
      "agents = 8\ntopology = \"random\"\np = 0.5\ngraph_seed = 3\n",
      "topology = \"custom\"\nedges = [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]]\n",
      "topology = \"custom\"\ndirected = true\nedges = [[0, 1, 2.0], [1, 2], [2, 0, 0.5], [2, 3], [3, 1]]\n",
  };
  for (const char* network : networks) {
    INFO(network);
    const scene::Model first = scene::load_string(common + "[network]\n" + network + lossy, "first.toml");
    const Outcome a = run(first);
    const bool directed = first.consensus.graph().directed();
    same(a, rerun(first, "graph.csv", io::graph_csv(first), directed ? "directed = true\n" : ""));
  }
}

TEST_CASE("per-link delays come back from graph.csv, and the delays stay the links'", "[sim][graph]") {
  const scene::Model first = scene::load_string(
      common + "[network]\nagents = 6\ndelay_min = 1\ndelay_max = 6\nloss = 0.2\njitter = \"uniform\"\n", "first.toml");
  const Outcome a = run(first);
  const fs::path path = scratch() / "per-link.csv";
  io::write_file(path, io::graph_csv(first));
  const scene::Model again = scene::load_string(
      common + "[network]\ntopology = \"custom\"\nedges_file = \"" + path.string() + "\"\nloss = 0.2\njitter = \"uniform\"\n",
      "again.toml");
  CHECK(again.consensus.def().network.link_delay == first.consensus.def().network.link_delay);
  same(a, run(again));
}

TEST_CASE("graph.graphml runs again the same where GraphML keeps the rows' order", "[sim][graph]") {
  // an undirected GraphML lists a pair once, and its rerun has each row's senders ascending: the
  // same rows as path, star, grid, complete and random graphs, not the ring's [i-1, i+1]
  for (const char* network : {"agents = 6\ntopology = \"path\"\n", "agents = 6\ntopology = \"grid\"\nrows = 2\ncols = 3\n",
                              "agents = 8\ntopology = \"random\"\np = 0.5\ngraph_seed = 3\n"}) {
    INFO(network);
    const scene::Model first = scene::load_string(common + "[network]\n" + network + lossy, "first.toml");
    const std::string text = io::graph_graphml(first);
    CHECK(text.find("edgedefault=\"undirected\"") != std::string::npos);
    same(run(first), rerun(first, "graph.graphml", text));
  }
  // a ring whose two directions of a link drew different delays is written directed, link by link
  // in the engine's order, and comes back in it: the ring's rows, and with them the same draws
  const scene::Model ring = scene::load_string(
      common + "[network]\nagents = 6\ndelay_min = 1\ndelay_max = 6\nloss = 0.3\njitter = \"uniform\"\n", "first.toml");
  const std::string text = io::graph_graphml(ring);
  CHECK(text.find("edgedefault=\"directed\"") != std::string::npos);
  const fs::path path = scratch() / "ring.graphml";
  io::write_file(path, text);
  for (const char* directed : {"", "directed = false\n"}) {  // the file's edgedefault, or the scene's word
    const scene::Model again = scene::load_string(common + "[network]\ntopology = \"custom\"\nedges_file = \"" +
                                                      path.string() + "\"\nloss = 0.3\njitter = \"uniform\"\n" + directed,
                                                  "again.toml");
    CHECK(again.consensus.graph().directed() == (*directed == '\0'));
    same(run(ring), run(again));
  }
  fs::remove_all(scratch());
}
