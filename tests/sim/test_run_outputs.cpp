// What a run writes: states.csv (every n-th row, exact numbers, no NaN after a divergence),
// velocities of a second-order law, graph.csv, the links of metrics.json and its delay.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "trajectory_hash.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;
using test::TrajectoryHash;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("a diverging run records where it diverged and writes no NaN", "[sim]") {
  const scene::Model m = scene::load_default({"network.model=full", "gain.mode=constant", "gain.value=0.5", "steps=100000"});
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_diverge";
  std::filesystem::create_directories(dir);
  metrics::Summary s;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w};
    s = sim::run(m, obs);
  }
  REQUIRE(s.diverged);
  CHECK(s.divergence_step.has_value());
  CHECK(s.steps_run == *s.divergence_step - 1);
  CHECK_FALSE(s.settling_step);
  const std::string csv = slurp(dir / "states.csv");
  CHECK(csv.find("nan") == std::string::npos);
  CHECK(csv.find("inf") == std::string::npos);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == s.steps_run + 2);  // header + rows 0..steps_run
  const std::string json = io::metrics_json(m, s, {});
  CHECK(json.find("\"diverged\": true") != std::string::npos);
  CHECK(json.find("\"final_disagreement\": null") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("states.csv keeps every n-th row and the last and its numbers read back exactly", "[sim][io]") {
  const scene::Model m = scene::load_default({"output.every=7", "steps=100"});
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_every";
  std::filesystem::create_directories(dir);
  TrajectoryHash h;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w, &h};
    sim::run(m, obs);
  }
  std::istringstream csv(slurp(dir / "states.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "step,gain,disagreement,x0,x1,x2,x3,x4,x5");
  std::vector<long> steps;
  while (std::getline(csv, line)) steps.push_back(std::stol(line.substr(0, line.find(','))));
  CHECK(steps.size() == 16);  // 0, 7, ..., 98, and 100
  CHECK(steps.front() == 0);
  CHECK(steps[1] == 7);
  CHECK(steps.back() == 100);
  std::string s;
  io::append_number(s, 0.1);
  CHECK(s == "0.10000000000000001");
  CHECK(std::stod(s) == 0.1);
  s.clear();
  io::append_number(s, -1.5835526557374999);
  CHECK(std::stod(s) == -1.5835526557374999);
  for (const auto& e : std::filesystem::directory_iterator(dir)) CHECK(e.path().extension() != ".tmp");
  std::filesystem::remove_all(dir);
}

TEST_CASE("a second-order run writes its velocities after the positions and reports their spread", "[sim][io]") {
  const scene::Model m = scene::load_string(R"(
steps = 40
[network]
agents = 3
topology = "path"
dimensions = 2
delay = 2
[initial]
values = [[0.0, 1.0], [2.0, -1.0], [4.0, 0.5]]
velocities = [[0.5, 0.0], [0.0, 0.0], [-0.25, 0.125]]
[gain]
mode = "constant"
value = 0.1
[protocol]
law = "second-order"
dt = 0.5
damping = 2.0
[physics]
enabled = false
)", "second.toml");
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_second_order";
  std::filesystem::create_directories(dir);
  metrics::Summary summary;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w};
    summary = sim::run(m, obs);
  }
  std::istringstream csv(slurp(dir / "states.csv"));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  CHECK(header == "step,gain,disagreement,x0,y0,x1,y1,x2,y2,vx0,vy0,vx1,vy1,vx2,vy2");
  CHECK(first == "0,0.10000000000000001,4,0,1,2,-1,4,0.5,0.5,0,0,0,-0.25,0.125");
  REQUIRE(summary.velocities);
  CHECK(summary.velocities->final_mean.size() == 2);
  CHECK(summary.velocities->final_spread > 0.0);
  const std::string json = io::metrics_json(m, summary, {});
  CHECK(json.find("\"velocities\"") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("graph.csv lists every link with its weight and delay, metrics.json's links say who to whom", "[sim][io]") {
  const scene::Model m = scene::load_string(R"(
steps = 30
[network]
agents = 3
topology = "path"
delay = 4
loss = 0.5
[physics]
enabled = false
)", "links.toml");
  CHECK(io::graph_csv(m) == "from,to,weight,delay\n1,0,1,4\n0,1,1,4\n2,1,1,4\n1,2,1,4\n");
  const metrics::Summary s = sim::run(m);
  REQUIRE(s.network);
  REQUIRE(s.network->links.size() == 4);
  CHECK((s.network->links[2].from == 2 && s.network->links[2].to == 1));
  const std::string json = io::metrics_json(m, s, {});
  const auto links = json.find("\"links\": [");  // not the scene's name, "links"
  REQUIRE(links != std::string::npos);
  const std::string list = json.substr(links, json.find(']', links) - links);
  for (const char* key : {"\"from\"", "\"to\"", "\"mean_age\"", "\"max_age\"", "\"loss_rate\""})
    CHECK(list.find(key) != std::string::npos);
  CHECK(json.find("link_mean_age") == std::string::npos);
}

// metrics.json's delay is what the messages took: 50, network.delay's default, is not reported
// for a run whose links have delays of their own
TEST_CASE("metrics.json's delay is the run's: a number when every message took it, else null and the range", "[sim][io]") {
  const auto delay_fields = [](const std::string& keys) {
    const scene::Model m = scene::load_string("steps = 20\n[network]\nagents = 4\n" + keys + "\n[physics]\nenabled = false\n",
                                              "delays.toml");
    const auto j = nlohmann::json::parse(io::metrics_json(m, sim::run(m), {}));
    return std::tuple{j["delay"], j.value("delay_min", nlohmann::json()), j.value("delay_max", nlohmann::json())};
  };
  using nlohmann::json;
  CHECK(delay_fields("delay = 7") == std::tuple{json(7), json(), json()});
  {  // drawn per link in 3..9: the shortest and longest drawn (graph.csv's delay column)
    const scene::Model m = scene::load_string("steps = 20\n[network]\nagents = 4\ndelay_min = 3\ndelay_max = 9\n"
                                              "[physics]\nenabled = false\n", "drawn.toml");
    const std::vector<std::int32_t>& drawn = m.consensus.def().network.link_delay;
    const auto [lo, hi] = std::minmax_element(drawn.begin(), drawn.end());
    REQUIRE(*lo < *hi);
    const auto j = nlohmann::json::parse(io::metrics_json(m, sim::run(m), {}));
    CHECK(std::tuple{j["delay"], j["delay_min"], j["delay_max"]} == std::tuple{json(nullptr), json(*lo), json(*hi)});
  }
  // one link slower than the rest, every message of the others at the uniform 5
  CHECK(delay_fields("delay = 5\n[[network.link]]\nfrom = 0\nto = 1\ndelay = 2") ==
        std::tuple{json(nullptr), json(2), json(5)});
  CHECK(delay_fields("delay = 5\njitter = \"uniform\"\njitter_max = 3") == std::tuple{json(nullptr), json(5), json(8)});
  // per-link delays that all agree, and jitter that adds nothing: one delay again
  CHECK(delay_fields("delay_min = 4\ndelay_max = 4") == std::tuple{json(4), json(), json()});
  CHECK(delay_fields("delay = 6\njitter = \"geometric\"\njitter_max = 0") == std::tuple{json(6), json(), json()});
}
