// The loader's bounds on hostile input (docs/limits.md): the TOML text before toml++ sees it, the
// map image's bytes, the shapes before Box2D sees them, the name of the output folder.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "scene_error.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/shape_limits.hpp"
#include "vipro/scene/map_image.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
using vipro::test::error_of;

namespace {

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::string image_error(const std::string& bytes) {
  try {
    scene::decode_map_image({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  } catch (const scene::MapImageError& e) {
    return e.what();
  }
  return "no error";
}

scene::MapImage image(const std::string& bytes) {
  return scene::decode_map_image({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
}

}  // namespace

TEST_CASE("dotted keys, nesting and key length are bounded before toml++ parses", "[scene][limits]") {
  // 32 parts pass (and fail later, as an unknown key), 33 do not
  CHECK_THAT(error_of("a" + repeat(".a", 31) + " = 1\n"), Catch::StartsWith("1:1: unknown section [a]"));
  CHECK_THAT(error_of("x = 1\n  a" + repeat(".a", 32) + " = 1\n"),
             Catch::StartsWith("2:3: a dotted key or table name of more than 32 parts"));
  CHECK_THAT(error_of("[" + repeat("t.", 50000) + "t]\n"), Catch::StartsWith("1:2: a dotted key or table name"));
  CHECK_THAT(error_of("x = " + repeat("[", 33) + "1" + repeat("]", 33) + "\n"),
             Catch::StartsWith("1:37: arrays or inline tables nested more than 32 deep"));
  CHECK_THAT(error_of("x = " + repeat("{a = ", 50000) + "1" + repeat("}", 50000) + "\n"),
             Catch::Contains("nested more than 32 deep"));
  CHECK_THAT(error_of(std::string(129, 'k') + " = 1\n"), Catch::StartsWith("1:1: a key longer than 128 characters"));
  CHECK_THAT(error_of("\"" + std::string(200, 'q') + "\" = 1\n"), Catch::StartsWith("1:1: a key longer than 128"));
  CHECK_THAT(error_of("[network]\n" + std::string(128, 'k') + " = 1\n"), Catch::Contains("unknown key"));
  // what only looks like keys: dots in strings, comments and numbers; long strings as values
  CHECK(error_of("name = \"" + repeat("a.", 60) + "\" # " + repeat(".[{", 100) + "\n") == "no error");
  CHECK(error_of("[initial]\nvalues = [1.5, 2.5, 3.5, 4.5, 5.5, 6.5]\n") == "no error");
  CHECK(error_of("[protocol]\nlaw = '''\n" + repeat("x.", 100) + "'''\n").find("dotted") == std::string::npos);
  // the same bounds on --set, where the position points into the argument
  CHECK_THAT(error_of("", {"a" + repeat(".a", 50000) + "=1"}), Catch::StartsWith("1:1: a dotted key"));
  CHECK_THAT(error_of("", {"gain.value=" + repeat("[", 40) + repeat("]", 40)}), Catch::StartsWith("1:44: arrays"));
}

TEST_CASE("array lengths are bounded before toml++ parses", "[scene][limits]") {
  // 10^6 elements pass the text's check (and fail later, at the key); 10^6 + 1 are refused at the
  // array's bracket, in a file, a --set and an inline table alike
  const std::string million = "[initial]\nvalues = [" + repeat("0,", 999'999) + "0]\n";
  CHECK_THAT(error_of(million), Catch::StartsWith("2:10: initial.values: expected 6 entries"));
  const std::string over = "[initial]\nvalues = [" + repeat("0,", 1'000'000) + "0]\n";
  CHECK_THAT(error_of(over), Catch::StartsWith("2:10: an array or inline table of more than 1000000 elements"));
  CHECK_THAT(error_of("", {"initial.values=[[" + repeat("1,", 1'000'000) + "1]]"}),
             Catch::StartsWith("1:17: an array or inline table of more than 1000000"));
  CHECK_THAT(error_of("x = {" + repeat("a = 1, ", 1'000'001) + "}\n"), Catch::StartsWith("1:5: an array or inline table"));
  // commas in strings and comments are no elements
  CHECK_THAT(error_of("x = [\"" + repeat(",", 50) + "\"] # " + repeat(",", 2'000'000) + "\n"),
             Catch::StartsWith("1:1: unknown key 'x'"));
  // every array together: six of 10^6 elements are refused in the sixth, before toml++ parses any
  std::string six;
  for (int k = 0; k < 6; ++k) six += "a" + std::to_string(k) + " = [" + repeat("0,", 999'999) + "0]\n";
  CHECK_THAT(error_of(six), Catch::StartsWith("6:6: more than 5000000 array elements in the scene's arrays together"));
}

TEST_CASE("a scene text or --set above 64 MiB is refused before it is scanned", "[scene][limits]") {
  const std::string huge = "name = \"" + std::string((std::size_t{64} << 20) + 1, 'a') + "\"\n";
  CHECK_THAT(error_of(huge), Catch::StartsWith("1:1: the text is larger than 64 MiB (64 MiB), which no scene is"));
  CHECK_THAT(error_of("", {"name=" + huge}), Catch::StartsWith("1:1: the text is larger than 64 MiB"));
}

TEST_CASE("echoes of long values are cut, and the suggestion search skips far-off lengths", "[scene][limits]") {
  const std::string e = error_of("[gain]\nmode = \"" + std::string(100000, 'm') + "\"\n");
  CHECK_THAT(e, Catch::Contains("... (100000 characters)"));
  CHECK(e.size() < 500);
  const std::string set = error_of("", {"network.zzzz=" + std::string(100000, 'v')});
  CHECK(set.size() < 500);
  CHECK_THAT(error_of("[network]\ndealy = 3\n"), Catch::Contains("(did you mean 'delay'?)"));
}

TEST_CASE("the name is checked at its key for what an output folder needs", "[scene][limits]") {
  CHECK_THAT(error_of("name = \"" + std::string(201, 'n') + "\"\n"), Catch::StartsWith("1:8: name: 201 characters, above 200"));
  CHECK(error_of("name = \"" + std::string(200, 'n') + "\"\n") == "no error");
  CHECK_THAT(error_of("name = \"a/b\"\n"), Catch::StartsWith("1:8: name: expected letters"));
  CHECK(scene::load_string("", std::string(300, 's') + ".toml").name == std::string(200, 's'));
}

TEST_CASE("PGM maps: every header field and the data's length are checked", "[scene][limits][map]") {
  CHECK_THAT(image_error("P5\n10 10\n255\n" + std::string(50, '\xff')),
             Catch::Equals("is truncated: 50 bytes of pixels, where 10 x 10 pixels need 100"));
  CHECK_THAT(image_error("P5\n2 2\n0\n" + std::string(4, '\0')), Catch::StartsWith("has maxval 0 in its header"));
  CHECK_THAT(image_error("P5\n2 2\n65536\n" + std::string(8, '\0')), Catch::StartsWith("has maxval 65536"));
  CHECK_THAT(image_error("P5\n-10 10\n255\n"), Catch::Equals("has a negative width in its header"));
  CHECK_THAT(image_error("P5\n0 10\n255\n"), Catch::StartsWith("has 0 x 10 pixels in its header"));
  CHECK_THAT(image_error("P5\n20001 1\n255\n"), Catch::StartsWith("has 20001 x 1 pixels; a map has at most 20000"));
  CHECK_THAT(image_error("P5\n99999999999 1\n255\n"), Catch::StartsWith("has an absurd width"));
  CHECK_THAT(image_error("P5\n2 2"), Catch::StartsWith("ends before its header's maxval"));
  CHECK_THAT(image_error("P5\n2 x\n"), Catch::StartsWith("has no number for its header's height"));
  CHECK_THAT(image_error("P2\n2 2\n255\n0 0 0 0\n"), Catch::StartsWith("is a P2"));
  CHECK_THAT(image_error("P5\n2 1\n9\n\x05\x0a"), Catch::Equals("has the value 10 at pixel 1, above its header's maxval 9"));
  CHECK_THAT(image_error("P6\n2 2\n255\n" + std::string(11, '\0')), Catch::StartsWith("is truncated: 11 bytes"));
  CHECK_THAT(image_error("not an image"), Catch::StartsWith("is not an image stb_image reads"));
  // samples scale by maxval (white is maxval); 255 is read as it is; 16 bits big-endian; comments
  const scene::MapImage one = image(std::string("P5\n# a comment\n3 1\n1\n\x00\x01\x01", 24));
  CHECK(one.width == 3);
  CHECK(one.grey == std::vector<std::uint8_t>{0, 255, 255});
  CHECK(image("P5 2 1 255 \x07\xfe").grey == std::vector<std::uint8_t>{7, 254});
  CHECK(image(std::string("P5\n2 1\n65535\n\x80\x00\xff\xff", 17)).grey == std::vector<std::uint8_t>{128, 255});
  CHECK(image(std::string("P6\n1 1\n255\n\xff\x00\x00", 14)).grey == std::vector<std::uint8_t>{76});  // red: (255·77) >> 8, stb_image's weights
}

TEST_CASE("a map's boxes are bounded in number and in size", "[scene][limits][map]") {
  // a checkerboard of 4 x 4 makes 8 boxes; a limit of 5 stops the merging early
  std::vector<std::uint8_t> cells(16);
  for (std::size_t i = 0; i < 16; ++i) cells[i] = static_cast<std::uint8_t>((i + i / 4) % 2);
  CHECK(physics::merge_occupied(cells, 4, 4, 1.0, {0, 0}).size() == 8);
  CHECK(physics::merge_occupied(cells, 4, 4, 1.0, {0, 0}, 5).size() == 5);
  CHECK(physics::merge_occupied(cells, 4, 4, 1.0, {0, 0}, 8).size() == 8);
}

TEST_CASE("shapes are checked as Box2D gets them, in single precision", "[physics][limits]") {
  const double slop = physics::smallest_length();
  CHECK(slop == Approx(0.005));
  CHECK(physics::polygon_problem(physics::make_box({0, 0}, 0.005, 0.005, 0.0).points).empty());
  CHECK_THAT(physics::polygon_problem(physics::make_box({0, 0}, 0.0049, 1.0, 0.0).points),
             Catch::StartsWith("two of its corners (0 and 1) are 4.9 mm apart"));
  // 5 cm at x = 900 km: float's step there is 6.25 cm, so two corners fall together
  CHECK(physics::polygon_problem(physics::make_box({0, 0}, 0.05, 0.05, 0.0).points).empty());
  CHECK_THAT(physics::polygon_problem(physics::make_box({9e5, 0}, 0.05, 0.05, 0.0).points), Catch::Contains("apart"));
  // a thin sliver: corners far apart, on one line in float
  CHECK_THAT(physics::polygon_problem(std::vector<physics::Vec2>{{0, 0}, {1, 0}, {2, 1e-9}}), Catch::Contains("area"));
  CHECK_THAT(physics::polygon_problem(std::vector<physics::Vec2>{{100, 100}, {101, 100}, {102, 100 + 1e-9}}),
             Catch::Contains("2 of its 3 corners are on Box2D's convex hull"));
  CHECK_THAT(physics::polygon_problem(std::vector<physics::Vec2>{{0, 0}, {1, 0}}), Catch::StartsWith("a polygon has 3 to 8"));
  CHECK(physics::edge_problem({0, 0}, {0.005, 0}).empty());
  CHECK_FALSE(physics::edge_problem({0, 0}, {0.004, 0}).empty());
  CHECK_FALSE(physics::edge_problem({1e6, 0}, {1e6 + 0.03, 0}).empty());  // 0.03 m rounds away at 1e6
  CHECK(physics::circle_problem({0, 0}, 0.0025).empty());
  CHECK_FALSE(physics::circle_problem({0, 0}, 0.002).empty());
  physics::RobotsDef r;
  r.length = 1e-9;
  CHECK(std::string(physics::chassis_problem(r).key) == "length");
  r.length = 0.3, r.mass = 1e-300;
  CHECK(std::string(physics::chassis_problem(r).key) == "mass");
  r.mass = 1.0, r.shape = physics::Shape::disc, r.radius = 1e-9;
  CHECK(std::string(physics::chassis_problem(r).key) == "radius");
  r.radius = 0.1;
  CHECK(physics::chassis_problem(r).key == nullptr);
}

TEST_CASE("every shape is refused at its key before it reaches Box2D", "[scene][limits]") {
  const std::string robots = "[network]\nagents = 4\ndimensions = 2\n[physics]\nenabled = true\n";
  CHECK_THAT(error_of(robots + "[[obstacle]]\nshape = \"box\"\ncenter = [30.0, 30.0]\nsize = [0.002, 0.5]\n"),
             Catch::StartsWith("9:8: obstacle[0].size: the box: two of its corners") && Catch::Contains("b2_linearSlop"));
  CHECK_THAT(error_of(robots + "[[obstacle]]\nshape = \"polygon\"\npoints = [[30, 30], [30.001, 30], [30, 30.001]]\n"),
             Catch::StartsWith("8:10: obstacle[0].points: two of its corners"));
  CHECK_THAT(error_of(robots + "[[obstacle]]\nshape = \"circle\"\ncenter = [30.0, 30.0]\nradius = 1e-4\n"),
             Catch::StartsWith("9:10: obstacle[0].radius: its diameter is 0.2 mm"));
  CHECK_THAT(error_of(robots + "[[obstacle]]\nshape = \"polyline\"\npoints = [[30, 30], [30.002, 30]]\n"),
             Catch::StartsWith("8:10: obstacle[0].points: segment 0: a segment is 2 mm"));
  CHECK_THAT(error_of(robots + "[robots]\nlength = 1e-9\n"), Catch::StartsWith("7:10: robots.length: the chassis' side"));
  CHECK_THAT(error_of(robots + "[robots]\nshape = \"disc\"\nradius = 1e-9\n"), Catch::StartsWith("8:10: robots.radius"));
  CHECK_THAT(error_of(robots + "arena_width = 1e-9\n"), Catch::StartsWith("6:15: physics.arena_width: a wall of the arena"));
  CHECK_THAT(error_of(robots + "[initial]\nlow = -1e30\nhigh = 1e30\n"), Catch::Contains("beyond ±1e6 m"));
  // a polyline of more than 10000 points, and more than 20000 parts in all
  std::string line = "points = [";
  for (int i = 0; i <= 10000; ++i) line += (i ? ", [" : "[") + std::to_string(0.01 * i) + ", 40.0]";
  CHECK_THAT(error_of(robots + "[[obstacle]]\nshape = \"polyline\"\n" + line + "]\n"),
             Catch::StartsWith("8:10: obstacle[0].points: 10001 points, above the 10000 a polyline may have"));
  std::string many;
  for (int i = 0; i < 20001; ++i)
    many += "[[obstacle]]\nshape = \"circle\"\ncenter = [" + std::to_string(100 + i) + ", 40.0]\nradius = 0.1\n";
  CHECK_THAT(error_of(robots + many), Catch::Contains("obstacle[20000]: 20001 obstacle parts") &&
                                          Catch::Contains("above the 20000 a scene may have"));
}
