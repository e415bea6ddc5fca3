// robots.start = "free": drawn starts inside an obstacle or touching another robot are drawn again from
// the seed; starts that fit stay; no room at all is refused at the key. The checks below compute
// where the robots start by hand (formation "none": a robot starts at robots.scale · its state).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

// six robots in ±1 m round a pillar of 0.6 m at the origin
std::string pillar_scene(const std::string& start, double radius = 0.6, std::int64_t seed = 3, int range = 4) {
  return "seed = " + std::to_string(seed) + "\nsteps = 10\n[network]\nagents = 6\ndimensions = 2\n"
         "[initial]\nlow = -" + std::to_string(range) + "\nhigh = " + std::to_string(range) + "\n[robots]\nformation = \"none\"\nstart = \"" + start + "\"\n"
         "[[obstacle]]\nshape = \"circle\"\ncenter = [0.0, 0.0]\nradius = " + std::to_string(radius) + "\n";
}

std::vector<double> starts_of(const scene::Model& m) { return m.consensus.def().initial; }  // agent-major x, y

std::string error_of(const std::string& text) {
  try {
    scene::load_string(text, "s.toml");
  } catch (const InputError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "no error";
}

}  // namespace

TEST_CASE("free starts: a start inside the obstacle is drawn again, clear of it and of the others", "[scene][free]") {
  REQUIRE_THAT(error_of(pillar_scene("drawn")), Catch::Contains("cannot start inside an obstacle"));  // this seed's draw
  const scene::Model m = scene::load_string(pillar_scene("free"), "s.toml");
  const std::vector<double> x = starts_of(m);
  const double reach = std::hypot(0.20, 0.15) / 2;  // the box chassis' half diagonal
  for (std::size_t i = 0; i < 6; ++i) {
    const double px = 0.25 * x[2 * i], py = 0.25 * x[2 * i + 1];
    CHECK(std::hypot(px, py) - 0.6 >= reach);
    CHECK(std::fabs(x[2 * i]) <= 4.0);  // still a draw from initial.low .. high
    CHECK(std::fabs(x[2 * i + 1]) <= 4.0);
    CHECK(std::hypot(px, py) - 0.6 >= reach + 0.01);  // the box's 1 cm skin (a circle obstacle has none)
    for (std::size_t j = 0; j < i; ++j)  // boxes touch, whichever way they face, from a diagonal and two 1 cm skins
      CHECK(std::hypot(px - 0.25 * x[2 * j], py - 0.25 * x[2 * j + 1]) >= 2 * reach + 0.02);
  }
  CHECK(starts_of(scene::load_string(pillar_scene("free"), "s.toml")) == x);  // the same every load
}

TEST_CASE("free starts: no two robots start closer than the chassis diagonal plus the skins", "[scene][free]") {
  // 20 robots in ±2.5 m, rendezvous-20's density: seed 1 drew robots 0 and 5 0.176 m apart (0.011 m
  // and 0.176 m along x and y), clear of each other facing +x but under the 0.25 m diagonal, and
  // passed: a turn on the spot would touch. Every pair is now 0.27 m apart at least (two 1 cm skins).
  for (std::int64_t seed : {1, 2, 3}) {
    const std::string text = "seed = " + std::to_string(seed) + "\nsteps = 10\n[network]\nagents = 20\ndimensions = 2\n"
                             "[initial]\nlow = -10\nhigh = 10\n[robots]\nformation = \"none\"\nstart = \"free\"\n";
    const std::vector<double> x = starts_of(scene::load_string(text, "s.toml"));
    double closest = 1e9;
    for (std::size_t i = 0; i < 20; ++i)
      for (std::size_t j = 0; j < i; ++j)
        closest = std::min(closest, std::hypot(0.25 * (x[2 * i] - x[2 * j]), 0.25 * (x[2 * i + 1] - x[2 * j + 1])));
    CHECK(closest >= std::hypot(0.20, 0.15) + 0.02);
  }
}

TEST_CASE("free starts: draws that fit are kept, so a scene that fits starts as with drawn", "[scene][free]") {
  const std::string tiny = pillar_scene("drawn", 0.01, 4, 40);  // ±10 m: no two robots on one another
  for (const std::string& w : scene::load_string(tiny, "s.toml").warnings) REQUIRE(w.find("on top of each other") == std::string::npos);
  const scene::Model free = scene::load_string(pillar_scene("free", 0.01, 4, 40), "s.toml");
  CHECK(starts_of(free) == starts_of(scene::load_string(tiny, "s.toml")));
}

TEST_CASE("free starts: no room is refused at robots.start after a bounded number of draws", "[scene][free]") {
  CHECK_THAT(error_of(pillar_scene("free", 3.0)),
             Catch::StartsWith("11:9: robots.start = \"free\": robot 0 found no free start in 1000 draws"));
  CHECK_THAT(error_of(pillar_scene("anywhere")), Catch::StartsWith("11:9: robots.start: expected one of drawn | free"));
}

TEST_CASE("free starts: a reseeded scene is loaded again, as is one whose new starts do not fit", "[scene][free]") {
  const scene::Model fits = scene::load_string(pillar_scene("drawn", 0.01, 4, 40), "s.toml");
  const auto again = scene::reseed(fits, 5);
  REQUIRE(again);  // the cached parse, reseeded: its starts checked as the load checks them
  CHECK(again->consensus.def().initial == starts_of(scene::load_string(pillar_scene("drawn", 0.01, 5, 40), "s.toml")));
  CHECK_FALSE(scene::reseed(scene::load_string(pillar_scene("free"), "s.toml"), 4));  // the load redraws
  // round a pillar of 0.3 m seed 4's starts fit and seed 3 puts a robot on it: no reseeded model, the load says why
  const scene::Model four = scene::load_string(pillar_scene("drawn", 0.3, 4), "s.toml");
  CHECK_FALSE(scene::reseed(four, 3));
  CHECK_THAT(error_of(pillar_scene("drawn", 0.3, 3)), Catch::Contains("cannot start inside an obstacle"));
  CHECK(scene::reseed(four, 7));
}

TEST_CASE("free starts: a drawn robot on a [[robot]] table's start is the one drawn again", "[scene][free]") {
  // robot 5's start is fixed by its table, on robot 0's draw: redrawing robot 5 cannot help (it
  // was refused after 1000 draws, "robot 5 found no free start"); robot 0 gives way
  const std::string drawn = pillar_scene("drawn", 0.01, 4, 40);
  const std::vector<double> x = starts_of(scene::load_string(drawn, "s.toml"));
  char table[160];
  std::snprintf(table, sizeof table, "[[robot]]\nid = 5\nstart = [%.17g, %.17g]\n", 0.25 * x[0], 0.25 * x[1]);
  const std::string text = pillar_scene("free", 0.01, 4, 40) + table;
  REQUIRE(error_of(text) == "no error");
  const std::vector<double> moved = starts_of(scene::load_string(text, "s.toml"));
  const double fx = 0.25 * x[0], fy = 0.25 * x[1];
  CHECK(std::hypot(0.25 * moved[0] - fx, 0.25 * moved[1] - fy) >= std::hypot(0.20, 0.15) + 0.02);
  for (std::size_t i = 1; i < 5; ++i) CHECK(moved[2 * i] == x[2 * i]);  // the others keep their draws
}
