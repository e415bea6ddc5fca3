// Load-time checks of where the navigator can take a robot: [[robot]] goals no path reaches are
// refused at the goal's key; starts and goals on a map's unknown (grey) cells are warned of, at
// their key (the planner and Box2D treat those cells as floor).
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "scene_error.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
using test::error_of;

namespace {

// two navigating robots in a 6 x 4 m arena with a pen round (2, 0) (a gap of `gap` m in its east
// side, 0: closed); then the tables
std::string pen_scene(double gap, const std::string& tables) {
  std::string walls = gap <= 0.0 ? "points = [[1.5, -0.5], [2.5, -0.5], [2.5, 0.5], [1.5, 0.5], [1.5, -0.5]]\n"
                                 : "points = [[2.5, " + std::to_string(-gap / 2) +
                                       "], [2.5, -0.5], [1.5, -0.5], [1.5, 0.5], [2.5, 0.5], [2.5, " +
                                       std::to_string(gap / 2) + "]]\n";
  return "[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\n"
         "[physics]\narena_width = 6.0\narena_height = 4.0\n"
         "[robots]\ncontroller = \"navigate\"\n"
         "[[obstacle]]\nshape = \"polyline\"\n" +
         walls + tables;
}

const std::string grey_map = "[physics.map]\nimage = \"" VIPRO_SOURCE_DIR "/tests/cli/good/map-grey.pgm\"\n";

std::vector<std::string> unknown_warnings(const std::string& text) {
  std::vector<std::string> found;
  for (const std::string& w : scene::load_string(text, "s.toml").warnings)
    if (w.find("unknown (grey)") != std::string::npos) found.push_back(w);
  return found;
}

}  // namespace

TEST_CASE("a goal no path reaches is refused at its key, one that a path reaches loads", "[scene][robot][navigation]") {
  const std::string free_robot = "[[robot]]\nstart = [-2.0, 1.0]\ngoal = [-1.0, -1.0]\n";
  // line 15 is the first [[robot]]'s goals; column 22 its second entry
  CHECK_THAT(
      error_of(pen_scene(0.0, "[[robot]]\nstart = [-2.0, 0.0]\ngoals = [[0.0, 1.0], [2.0, 0.0]]\n" + free_robot)),
      Catch::StartsWith(
          "15:22: robot 0's goal 1 (2, 0) m: no path from its goal 0 (0, 1) to it: the goal is enclosed"));
  CHECK_THAT(error_of(pen_scene(0.0, free_robot + "[[robot]]\nstart = [-2.0, 0.0]\ngoal = [2.0, 0.0]\n")),
             Catch::StartsWith("18:8: robot 1's goal 0 (2, 0) m: no path from its start (-2, 0) to it"));
  // a 0.28 m gap: wider than the chassis (0.25 m), narrower than twice the planner's clearance
  CHECK_THAT(error_of(pen_scene(0.28, "[[robot]]\nstart = [-2.0, 0.0]\ngoal = [2.0, 0.0]\n" + free_robot)),
             Catch::Contains("every gap between them is narrower than the planner's clearance of 0.155 m"));
  // a 0.6 m gap: in and out again
  CHECK(error_of(pen_scene(0.6, "[[robot]]\nstart = [-2.0, 0.0]\ngoals = [[2.0, 0.0], [-2.0, -1.5]]\n" + free_robot)) ==
        "no error");
  // a wall across a 1000 m arena with a 1 m gap: the planner's cells cover the obstacles' bounds
  // only, at 0.05 m, and the robot passes
  const std::string wide = "[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\n"
                           "[physics]\narena_width = 1000.0\narena_height = 1000.0\n"
                           "[robots]\ncontroller = \"navigate\"\n"
                           "[[obstacle]]\nshape = \"polyline\"\npoints = [[0.0, -500.0], [0.0, -0.5]]\n"
                           "[[obstacle]]\nshape = \"polyline\"\npoints = [[0.0, 0.5], [0.0, 500.0]]\n";
  const std::string tables = "[[robot]]\nstart = [-2.0, 0.0]\ngoal = [2.0, 0.3]\n"
                             "[[robot]]\nstart = [-2.0, 3.0]\ngoal = [-3.0, 3.0]\n";
  CHECK(error_of(wide + tables) == "no error");
  // a box 400 m away makes that region too large: its cells coarsen to 0.4 m and close the gap,
  // and the message says so (it said "no gap wider than the planner's 0.8 m cells", past a 1 m gap)
  const std::string far = "[[obstacle]]\nshape = \"box\"\ncenter = [400.0, 400.0]\nsize = [2.0, 2.0]\n";
  CHECK_THAT(error_of(wide + far + tables),
             Catch::Contains("the planner's cells are 0.4 m, not robots.plan_resolution 0.05 m, because the ") &&
                 Catch::Contains(" x 1000 m region round the obstacles") &&
                 Catch::Contains("a gap narrower than about 1.276 m is shut"));
  // the direct controller plans nothing: its robot would stop at the wall (the verdict's "stuck")
  CHECK(error_of(pen_scene(0.0, "[[robot]]\nstart = [-2.0, 0.0]\ngoal = [2.0, 0.0]\n" + free_robot),
                 {"robots.controller=\"direct\""}) == "no error");
}

TEST_CASE("starts and goals on a map's unknown cells are warned of at their key, not refused", "[scene][robot][map]") {
  const std::string two = "[network]\nagents = 2\ntopology = \"path\"\ndimensions = 2\n";
  // a [[robot]] start (line 8) and a goal (line 12, its second entry) on the grey patch
  const auto placed = unknown_warnings(two + grey_map +
                                       "[[robot]]\nstart = [1.6, 0.5]\ngoal = [0.5, 0.5]\n"
                                       "[[robot]]\nstart = [0.5, 0.25]\ngoals = [[1.0, 0.75], [1.5, 0.4]]\n");
  REQUIRE(placed.size() == 1);
  CHECK_THAT(placed[0], Catch::StartsWith("s.toml:8:9: robot 0's start (1.6, 0.5) m is on an unknown (grey) cell") &&
                            Catch::EndsWith("(2 [[robot]] starts and goals are on unknown cells)"));
  // where the initial states put the robots: at [physics.map]
  const auto drawn = unknown_warnings(
      two + "[initial]\nvalues = [[0.5, 0.5], [1.6, 0.5]]\n[robots]\nscale = 1.0\nformation = \"none\"\n" + grey_map);
  REQUIRE(drawn.size() == 1);
  CHECK_THAT(
      drawn[0],
      Catch::StartsWith("s.toml:10:1: physics.map: 1 robots start on unknown (grey) cells of the map (robot 1 first"));
  // on free cells, or with the grey made free: nothing
  CHECK(unknown_warnings(two + grey_map + "[[robot]]\nstart = [0.5, 0.5]\n[[robot]]\nstart = [1.2, 0.5]\n").empty());
  CHECK(unknown_warnings(two + grey_map +
                         "free_threshold = 0.2\n[[robot]]\nstart = [1.6, 0.5]\n[[robot]]\nstart = [0.5, 0.5]\n")
            .empty());
}
