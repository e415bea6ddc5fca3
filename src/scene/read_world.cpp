// The world the robots live in: [[obstacle]] tables and the occupancy map of [physics.map].

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <span>

#include "sections.hpp"
#include "values.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/shape_limits.hpp"
#include "vipro/scene/map_image.hpp"

namespace vipro::scene::detail {

namespace {

using std::numbers::pi;
constexpr double big = 1e6;              // m: no coordinate or size beyond a thousand kilometres
constexpr std::uintmax_t max_map_bytes = 256u << 20;
constexpr std::size_t box2d_polygon_vertices = 8;  // b2_maxPolygonVertices

physics::Vec2 read_point(Section& s, const toml::node& n, const std::string& what) {
  const auto v = read_numbers(s, expect_array(s, n, what), what);
  if (v.size() != 2) s.fail(n, what + ": expected [x, y] in metres");
  for (double c : v)
    if (!(std::fabs(c) <= big)) s.fail(n, what + ": coordinates must lie within ±1e6 m");
  return {v[0], v[1]};
}

const toml::node& required(Section& s, const toml::table& t, const toml::node& entry, const char* key,
                           const std::string& what) {
  const toml::node* n = t.get(key);
  if (!n) s.fail(entry, what + ": needs '" + key + "'");
  return *n;
}

double positive(Section& s, const toml::node& n, const std::string& what) {
  const auto v = n.value<double>();
  if (!n.is_number() || !v || !(*v > 0.0 && *v <= big)) s.fail(n, what + ": expected a number in (0, 1e6]");
  return *v;
}

std::vector<physics::Vec2> read_points(Section& s, const toml::node& n, const std::string& what, std::size_t at_least) {
  const toml::array& arr = expect_array(s, n, what);
  std::vector<physics::Vec2> out;
  for (const toml::node& p : arr) out.push_back(read_point(s, p, what + " entry"));
  if (out.size() < at_least) s.fail(n, what + ": expected at least " + std::to_string(at_least) + " points");
  return out;
}

// > 0 when o, a, b turn counter-clockwise
double cross(physics::Vec2 o, physics::Vec2 a, physics::Vec2 b) { return physics::cross(a - o, b - o); }

physics::Obstacle read_obstacle(Section& s, const toml::node& entry, std::size_t index) {
  const std::string what = "obstacle[" + std::to_string(index) + "]";
  const toml::table* t = entry.as_table();
  if (!t) s.fail(entry, what + ": expected a table ([[obstacle]])");
  check_keys(*t, "obstacle", {"shape", "center", "size", "angle", "radius", "points"});
  const toml::node& shape_node = required(s, *t, entry, "shape", what);
  const auto shape = shape_node.value<std::string_view>();
  physics::Obstacle o;
  if (shape == "box") {
    const physics::Vec2 c = read_point(s, required(s, *t, entry, "center", what), what + ".center");
    const toml::node& size = required(s, *t, entry, "size", what);
    const auto wh = read_numbers(s, expect_array(s, size, what + ".size"), what + ".size");
    if (wh.size() != 2 || !(wh[0] > 0.0 && wh[1] > 0.0 && wh[0] <= big && wh[1] <= big))
      s.fail(size, what + ".size: expected [width, height], both in (0, 1e6] m");
    double angle = 0.0;
    if (const toml::node* a = t->get("angle")) {
      if (!a->is_number() || !(std::fabs(*a->value<double>()) <= 360.0)) s.fail(*a, what + ".angle: expected degrees in [-360, 360]");
      angle = *a->value<double>() * pi / 180.0;
    }
    o = physics::make_box(c, wh[0], wh[1], angle);
    if (const std::string p = physics::polygon_problem(o.points); !p.empty()) s.fail(size, what + ".size: the box: " + p);
  } else if (shape == "circle") {
    o.shape = physics::ObstacleShape::circle;
    o.center = read_point(s, required(s, *t, entry, "center", what), what + ".center");
    const toml::node& radius = required(s, *t, entry, "radius", what);
    o.radius = positive(s, radius, what + ".radius");
    if (const std::string p = physics::circle_problem(o.center, o.radius); !p.empty()) s.fail(radius, what + ".radius: " + p);
  } else if (shape == "polygon") {
    o.shape = physics::ObstacleShape::polygon;
    const toml::node& pts = required(s, *t, entry, "points", what);
    o.points = read_points(s, pts, what + ".points", 3);
    if (o.points.size() > box2d_polygon_vertices)
      s.fail(pts, what + ".points: a polygon has at most 8 points (Box2D's limit); split it into several");
    double area = 0.0;
    for (std::size_t i = 0; i < o.points.size(); ++i) area += cross({0, 0}, o.points[i], o.points[(i + 1) % o.points.size()]);
    if (area < 0.0) std::reverse(o.points.begin(), o.points.end());  // counter-clockwise
    const std::size_t n = o.points.size();
    for (std::size_t i = 0; i < n; ++i)
      if (!(cross(o.points[i], o.points[(i + 1) % n], o.points[(i + 2) % n]) > 1e-12))
        s.fail(pts, what + ".points: the polygon must be convex, with no three points on a line");
    if (const std::string p = physics::polygon_problem(o.points); !p.empty()) s.fail(pts, what + ".points: " + p);
  } else if (shape == "polyline") {
    o.shape = physics::ObstacleShape::polyline;
    const toml::node& pts = required(s, *t, entry, "points", what);
    if (pts.is_array() && pts.as_array()->size() > physics::max_polyline_points)
      s.fail(pts, what + ".points: " + std::to_string(pts.as_array()->size()) + " points, above the " +
                      std::to_string(physics::max_polyline_points) + " a polyline may have; simplify it");
    o.points = read_points(s, pts, what + ".points", 2);
    if (const std::string p = physics::obstacle_problem(o); !p.empty()) s.fail(pts, what + ".points: " + p);
  } else {
    s.fail(shape_node, what + ".shape: expected one of box | circle | polygon | polyline, found " + describe(shape_node));
  }
  if (o.shape != physics::ObstacleShape::circle && o.shape != physics::ObstacleShape::polyline) o.center = o.points[0];
  for (const char* k : {"size", "angle"})
    if (o.shape != physics::ObstacleShape::box && t->get(k)) s.fail(*t->get(k), what + "." + k + ": only for shape = \"box\"");
  if (o.shape != physics::ObstacleShape::circle && t->get("radius"))
    s.fail(*t->get("radius"), what + ".radius: only for shape = \"circle\"");
  return o;
}

// the Box2D fixtures the obstacles make: one per polyline segment, one per other shape
std::size_t obstacle_parts(std::span<const physics::Obstacle> obstacles) {
  std::size_t parts = 0;
  for (const physics::Obstacle& o : obstacles)
    parts += o.shape == physics::ObstacleShape::polyline ? o.points.size() - 1 : 1;
  return parts;
}

std::string too_many_parts(std::size_t parts) {
  return std::to_string(parts) + " obstacle parts (polyline segments, shapes, the map's merged boxes), above the " +
         std::to_string(physics::max_obstacle_parts) + " a scene may have";
}

scene::MapImage read_image(Section& m, const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) m.fail("image", "physics.map.image: no such file '" + file + "'");
  if (!std::filesystem::is_regular_file(status)) m.fail("image", "physics.map.image: '" + file + "' is not a regular file");
  if (std::filesystem::file_size(file, ec) > max_map_bytes)
    m.fail("image", "physics.map.image: '" + file + "' is larger than 256 MiB");
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(std::filesystem::file_size(file, ec)));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (ec || !in || in.peek() != std::char_traits<char>::eof())  // a file that changes as it is read
    m.fail("image", "physics.map.image: '" + file + "' cannot be read");
  try {
    return scene::decode_map_image(bytes);
  } catch (const scene::MapImageError& e) {
    m.fail("image", "physics.map.image: '" + file + "' " + e.what());
  }
}

}  // namespace

std::vector<physics::Obstacle> read_obstacles(Section& top, std::vector<toml::source_region>& where) {
  std::vector<physics::Obstacle> out;
  const toml::node* n = top.find("obstacle");
  if (!n) return out;
  const toml::array* arr = n->as_array();
  if (!arr) top.fail(*n, "obstacle: expected [[obstacle]] tables, found " + describe(*n));
  std::size_t parts = 0;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    out.push_back(read_obstacle(top, (*arr)[i], i));
    where.push_back((*arr)[i].source());
    parts += obstacle_parts(std::span<const physics::Obstacle>(&out.back(), 1));
    if (parts > physics::max_obstacle_parts) top.fail((*arr)[i], "obstacle[" + std::to_string(i) + "]: " + too_many_parts(parts));
  }
  return out;
}

void read_map(Section& phys, physics::PhysicsDef& d) {
  Section m = phys.subsection("map");
  const bool given = m.has("image");
  const std::string image = m.text("image", "");
  physics::MapInfo info;
  info.resolution = m.number("resolution", info.resolution, 0.0, 1e3, true);
  if (const toml::node* o = m.find("origin")) {
    const physics::Vec2 p = read_point(m, *o, "physics.map.origin");
    info.origin_x = p.x, info.origin_y = p.y;
  }
  const double occupied = m.number("occupied_threshold", 0.65, 0.0, 1.0);
  const double free = m.number("free_threshold", 0.196, 0.0, 1.0);
  const bool negate = m.boolean("negate", false);
  m.finish();
  if (!given) return;
  if (free > occupied) m.fail("free_threshold", "physics.map: free_threshold must not exceed occupied_threshold");
  // relative to the scene file, as ROS map_server reads a map's YAML
  std::filesystem::path file(image);
  if (file.is_relative() && m.origin_file() != "<default>")
    file = std::filesystem::path(m.origin_file()).parent_path() / file;
  const scene::MapImage g = read_image(m, file.string());
  // map_server: p = (255 − v) / 255 is the occupancy (v / 255 with negate); above occupied_threshold
  // a cell is occupied, below free_threshold free, between them unknown (not a wall here)
  std::vector<std::uint8_t> cells(g.grey.size(), 0);
  auto unknown = std::make_shared<std::vector<bool>>(g.grey.size(), false);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double v = g.grey[i] / 255.0;
    const double p = negate ? v : 1.0 - v;
    cells[i] = p > occupied ? 1 : 0;
    info.occupied_cells += cells[i];
    if (p <= occupied && !(p < free)) (*unknown)[i] = true, ++info.unknown_cells;
  }
  if (info.unknown_cells > 0) info.unknown = std::move(unknown);
  const std::size_t room = physics::max_obstacle_parts - std::min(physics::max_obstacle_parts, obstacle_parts(d.obstacles));
  std::vector<physics::Obstacle> boxes =
      physics::merge_occupied(cells, g.width, g.height, info.resolution, {info.origin_x, info.origin_y}, room + 1);
  if (boxes.size() > room)
    m.fail("image", "physics.map.image: its occupied cells make more than " + std::to_string(room) + " merged boxes, which " +
                        "with the scene's other obstacles is more than the " + std::to_string(physics::max_obstacle_parts) +
                        " obstacle parts a scene may have");
  for (const physics::Obstacle& box : boxes)
    if (const std::string p = physics::polygon_problem(box.points); !p.empty()) {
      char at[120];
      std::snprintf(at, sizeof at, "physics.map: a box of the map's occupied cells (%.4g m a pixel): ", info.resolution);
      m.fail("resolution", at + p);
    }
  info.image = image;
  info.width = g.width, info.height = g.height;
  info.boxes = static_cast<std::int32_t>(boxes.size());
  d.obstacles.insert(d.obstacles.end(), boxes.begin(), boxes.end());
  d.map = info;
}

physics::SensingDef read_sensing(Section& s, std::uint32_t seed, bool physics_enabled) {
  physics::SensingDef d;
  d.position_noise = s.number("position_noise", 0.0, 0.0, 100.0);
  d.heading_noise = s.number("heading_noise", 0.0, 0.0, pi);
  d.odometry_drift = s.number("odometry_drift", 0.0, 0.0, 100.0);
  d.wheel_noise = s.number("wheel_noise", 0.0, 0.0, 100.0);
  d.seed = seed;
  if (d.any() && !physics_enabled) {
    for (const char* k : {"position_noise", "heading_noise", "odometry_drift", "wheel_noise"})
      if (s.has(k)) s.fail(k, "sensing." + std::string(k) + ": sensing noise needs the robots (physics.enabled = true)");
  }
  return d;
}

}  // namespace vipro::scene::detail
