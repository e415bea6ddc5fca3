// [[robot]] tables: what the loader takes from them, and every start or goal it refuses, at the
// table's own key (line:column), before anything runs.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "scene_error.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
using test::error_of;

namespace {

// four robots in the plane of a 6 x 4 m arena, a box obstacle at (2, 1.5); then the tables
std::string with_tables(const std::string& tables) {
  return "[network]\nagents = 4\ndimensions = 2\n"
         "[physics]\narena_width = 6.0\narena_height = 4.0\n"
         "[[obstacle]]\nshape = \"box\"\ncenter = [2.0, 1.5]\nsize = [0.4, 0.4]\n" +
         tables;
}

}  // namespace

TEST_CASE("[[robot]] tables give starts, headings and goals, by id or by their order", "[scene][robot]") {
  const scene::Model m = scene::load_string(with_tables("[[robot]]\nstart = [-1.0, 0.5]\nheading = 90\ngoal = [1.0, 0.5]\n"
                                                        "[[robot]]\nid = 3\ngoals = [[0.0, -1.0], [1.0, -1.0]]\n"),
                                            "s.toml");
  REQUIRE(m.robots.plans.size() == 4);
  const physics::RobotPlan& first = m.robots.plans[0];
  REQUIRE(first.start);
  CHECK(first.start->x == -1.0);
  CHECK(first.heading == Approx(M_PI / 2).epsilon(1e-15));
  REQUIRE(first.goals.size() == 1);
  CHECK(m.robots.plans[1].goals.empty());  // robots 1 and 2 have no table: they track their states
  CHECK(!m.robots.plans[1].start);
  CHECK(m.robots.plans[3].goals.size() == 2);
  CHECK(m.robots.has_goals(3));
  CHECK(!m.robots.has_goals(2));
  CHECK(scene::load_string(with_tables(""), "s.toml").robots.plans.empty());  // no tables, no plans
}

TEST_CASE("[[robot]] tables: bad ids, keys and values are refused at their position", "[scene][robot]") {
  CHECK(error_of(with_tables("[[robot]]\nid = 4\n")) ==
        "12:6: robot[0].id: expected a robot number 0 .. 3 (network.agents = 4), found an integer (4)");
  CHECK(error_of(with_tables("[[robot]]\nid = 1.5\n")).rfind("12:6: robot[0].id: expected a robot number", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nid = 2\n[[robot]]\nid = 2\n")) ==
        "14:6: robot[1]: robot 2 already has a [[robot]] table");
  CHECK(error_of(with_tables("[[robot]]\ngoal = [1.0, 0.0]\ngoals = [[1.0, 0.0]]\n")) ==
        "13:9: robot[0]: give either goal or goals (the goals visited in order), not both");
  CHECK(error_of(with_tables("[[robot]]\nstart = [1.0]\n")) == "12:9: robot[0].start: expected [x, y] in metres");
  CHECK(error_of(with_tables("[[robot]]\nheading = 400\n")) == "12:11: robot[0].heading: expected degrees in [-360, 360]");
  CHECK(error_of(with_tables("[[robot]]\ngoals = []\n")) == "12:9: robot[0].goals: expected at least one [x, y]");
  CHECK(error_of(with_tables("[[robot]]\ngaol = [1.0, 0.0]\n")).find("robot: unknown key 'gaol'") != std::string::npos);
  CHECK(error_of(with_tables("[[robot]]\n[[robot]]\n[[robot]]\n[[robot]]\n[[robot]]\n")) ==
        "15:1: robot[4]: 5 [[robot]] tables without an id, for 4 robots (network.agents)");
  CHECK(error_of(with_tables("[[robot]]\ngoal = [0.0, 0.0]\n"), {"physics.enabled=false"}) ==
        "11:1: robot[0]: [[robot]] tables need the robots (physics.enabled = true)");
  CHECK(error_of(with_tables("[robots]\nassignment = \"optimal\"\n[[robot]]\ngoal = [0.0, 0.0]\n"))
            .find("a robot with a goal holds no formation slot") != std::string::npos);
}

TEST_CASE("[[robot]] starts and goals outside the arena, in an obstacle or on another robot are refused",
          "[scene][robot]") {
  // a fixed arena is centred on the box round the starts, goals and obstacles: these span x -3 .. 3,
  // the arena's width, so a robot (reaching 0.125 m) at either end is across a wall
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\ngoals = [[-3.0, 0.0], [3.0, 0.0]]\n"))
            .rfind("13:10: robot 0's goal 0 (-3, 0) m is outside, across or against the walls of the arena (x -3 .. 3", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nstart = [-3.0, 0.0]\ngoal = [3.0, 0.0]\n"))
            .rfind("12:9: robot 0's start (-3, 0) m is outside, across or against the walls", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nstart = [2.0, 1.5]\n")).rfind("12:9: robot 0's start (2, 1.5) m is 0 m from obstacle 0", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\ngoals = [[0.0, 0.0], [2.2, 1.5]]\n")).rfind("12:22: robot 0's goal 1 (2.2, 1.5) m is", 0) == 0);
  // centres 0.2 m apart: under the 0.25 m diagonal even though the boxes, both facing +x, do not overlap
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\n[[robot]]\nstart = [0.2, 0.0]\n")) ==
        "14:9: robot 1 starts at (0.2, 0) m, 0.2 m from robot 0's start (0, 0), closer than the chassis' bounding diameter "
        "0.25 m plus Box2D's 0.01 m skin on each box: their bodies may touch");
  // a diagonal apart, and a diagonal and 1 cm: Box2D's 1 cm skins still touch (2 cm in all)
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\n[[robot]]\nstart = [0.25, 0.0]\n"))
            .rfind("14:9: robot 1 starts at (0.25, 0) m, 0.25 m from robot 0's start", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\n[[robot]]\nstart = [0.0, 0.26]\n"))
            .rfind("14:9: robot 1 starts at (0, 0.26) m", 0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\n[[robot]]\nstart = [0.28, 0.0]\n")) == "no error");
  CHECK(error_of(with_tables("[[robot]]\nstart = [0.0, 0.0]\n[[robot]]\nstart = [0.3, 0.0]\n")) == "no error");
}

TEST_CASE("[[robot]] starts within Box2D's skin of a wall or an obstacle are refused", "[scene][robot]") {
  // the box reaches 0.125 m from its centre; its skin and a wall's (1 cm each) touch from 2 cm more,
  // a circle obstacle's from 1 cm (Box2D gives circles none): each start below is clear of the body
  // itself, so only the skins make it touch (these loaded before)
  CHECK(error_of(with_tables("[[robot]]\nstart = [-2.86, 0.0]\ngoal = [2.86, 0.0]\n"))  // 0.14 m from the wall x = -3
            .rfind("12:9: robot 0's start (-2.86, 0) m is outside, across or against the walls of the arena (x -3 .. 3, y -1.81 "
                   ".. 2.19; a robot reaches 0.125 m from its centre, and touches a wall from 0.145 m with Box2D's skins)",
                   0) == 0);
  CHECK(error_of(with_tables("[[robot]]\nstart = [-2.855, 0.0]\ngoal = [2.855, 0.0]\n")) == "no error");
  // the box obstacle's left side is x = 1.8: 0.13 m from it
  CHECK(error_of(with_tables("[[robot]]\nstart = [1.67, 1.5]\n")) ==
        "12:9: robot 0's start (1.67, 1.5) m is 0.13 m from obstacle 0, less than its reach 0.125 m plus Box2D's skins "
        "(0.145 m): inside or against it");
  CHECK(error_of(with_tables("[[robot]]\nstart = [1.65, 1.5]\n")) == "no error");
  const std::string pillar = "[network]\nagents = 3\ndimensions = 2\n[[obstacle]]\nshape = \"circle\"\ncenter = [3.0, 0.0]\n"
                             "radius = 0.5\n[[robot]]\nstart = ";
  CHECK(error_of(pillar + "[3.63, 0.0]\n").rfind("9:9: robot 0's start (3.63, 0) m is 0.13 m from obstacle 0, less than its "
                                                  "reach 0.125 m plus Box2D's skins (0.135 m)", 0) == 0);
  CHECK(error_of(pillar + "[3.64, 0.0]\n") == "no error");
}

TEST_CASE("the formation-slot warning counts only the robots that hold formation targets", "[scene][robot]") {
  // a circle swap written as [[robot]] goals, with formation = "none" (one slot for all): nobody
  // drives to a slot, so no "slots 0 m apart" (it was printed, and everyone arrived)
  std::string swap = "[network]\nagents = 4\ndimensions = 2\n[robots]\nformation = \"none\"\n";
  const double r = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double a = i * M_PI / 2;
    swap += "[[robot]]\nstart = [" + std::to_string(r * std::cos(a)) + ", " + std::to_string(r * std::sin(a)) +
            "]\ngoal = [" + std::to_string(-r * std::cos(a)) + ", " + std::to_string(-r * std::sin(a)) + "]\n";
  }
  auto slot_warnings = [](const scene::Model& m) {
    int n = 0;
    for (const std::string& w : m.warnings) n += w.find("formation slots") != std::string::npos;
    return n;
  };
  CHECK(slot_warnings(scene::load_string(swap, "s.toml")) == 0);
  // the same consensus without the tables: the four meet at one point, and the warning is true
  const scene::Model meet = scene::load_string("[network]\nagents = 4\ndimensions = 2\n[robots]\nformation = \"none\"\n", "s.toml");
  CHECK(slot_warnings(meet) == 1);
  // two robots with goals, two on the one slot: the warning names the two that meet
  std::string half = "[network]\nagents = 4\ndimensions = 2\n[robots]\nformation = \"none\"\n"
                     "[[robot]]\nid = 0\ngoal = [3.0, 3.0]\n[[robot]]\nid = 2\ngoal = [-3.0, 3.0]\n";
  const scene::Model m = scene::load_string(half, "s.toml");
  REQUIRE(slot_warnings(m) == 1);
  for (const std::string& w : m.warnings)
    if (w.find("formation slots") != std::string::npos) CHECK(w.rfind("robots 1 and 3 are sent", 0) == 0);
}

TEST_CASE("robots whose last goals are closer than a footprint are warned of, at load", "[scene][robot]") {
  auto goal_warnings = [](const std::string& goals) {
    const scene::Model m = scene::load_string("[network]\nagents = 4\ndimensions = 2\n" + goals, "s.toml");
    std::vector<std::string> found;
    for (const std::string& w : m.warnings)
      if (w.find("end at goals") != std::string::npos) found.push_back(w);
    return found;
  };
  // three robots sent to one point: three pairs, robots 0 and 1 named first
  const std::string three = "[[robot]]\ngoal = [2.0, 2.0]\n[[robot]]\ngoal = [2.0, 2.0]\n[[robot]]\ngoals = [[0.0, 3.0], [2.1, 2.0]]\n";
  const auto w = goal_warnings(three);
  REQUIRE(w.size() == 1);
  CHECK(w[0].rfind("3 pairs of robots end at goals closer than the chassis' size 0.25 m (robots 0 and 1 first, 0 m apart)", 0) == 0);
  // a waypoint in common is no conflict, nor are last goals a footprint apart
  CHECK(goal_warnings("[[robot]]\ngoals = [[0.0, 3.0], [2.0, 2.0]]\n[[robot]]\ngoals = [[0.0, 3.0], [2.3, 2.0]]\n").empty());
}
