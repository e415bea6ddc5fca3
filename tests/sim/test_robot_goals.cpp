// Robots with [[robot]] goals: they drive to them in order, uncoupled from the consensus, and the
// per-robot metrics (arrival, clearance) say what the rows show, measured here independently.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

// four robots in the plane; robots 0 and 1 swap head-on, 2 and 3 track their states
const std::string swap_scene =
    "steps = 500\n[network]\nagents = 4\ndimensions = 2\ndelay = 2\n[render]\nenabled = false\n"
    "[[robot]]\nstart = [-1.0, -2.0]\ngoal = [1.0, -2.0]\n"
    "[[robot]]\nstart = [1.0, -2.0]\nheading = 180\ngoals = [[0.0, -2.6], [-1.0, -2.0]]\n";

scene::Model load(const std::string& text, std::vector<std::string> sets = {}) {
  return scene::load_string(text, "s.toml", sets);
}

}  // namespace

TEST_CASE("robots with goals drive to them in order, the others and the consensus as without them", "[sim][robot]") {
  const scene::Model m = load(swap_scene);
  sim::Stepper run(m);
  CHECK(std::fabs(run.robots()[1].pose.theta) == Approx(M_PI).epsilon(1e-6));  // its heading (±π), in Box2D's float
  double closest_to_waypoint = std::numeric_limits<double>::infinity();
  double closest_pair = std::numeric_limits<double>::infinity();
  auto observe = [&] {
    const auto r = run.robots();
    closest_to_waypoint = std::fmin(closest_to_waypoint, std::hypot(r[1].pose.x - 0.0, r[1].pose.y + 2.6));
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = i + 1; j < r.size(); ++j)
        closest_pair = std::fmin(closest_pair, std::hypot(r[i].pose.x - r[j].pose.x, r[i].pose.y - r[j].pose.y));
  };
  observe();
  while (run.advance()) observe();
  const metrics::Summary s = run.finish();
  REQUIRE(s.physics);
  const metrics::PhysicalSummary& p = *s.physics;
  CHECK(closest_to_waypoint <= m.robots.at_target());  // robot 1 went round by its first goal
  CHECK(p.final_distance[0] <= m.robots.at_target());
  CHECK(p.final_distance[1] <= m.robots.at_target());
  const auto end = run.robots();
  CHECK(std::hypot(end[0].pose.x - 1.0, end[0].pose.y + 2.0) <= m.robots.at_target());
  CHECK(std::hypot(end[1].pose.x + 1.0, end[1].pose.y + 2.0) <= m.robots.at_target());
  REQUIRE(p.arrival_time.size() == 4);
  REQUIRE(p.arrival_time[0]);
  REQUIRE(p.arrival_time[1]);
  CHECK(*p.arrival_time[1] > *p.arrival_time[0]);  // the way round is longer
  CHECK(p.all_arrived() == (p.arrival_time[2] && p.arrival_time[3]));
  // the metric's smallest centre distance is the rows' own, measured here pair by pair
  CHECK(p.min_robot_distance == closest_pair);
  CHECK(p.min_robot_clearance == Approx(closest_pair - 0.25).margin(1e-12));
  CHECK(p.path_length[1] > p.path_length[0]);

  // the consensus is the run's without the tables: the goals do not touch the states
  const metrics::Summary plain = sim::run(load("steps = 500\n[network]\nagents = 4\ndimensions = 2\ndelay = 2\n"
                                               "[render]\nenabled = false\n"));
  CHECK(plain.consensus_value == s.consensus_value);
  CHECK(plain.convergence_step == s.convergence_step);
  // and metrics.json has the per-robot figures
  const std::string json = io::metrics_json(m, s, {});
  CHECK_THAT(json, Catch::Contains("\"arrival_time\": ["));
  CHECK_THAT(json, Catch::Contains("\"min_robot_clearance\": "));
  CHECK_THAT(json, Catch::Contains("\"min_wall_clearance\": "));
}

TEST_CASE("in feedback coupling a robot with a goal leaves its state to the protocol", "[sim][robot]") {
  // robot 0 drives 1.5 m away; if its position replaced its state, the consensus would follow it
  const std::string base = "steps = 300\n[network]\nagents = 3\ndimensions = 2\ndelay = 0\n[physics]\ncoupling = \"feedback\"\n"
                           "[render]\nenabled = false\n";
  const metrics::Summary held = sim::run(load(base + "[[robot]]\ngoal = [0.0, -2.5]\n"));
  const metrics::Summary moved = sim::run(load(base + "[[robot]]\ngoal = [1.5, -2.5]\n"));
  REQUIRE(held.physics);
  CHECK(held.consensus_value == moved.consensus_value);
  CHECK(held.physics->path_length[0] != moved.physics->path_length[0]);
}

TEST_CASE("the [expect] keys of the robots' arrival, clearance and contacts", "[sim][robot][expect]") {
  const std::string expect = "[expect]\nall_arrived = true\nmin_clearance_above = 0.0\nmax_robot_contacts = 0\n"
                             "max_wall_contacts = 0\nmax_collisions = 0\n";
  const scene::Model m = load(swap_scene + expect);
  const metrics::Summary s = sim::run(m);
  const metrics::Judgement j = metrics::judge(m.expect, s);
  for (const metrics::Check& c : j.checks) {
    INFO(c.key << ": " << c.actual);
    CHECK(c.pass);
  }
  CHECK(j.checks.size() == 5);
  // a clearance the swap cannot keep fails, and so does arriving in a run too short to arrive
  const scene::Model tight = load(swap_scene + "[expect]\nmin_clearance_above = 5.0\n");
  CHECK(!metrics::judge(tight.expect, sim::run(tight)).pass);
  const scene::Model short_run = load(swap_scene + "[expect]\nall_arrived = true\n", {"steps=20"});
  CHECK(!metrics::judge(short_run.expect, sim::run(short_run)).pass);
}

// physics.coupling says how the robots followed the consensus: with goals for every robot, none did
TEST_CASE("physics.coupling is none when every robot has goals, the coupling of the others otherwise", "[sim][robot]") {
  const std::string two = "steps = 3\n[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\ndelay = 1\n[render]\nenabled = false\n"
                          "[[robot]]\nstart = [-1.0, -2.0]\ngoal = [1.0, -2.0]\n";
  auto coupling = [](const scene::Model& m) {
    return nlohmann::json::parse(io::metrics_json(m, sim::run(m), {})).at("physics").at("coupling");
  };
  CHECK(coupling(load(two)) == "reference");  // robot 1 tracks its state
  CHECK(coupling(load(two, {"physics.coupling=\"feedback\""})) == "feedback");
  const std::string both = two + "[[robot]]\nstart = [1.0, 2.0]\ngoal = [-1.0, 2.0]\n";
  CHECK(coupling(load(both)) == "none");
  CHECK(coupling(load(both, {"physics.coupling=\"feedback\""})) == "none");
}

TEST_CASE("row 0 shows a robot with goals its first goal as target, the others their state's point", "[sim][robot]") {
  const scene::Model m = load(swap_scene);
  sim::Stepper run(m);
  const auto r = run.robots();  // before the first step: robots.csv's row 0, frame 0
  CHECK(r[0].target.x == 1.0);
  CHECK(r[0].target.y == -2.0);
  CHECK(r[1].target.x == 0.0);  // robot 1's first of two goals
  CHECK(r[1].target.y == -2.6);
  for (std::size_t i = 2; i < 4; ++i) {  // the consensus robots stand on their targets
    CHECK(r[i].target.x == Approx(r[i].pose.x).margin(1e-6));
    CHECK(r[i].target.y == Approx(r[i].pose.y).margin(1e-6));
  }
}
