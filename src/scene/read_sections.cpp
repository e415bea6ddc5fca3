// The sections of a scene file other than [network]: [initial], [gain], [convergence], [expect],
// [physics], [robots], [render] and [output].
#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "names.hpp"
#include "sections.hpp"
#include "values.hpp"
#include "vipro/core/large_pages.hpp"
#include "vipro/core/rng.hpp"
#include "vipro/physics/shape_limits.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

namespace {

// a number as the user wrote it, in its shortest exact form (1e+308, not 309 digits)
std::string shortest(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

}  // namespace

std::vector<double> read_initial(Section& init, std::int32_t agents, std::int32_t dims,
                                 std::uint32_t seed) {
  const std::size_t count = static_cast<std::size_t>(agents) * static_cast<std::size_t>(dims);
  const bool has_range = init.has("low") || init.has("high");
  const double low = init.number("low", -5.0, -1e300, 1e300);
  const double high = init.number("high", 5.0, -1e300, 1e300);
  if (const toml::node* values = init.find("values")) {
    if (has_range)
      init.fail(*values, "initial.values and initial.low/high exclude each other: give the states or "
                         "the range to draw them from");
    const toml::array& arr = expect_array(init, *values, "initial.values");
    if (arr.size() != static_cast<std::size_t>(agents))
      init.fail(*values, "initial.values: expected " + std::to_string(agents) +
                             " entries (network.agents), found " + std::to_string(arr.size()));
    std::vector<double> out;
    out.reserve(count);
    auto checked = [&](std::vector<double> v) {  // δ(0) and the mean must be finite doubles
      for (double x : v)  // so that (x_j - x_i) + (x_k - x_i) in the update cannot overflow
        if (std::fabs(x) > 1e300)
          init.fail(*values, "initial.values: states must lie within ±1e300 (the update's differences and sums "
                             "must stay finite doubles); found " + shortest(x));
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      if (!v.empty() && !std::isfinite(*hi - *lo))
        init.fail(*values, "initial.values: the spread of the states overflows a double (largest minus smallest "
                           "is beyond 1.8e308); scale the states down");
      return v;
    };
    if (dims == 1) return checked(read_numbers(init, arr, "initial.values"));
    for (const toml::node& e : arr) {
      const std::string what = "initial.values entry";
      auto v = read_numbers(init, expect_array(init, e, what), what);
      if (v.size() != static_cast<std::size_t>(dims))
        init.fail(e, what + ": expected [x, y] (network.dimensions = 2)");
      out.insert(out.end(), v.begin(), v.end());
    }
    return checked(std::move(out));
  }
  if (!(low < high)) init.fail(init.has("low") ? "low" : "high", "initial: low must be below high");
  if (!std::isfinite(high - low)) init.fail("high", "initial: high - low overflows a double");
  // numpy.random.RandomState(seed).uniform(low, high, (agents, dims)), row-major
  std::vector<double> out;
  core::reserve_on_huge_pages(out, count);  // 8 MB at 10^6 agents: 4 huge pages, not 2048 faults
  out.resize(count);
  core::NumpyRandom rng(seed);
  rng.uniform(low, high, out);
  return out;
}

std::vector<double> read_initial_velocities(Section& init, std::int32_t agents, std::int32_t dims, bool second_order) {
  const toml::node* node = init.find("velocities");
  if (!node) return {};
  if (!second_order)
    init.fail(*node, "initial.velocities: only a second-order law has velocities (protocol.law = \"second-order\")");
  const toml::array& arr = expect_array(init, *node, "initial.velocities");
  if (arr.size() != static_cast<std::size_t>(agents))
    init.fail(*node, "initial.velocities: expected " + std::to_string(agents) + " entries (network.agents), found " +
                         std::to_string(arr.size()));
  std::vector<double> out;
  if (dims == 1) out = read_numbers(init, arr, "initial.velocities");
  else
    for (const toml::node& e : arr) {
      const std::string what = "initial.velocities entry";
      auto v = read_numbers(init, expect_array(init, e, what), what);
      if (v.size() != static_cast<std::size_t>(dims)) init.fail(e, what + ": expected [vx, vy] (network.dimensions = 2)");
      out.insert(out.end(), v.begin(), v.end());
    }
  for (double v : out)
    if (std::fabs(v) > 1e300) init.fail(*node, "initial.velocities: velocities must lie within ±1e300");
  return out;
}

core::GainDef read_gain(Section& g) {
  core::GainDef def;
  def.mode = choose(g, "mode", core::GainMode::adaptive, gain_modes);
  def.value = g.number("value", def.value, 0.0, 1e6, true);
  def.min = g.number("min", def.min, 0.0, 1e6, true);
  def.max = g.number("max", def.max, 0.0, 1e6, true);
  def.age_scale = g.number("age_scale", def.age_scale, 0.0, 1e9, true);
  if (def.mode != core::GainMode::constant && def.min > def.max)
    g.fail(g.has("min") ? "min" : "max", "gain: min must not exceed max");
  return def;
}

metrics::ExpectDef read_expect(Section& e, std::int64_t steps) {
  metrics::ExpectDef d;
  d.converged = e.optional_boolean("converged");
  d.within = e.optional_integer("within", 0, steps);
  d.later_than = e.optional_integer("later_than", 0, steps);
  d.settled = e.optional_boolean("settled");
  d.settled_within = e.optional_integer("settled_within", 0, steps);
  d.diverged = e.optional_boolean("diverged");
  d.verdict = choose_optional(e, "verdict", verdicts);
  d.final_disagreement_below = e.optional_number("final_disagreement_below", 0.0, 1e300);
  d.max_drift = e.optional_number("max_drift", 0.0, 1e300);
  d.consensus_value = e.optional_number("consensus_value", -1e300, 1e300);
  d.consensus_tolerance = e.number("consensus_tolerance", d.consensus_tolerance, 0.0, 1e300);
  d.claim = e.text("claim", "");
  for (unsigned char c : d.claim)  // it is printed to the terminal and into a table row
    if (c < 0x20 || c == 0x7F) e.fail("claim", "expect.claim: control characters are not allowed (one line of text)");
  d.physical_converged = e.optional_boolean("physical_converged");
  d.physical_within = e.optional_integer("physical_within", 0, steps);
  d.physical_settled = e.optional_boolean("physical_settled");
  d.max_collisions = e.optional_integer("max_collisions", 0, std::numeric_limits<std::int64_t>::max());
  d.max_robot_contacts = e.optional_integer("max_robot_contacts", 0, std::numeric_limits<std::int64_t>::max());
  d.max_wall_contacts = e.optional_integer("max_wall_contacts", 0, std::numeric_limits<std::int64_t>::max());
  d.all_arrived = e.optional_boolean("all_arrived");
  d.min_clearance_above = e.optional_number("min_clearance_above", -1e6, 1e6);
  d.tracking_max_below = e.optional_number("tracking_max_below", 0.0, 1e300);
  d.physical_verdict = choose_optional(e, "physical_verdict", physical_verdicts);
  d.stays_connected = e.optional_boolean("stays_connected");
  d.min_lambda2_above = e.optional_number("min_lambda2_above", -1e300, 1e300);
  d.reference_within = e.optional_integer("reference_within", 0, steps);
  d.reference_error_below = e.optional_number("reference_error_below", 0.0, 1e300);
  d.saved_above = e.optional_number("saved_above", 0.0, 1.0);
  if (d.within && d.later_than && *d.later_than >= *d.within)
    e.fail("later_than", "expect: later_than must be below within");
  return d;
}

physics::PhysicsDef read_physics(Section& s) {
  physics::PhysicsDef d;
  d.enabled = s.boolean("enabled", d.enabled);
  d.coupling = choose(s, "coupling", physics::Coupling::reference, couplings);
  d.period = s.number("period", d.period, 0.0, 3600.0, true);
  d.substeps = static_cast<std::int32_t>(s.integer("substeps", d.substeps, 1, 1000));
  d.velocity_iterations = static_cast<std::int32_t>(s.integer("velocity_iterations", d.velocity_iterations, 1, 100));
  d.position_iterations = static_cast<std::int32_t>(s.integer("position_iterations", d.position_iterations, 1, 100));
  d.arena_width = s.number("arena_width", d.arena_width, 0.0, 1e6);
  d.arena_height = s.number("arena_height", d.arena_height, 0.0, 1e6);
  d.arena_margin = s.number("arena_margin", d.arena_margin, 0.0, 1e6);
  d.gravity = s.number("gravity", d.gravity, 0.0, 1e3, true);
  return d;
}

namespace {

// [robots] controller and assignment: "navigate" wherever robots share a plane, lanes stay direct
void read_navigation(Section& s, physics::RobotsDef& d, const physics::PhysicsDef& physics) {
  const bool plane = d.mapping == physics::Mapping::plane;
  d.controller = choose(s, "controller", plane ? physics::ControllerKind::navigate : physics::ControllerKind::direct, controllers);
  d.safety_margin = s.number("safety_margin", d.safety_margin, 0.0, 100.0);
  d.time_horizon = s.number("time_horizon", d.time_horizon, 0.0, 1e4, true);
  d.plan_resolution = s.number("plan_resolution", d.plan_resolution, 0.0, 100.0, true);
  d.replan_distance = s.number("replan_distance", d.replan_distance, 0.0, 1e6);
  d.max_neighbours = static_cast<std::int32_t>(s.integer("max_neighbours", d.max_neighbours, 1, 1000));
  d.assignment = choose(s, "assignment", physics::Assignment::fixed, assignments);
  d.assignment_interval = s.number("assignment_interval", d.assignment_interval, 0.0, 1e9);
  if (d.assignment == physics::Assignment::optimal) {
    if (!plane) s.fail("assignment", "robots.assignment = \"optimal\" needs robots.mapping = \"plane\" (lanes have no slots to choose)");
    if (d.formation == physics::Formation::none)
      s.fail("assignment", "robots.assignment = \"optimal\" needs a formation (robots.formation = \"none\" has one slot for all)");
    if (physics.coupling == physics::Coupling::feedback)
      s.fail("assignment", "robots.assignment = \"optimal\" needs physics.coupling = \"reference\": in feedback coupling a "
                           "robot's position is its state plus its slot, so the slots are where the robots start");
  } else if (s.has("assignment_interval")) {
    s.fail("assignment_interval", "robots.assignment_interval needs robots.assignment = \"optimal\"");
  }
}

}  // namespace

physics::RobotsDef read_robots(Section& s, std::int32_t dims, std::int32_t agents, const physics::PhysicsDef& physics) {
  const bool enabled = physics.enabled;
  physics::RobotsDef d;
  d.mapping = choose(s, "mapping", dims == 2 ? physics::Mapping::plane : physics::Mapping::lanes, mappings);
  if (enabled) {
    if (d.mapping == physics::Mapping::lanes && dims != 1)
      s.fail("mapping", "robots.mapping = \"lanes\" needs network.dimensions = 1");
    if (d.mapping == physics::Mapping::plane && dims != 2)
      s.fail("mapping", "robots.mapping = \"plane\" needs network.dimensions = 2");
  }
  constexpr double big = 1e6;
  d.scale = s.number("scale", d.scale, 0.0, big, true);
  d.origin_x = s.number("origin_x", d.origin_x, -big, big);
  d.origin_y = s.number("origin_y", d.origin_y, -big, big);
  d.lane_spacing = s.number("lane_spacing", d.lane_spacing, 0.0, big, true);
  d.formation = choose(s, "formation", physics::Formation::circle, formations);
  d.formation_spacing = s.number("formation_spacing", d.formation_spacing, 0.0, big, true);
  if (const toml::node* off = s.find("offsets")) {
    if (d.formation != physics::Formation::custom)
      s.fail(*off, "robots.offsets needs robots.formation = \"custom\"");
    const toml::array& arr = expect_array(s, *off, "robots.offsets");
    if (arr.size() != static_cast<std::size_t>(agents))
      s.fail(*off, "robots.offsets: expected " + std::to_string(agents) + " [dx, dy] pairs (network.agents), found " +
                       std::to_string(arr.size()));
    for (const toml::node& e : arr) {
      auto v = read_numbers(s, expect_array(s, e, "robots.offsets entry"), "robots.offsets entry");
      if (v.size() != 2) s.fail(e, "robots.offsets entry: expected [dx, dy] in metres");
      d.offsets.emplace_back(v[0], v[1]);
    }
  } else if (d.formation == physics::Formation::custom) {
    s.fail("formation", "robots.formation = \"custom\" needs robots.offsets");
  }
  d.shape = choose(s, "shape", physics::Shape::box, shapes);
  d.length = s.number("length", d.length, 0.0, 100.0, true);
  d.width = s.number("width", d.width, 0.0, 100.0, true);
  d.radius = s.number("radius", d.radius, 0.0, 100.0, true);
  d.mass = s.number("mass", d.mass, 0.0, 1e6, true);
  d.wheel_base = s.number("wheel_base", d.wheel_base, 0.0, 100.0, true);
  d.max_wheel_speed = s.number("max_wheel_speed", d.max_wheel_speed, 0.0, 100.0, true);
  d.max_wheel_accel = s.number("max_wheel_accel", d.max_wheel_accel, 0.0, 1e4, true);
  d.wheel_force = s.number("wheel_force", d.wheel_force, 0.0, 1e6, true);
  d.wheel_gain = s.number("wheel_gain", d.wheel_gain, 0.0, 1e6, true);
  d.lateral_friction = s.number("lateral_friction", d.lateral_friction, 0.0, 100.0);
  d.restitution = s.number("restitution", d.restitution, 0.0, 1.0);
  d.friction = s.number("friction", d.friction, 0.0, 100.0);
  d.k_distance = s.number("k_distance", d.k_distance, 0.0, 1e4, true);
  d.k_heading = s.number("k_heading", d.k_heading, 0.0, 1e4, true);
  d.position_tolerance = s.number("position_tolerance", d.position_tolerance, 0.0, 100.0, true);
  d.stuck_time = s.number("stuck_time", d.stuck_time, 0.0, 1e9, true);
  d.start = choose(s, "start", physics::StartRule::drawn, start_rules);
  read_navigation(s, d, physics);
  if (enabled)
    if (const physics::ChassisProblem p = physics::chassis_problem(d); p.key)
      s.fail(p.key, "robots." + std::string(p.key) + ": " + p.message);
  return d;
}

namespace {

render::Rgb read_colour(Section& s, const toml::node& n, const std::string& what) {
  const auto text = n.value<std::string_view>();
  auto hex = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::tolower(c) - 'a' + 10; };
  const bool ok = text && text->size() == 7 && (*text)[0] == '#' &&
                  std::all_of(text->begin() + 1, text->end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
  if (!ok) s.fail(n, what + ": expected a colour \"#rrggbb\", found " + describe(n));
  auto byte = [&](int k) { return static_cast<float>(hex((*text)[1 + 2 * k]) * 16 + hex((*text)[2 + 2 * k])) / 255.0f; };
  return {byte(0), byte(1), byte(2)};
}

// render.font: a regular file of at most 64 MiB that starts like a TrueType or OpenType font (the
// renderer reads it with FreeType, and says so at this key if FreeType cannot use it)
void check_font_file(Section& s, const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) s.fail("font", "render.font: no such file '" + file + "'");
  if (!std::filesystem::is_regular_file(status)) s.fail("font", "render.font: '" + file + "' is not a regular file");
  if (std::filesystem::file_size(file, ec) > render::max_font_bytes)
    s.fail("font", "render.font: '" + file + "' is larger than 64 MiB");
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  const std::string m(magic, 4);
  if (!in || !(m == std::string("\0\1\0\0", 4) || m == "true" || m == "OTTO" || m == "ttcf"))
    s.fail("font", "render.font: '" + file + "' is not a TrueType or OpenType font");
}

// figure_formats = ["png", "svg", "pdf"] (distinct, at least one), figure_size = [w, h] inches,
// figure_dpi: the PNG's resolution
void read_figure_keys(Section& s, render::RenderDef& d) {
  if (const toml::node* f = s.find("figure_formats")) {
    const toml::array& arr = expect_array(s, *f, "render.figure_formats");
    if (arr.empty()) s.fail(*f, "render.figure_formats: expected at least one of \"png\", \"svg\", \"pdf\"");
    d.figure_formats.clear();
    for (const toml::node& n : arr) {
      const auto text = n.value<std::string_view>();
      const auto* hit = text ? std::find_if(figure_formats.begin(), figure_formats.end(), [&](const auto& e) { return e.name == *text; })
                             : figure_formats.end();
      if (hit == figure_formats.end())
        s.fail(n, "render.figure_formats: expected \"png\", \"svg\" or \"pdf\", found " + describe(n));
      if (std::find(d.figure_formats.begin(), d.figure_formats.end(), hit->value) != d.figure_formats.end())
        s.fail(n, "render.figure_formats: \"" + std::string(*text) + "\" is listed twice");
      d.figure_formats.push_back(hit->value);
    }
  }
  if (const toml::node* f = s.find("figure_size")) {
    const toml::array& arr = expect_array(s, *f, "render.figure_size");
    if (arr.size() != 2) s.fail(*f, "render.figure_size: expected [width, height] in inches");
    double wh[2];
    for (std::size_t k = 0; k < 2; ++k) {
      const auto v = arr[k].value<double>();
      if (!v || !(*v >= 1.0 && *v <= 40.0))
        s.fail(arr[k], "render.figure_size: expected inches from 1 to 40, found " + describe(arr[k]));
      wh[k] = *v;
    }
    d.figure_width_in = wh[0], d.figure_height_in = wh[1];
  }
  d.figure_dpi = s.number("figure_dpi", d.figure_dpi, 30.0, 1200.0);
  if (d.figure_width_in * d.figure_dpi > 20000 || d.figure_height_in * d.figure_dpi > 20000)
    s.fail("figure_dpi", "render.figure_dpi: a PNG of more than 20000 pixels across (figure_size x figure_dpi)");
}

}  // namespace

render::RenderDef read_render(Section& s) {
  render::RenderDef d;
  d.enabled = s.boolean("enabled", d.enabled);
  d.width = static_cast<std::int32_t>(s.integer("width", d.width, 16, 7680));
  d.height = static_cast<std::int32_t>(s.integer("height", d.height, 16, 4320));
  d.fps = static_cast<std::int32_t>(s.integer("fps", d.fps, 1, 240));
  d.every = static_cast<std::int32_t>(s.integer("every", d.every, 1, max_steps));
  d.frames = s.boolean("frames", d.frames);
  d.video = s.boolean("video", d.video);
  d.figures = s.boolean("figures", d.figures);
  d.antialiasing = choose(s, "antialiasing", render::Antialiasing::shader, antialiasing_modes);
  d.samples = static_cast<std::int32_t>(s.integer("samples", d.samples, 1, 64));
  d.trail = static_cast<std::int32_t>(s.integer("trail", d.trail, 0, 10000));
  d.range_circle = static_cast<std::int32_t>(s.integer("range_circle", d.range_circle, -1, 100000000));
  d.video_preset = std::string(choose(s, "video_preset", std::string_view("veryfast"), video_presets));
  d.video_crf = static_cast<std::int32_t>(s.integer("video_crf", d.video_crf, 0, 51));
  if (const toml::node* bg = s.find("background")) d.background = read_colour(s, *bg, "render.background");
  if (const toml::node* pal = s.find("palette")) {
    const toml::array& arr = expect_array(s, *pal, "render.palette");
    if (arr.empty()) s.fail(*pal, "render.palette: expected at least one colour");
    for (const toml::node& c : arr) d.palette.push_back(read_colour(s, c, "render.palette entry"));
  }
  read_figure_keys(s, d);
  d.font = s.text("font", d.font);
  if (const toml::node* f = s.find("font")) {
    check_font_file(s, d.font);
    const auto& where = f->source();
    d.font_file = where.path ? *where.path : s.origin_file();
    d.font_line = static_cast<std::int64_t>(where.begin.line);
    d.font_column = static_cast<std::int64_t>(where.begin.column);
  }
  return d;
}

metrics::ConvergenceDef read_convergence(Section& c) {
  metrics::ConvergenceDef d;
  d.tolerance = c.number("tolerance", d.tolerance, 0.0, 1e300);
  d.reference = choose(c, "reference", metrics::Reference::mean, references);
  return d;
}

io::OutputDef read_output(Section& s) {
  io::OutputDef d;
  d.states = s.boolean("states", d.states);
  d.every = s.integer("every", d.every, 1, max_steps);
  d.robots = s.boolean("robots", d.robots);
  d.messages = s.boolean("messages", d.messages);
  d.network = s.boolean("network", d.network);
  if (const toml::node* g = s.find("graph")) {
    if (const auto b = g->value<bool>(); b && g->is_boolean()) d.graph = *b ? io::GraphOutput::always : io::GraphOutput::never;
    else if (g->is_string() && *g->value<std::string>() == "auto") d.graph = io::GraphOutput::automatic;
    else s.fail(*g, "output.graph: expected true, false or \"auto\", found " + describe(*g));
  }
  d.graph_format = choose(s, "graph_format", d.graph_format, graph_formats);
  return d;
}

}  // namespace vipro::scene::detail
