#include "vipro/scene/scene.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <vector>

#include "budget.hpp"
#include "names.hpp"
#include "reader.hpp"
#include "vipro/core/counter_rng.hpp"
#include "vipro/physics/free_starts.hpp"
#include "vipro/physics/layout.hpp"
#include "sections.hpp"
#include "text_limits.hpp"
#include "vipro/core/rng.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/core/trigger_rules.hpp"
#include "vipro/scene/scene_file.hpp"

namespace vipro::scene {

namespace fs = std::filesystem;
using detail::Section;

namespace {

using namespace detail;

// A section of the top-level table: absent, or a table (anything else is an error).
const toml::table* section_table(Section& top, std::string_view key) {
  const toml::node* n = top.find(key);
  if (!n) return nullptr;
  if (!n->is_table())
    top.fail(*n, "'" + std::string(key) + "' must be a section ([" + std::string(key) + "]), found " +
                     detail::describe(*n));
  return n->as_table();
}

// a name is a folder's name (renders/NAME): NAME_MAX is 255 bytes, and the output folder keeps its
// staging folder and lock beside it as ".NAME.XXXXXX.staging" and ".NAME.lock", 16 bytes more
constexpr std::size_t max_name_length = 200;

std::string valid_name(Section& top, std::string name) {
  const bool ok = !name.empty() && name != "." && name != ".." &&
                  std::all_of(name.begin(), name.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
                  });
  if (!ok)
    top.fail("name", "name: expected letters, digits, '-', '_' or '.' (it names the output folder), found '" +
                         detail::shorten(name) + "'");
  if (name.size() > max_name_length)
    top.fail("name", "name: " + std::to_string(name.size()) + " characters, above " + std::to_string(max_name_length) +
                         " (it names the output folder: a file name has at most 255 bytes, and the staging "
                         "folder beside it adds 16)");
  return name;
}

// the refusal of a run that would write more than output_limit_gib, at its `steps` key (the run
// itself may be fine: 10^9 steps without files are only time); none within the limit. Section::fail
// throws the error with its position: caught here, to be thrown by whoever writes the files.
// the links a message of each step may go on: the graph's; a disk's are not known before the run,
// so every ordered pair, as many as its links may reach (network.max_links, from memory_limit_gib)
double messaged_links(const core::ConsensusDef& def) {
  if (def.graph.topology() != core::Topology::disk) return static_cast<double>(def.graph.edge_count());
  const double agents = static_cast<double>(def.graph.agents());
  return std::min(agents * (agents - 1.0), static_cast<double>(def.network.max_links));
}

std::optional<InputError> output_refusal(Section& top, std::int64_t steps, const NetworkParse& network,
                                         const core::ConsensusDef& def, const io::OutputDef& output,
                                         const physics::PhysicsDef& physics, const render::RenderDef& render,
                                         double output_limit) {
  const detail::OutputEstimate writes = detail::output_bytes(
      {.steps = steps,
       .every = output.every,
       .agents = static_cast<double>(network.agents),
       .dimensions = network.dimensions,
       .states = output.states,
       .robots = physics.enabled && output.robots,
       .network = output.network && (def.network.radio.on || def.network.link_timeout >= 0),
       .messages = output.messages && def.network.active(),
       .placed = def.network.radio.on,
       .links = messaged_links(def),
       .frames = render.enabled && render.frames,
       .frame_every = render.every,
       .width = render.width,
       .height = render.height,
       .graph_links = io::graph_file_wanted(output.graph, def.graph.topology() == core::Topology::custom,
                                            def.network.radio.on, def.graph.edge_count())
                          ? static_cast<double>(def.graph.edge_count())
                          : 0.0,
       .graphml = output.graph_format == io::GraphFormat::graphml,
       .unit_weights = def.graph.unit_weights()});
  if (detail::gib(writes.bytes) <= output_limit) return std::nullopt;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "this run would write about %.3g GiB (most of it %s), above output_limit_gib = %.3g; raise "
                "output_limit_gib, keep fewer rows (output.every, render.every) or turn outputs off "
                "(output.states, output.robots, output.messages, output.graph, render.frames)",
                detail::gib(writes.bytes), writes.largest.c_str(), output_limit);
  try {
    top.fail("steps", buf);
  } catch (const InputError& e) {
    return e;
  }
}

// valid but questionable settings, printed unless --quiet
std::vector<std::string> warnings_for(const core::ConsensusDef& def) {
  std::vector<std::string> warnings;
  const double bound = def.graph.max_degree() * def.gain.largest();
  if (def.rule == core::UpdateRule::neighbor && bound > 1.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "gain %.4g x largest degree %.4g = %.4g > 1: the update is no longer a convex "
                  "combination and the states may leave their initial range",
                  def.gain.largest(), def.graph.max_degree(), bound);
    warnings.emplace_back(buf);
  }
  const core::NetworkDef& net = def.network;
  if (net.link_timeout >= 0 && net.link_timeout < net.history_depth(def.delay)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "network.link_timeout = %d is below the oldest a message can be (%d steps): links whose messages "
                  "are merely slow drop out of the sums until they arrive",
                  net.link_timeout, net.history_depth(def.delay));
    warnings.emplace_back(buf);
  }
  return warnings;
}

// the node of a [[robot]] table a layout report names: the key (the goals' entry), or the table
const toml::node& plan_node(const toml::table& t, const std::string& key, std::int32_t goal_index) {
  const toml::node* at = t.get(key);
  if (key == "goals" && t.get("goal")) at = t.get("goal");
  else if (at && at->is_array() && goal_index >= 0 && static_cast<std::size_t>(goal_index) < at->as_array()->size())
    at = at->as_array()->get(static_cast<std::size_t>(goal_index));
  return at ? *at : static_cast<const toml::node&>(t);
}

// a layout error about a [[robot]] table, at its key
[[noreturn]] void fail_at_plan(const toml::table& t, const physics::LayoutReport& layout, const detail::Origin& origin) {
  detail::fail_at(plan_node(t, layout.robot_key, layout.goal_index), origin, layout.error);
}

// "file:line:column: message", as an error at `at` would print it (nullptr: the message alone)
std::string located(const toml::node* at, const detail::Origin& origin, const std::string& message) {
  if (!at) return message;
  try {
    detail::fail_at(*at, origin, message);
  } catch (const InputError& e) {
    return e.what();
  }
}

Model build(const toml::table& root, const std::string& file, std::string default_name,
            const std::vector<std::string>& override_args, Purpose purpose, int ranks) {
  detail::Overrides overrides(override_args);
  const detail::Origin origin{file};
  std::set<std::string> known;
  detail::KeysRead read;  // what each key read held (the model's fingerprint of its scene), where it was given
  Section top(&root, "", overrides, origin, known, &read);
  std::string name = valid_name(top, top.text("name", std::move(default_name)));
  const auto seed = static_cast<std::uint32_t>(top.integer("seed", 302, 0, 4294967295LL));
  const std::int64_t steps = top.integer("steps", 2000, 1, max_steps);
  const double memory_limit = top.number("memory_limit_gib", 16.0, 0.0, 1e6, true);
  const double output_limit = top.number("output_limit_gib", 20.0, 0.0, 1e9, true);

  std::map<std::string_view, const toml::table*> tables;
  for (std::string_view s : detail::section_names) tables[s] = section_table(top, s);
  auto section = [&](std::string_view s) { return Section(tables[s], std::string(s), overrides, origin, known, &read); };
  Section net = section("network"), init = section("initial"), gain = section("gain"), proto = section("protocol"),
          conv = section("convergence"), exp = section("expect"), phys = section("physics"), rob = section("robots"),
          sens = section("sensing"), ren = section("render"), outp = section("output");

  NetworkParse network = read_network(net, seed, memory_limit, ranks, purpose == Purpose::analysis);
  core::ConsensusDef def{.graph = std::move(network.graph), .delay = network.delay, .rule = network.rule,
                         .gain = {}, .dimensions = network.dimensions,
                         .initial = read_initial(init, network.agents, network.dimensions, seed),
                         .initial_velocity = {},
                         .network = std::move(network.links), .protocol = {}, .law = {}};
  const bool drawn = !init.has("values");
  const double low = init.number("low", -5.0, -1e300, 1e300), high = init.number("high", 5.0, -1e300, 1e300);
  const bool graph_uses_seed = network.topology == core::Topology::random && !net.has("graph_seed");
  const bool links_use_seed = def.network.active() && !net.has("link_seed");
  def.gain = read_gain(gain);  // sections in a fixed order: which error is reported first never changes
  def.protocol = read_protocol(proto, network.agents, network.dimensions, steps);
  def.initial_velocity = read_initial_velocities(init, network.agents, network.dimensions,
                                                 def.protocol.law == core::Law::second_order);
  if (!def.protocol.event_triggered() && exp.has("saved_above"))
    exp.fail("saved_above", "expect.saved_above: messages are saved only with protocol.trigger = \"event\"");
  if (const auto broken = core::broken_trigger_rule(def))  // at its key in [protocol]
    proto.fail(std::string_view(broken->key).substr(std::string_view("protocol.").size()), broken->message);
  const metrics::ConvergenceDef convergence = read_convergence(conv);
  metrics::ExpectDef expect = read_expect(exp, steps);
  if (!def.network.radio.on && def.network.link_timeout < 0)
    for (std::string_view k : {"stays_connected", "min_lambda2_above"})
      if (exp.has(k))
        exp.fail(k, "expect." + std::string(k) + ": the connectivity is measured with network.radio or "
                    "network.link_timeout (the links are fixed otherwise)");
  if (!def.protocol.led())
    for (std::string_view k : {"reference_within", "reference_error_below"})
      if (exp.has(k))
        exp.fail(k, "expect." + std::string(k) + ": needs a leader (protocol.leader): the tracking error is the "
                    "others' distance from its reference");
  physics::PhysicsDef physics = read_physics(phys);
  if (def.protocol.event_triggered() && physics.enabled && physics.coupling == physics::Coupling::feedback)
    phys.fail("coupling", "physics.coupling = \"feedback\": with protocol.trigger = \"event\" the broadcasts are decided on "
                          "the law's states, before the measured ones replace them; use reference coupling");
  if (def.network.radio.robots_block && !physics.enabled)
    net.subsection("radio").fail("robots_block", "network.radio.robots_block: without the physics there are no robots "
                                                 "to stand in the way (physics.enabled = true)");
  std::vector<toml::source_region> obstacle_where;  // where each [[obstacle]] table is
  physics.obstacles = read_obstacles(top, obstacle_where);
  read_map(phys, physics);
  physics.sensing = read_sensing(sens, seed, physics.enabled);
  physics::RobotsDef robots = read_robots(rob, network.dimensions, network.agents, physics);
  std::vector<const toml::table*> robot_where;  // robot i's [[robot]] table, or nullptr
  robots.plans = read_robot_tables(top, network.agents, physics, robots, robot_where);
  const render::RenderDef render = read_render(ren);
  const io::OutputDef output = read_output(outp);

  // unknown keys last, once every known key has been registered (for the suggestions)
  top.finish();
  for (Section* s : {&net, &init, &gain, &proto, &conv, &exp, &phys, &rob, &sens, &ren, &outp}) s->finish();
  overrides.check_all_used(known);
  render::RenderDef unrendered = render;
  unrendered.enabled = false;
  Model::OutputRefusal outputs_refused{
      .rendered = output_refusal(top, steps, network, def, output, physics, render, output_limit),
      .unrendered = output_refusal(top, steps, network, def, output, physics, unrendered, output_limit)};
  if (purpose == Purpose::run && outputs_refused.rendered) throw *outputs_refused.rendered;
  std::vector<std::string> warnings = warnings_for(def);
  for (std::string& w : trigger_warnings(def)) warnings.push_back(std::move(w));
  if (physics.enabled) {
    std::vector<double> x0(def.initial.size());  // agent-major -> coordinate-major
    const auto n = static_cast<std::size_t>(network.agents), dims = static_cast<std::size_t>(network.dimensions);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < dims; ++c) x0[c * n + i] = def.initial[i * dims + c];
    if (drawn && robots.start == physics::StartRule::free) {  // starts that do not fit drawn again
      const physics::FreeStartDraw draw{.low = low, .high = high, .uniform = [seed](std::uint64_t index, std::uint64_t attempt) {
        return core::counter_uniform(seed, index, attempt, core::Stream::start);
      }};
      if (const std::string why = physics::free_starts(physics, robots, network.agents, x0, draw); !why.empty())
        rob.fail("start", why);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < dims; ++c) def.initial[i * dims + c] = x0[c * n + i];
    }
    physics::LayoutReport layout = physics::check_layout(physics, robots, network.agents, x0);
    if (!layout.error.empty() && layout.robot >= 0 && robot_where[static_cast<std::size_t>(layout.robot)])
      fail_at_plan(*robot_where[static_cast<std::size_t>(layout.robot)], layout, origin);
    if (!layout.error.empty() && layout.obstacle >= 0) {
      if (static_cast<std::size_t>(layout.obstacle) < obstacle_where.size())
        detail::fail_at(obstacle_where[static_cast<std::size_t>(layout.obstacle)], origin, layout.error);
      phys.fail("map", "physics.map: " + layout.error);  // the error names the map's wall and where it is
    }
    if (layout.error_key == "start") {  // at the key the far start comes from, with its position
      double farthest = 0.0;
      for (double v : def.initial) farthest = std::max(farthest, std::fabs(v));
      if (farthest <= 1e6 && rob.has("scale")) rob.fail("scale", "robots.scale: " + layout.error);
      if (!drawn) init.fail("values", "initial.values: " + layout.error);
      const bool high_is_far = !init.has("low") || (init.has("high") && std::fabs(high) >= std::fabs(low));
      const std::string key = high_is_far ? "high" : "low";
      if (init.has(key)) init.fail(key, "initial." + key + ": " + layout.error);
      phys.fail("enabled", "physics: " + layout.error);
    }
    if (!layout.error.empty()) phys.fail(layout.error_key, layout.error);
    warnings.insert(warnings.end(), layout.warnings.begin(), layout.warnings.end());
    for (const physics::LayoutReport::Located& w : layout.located_warnings) {
      const toml::table* t = w.robot >= 0 ? robot_where[static_cast<std::size_t>(w.robot)] : nullptr;
      warnings.push_back(located(t ? &plan_node(*t, w.robot_key, w.goal_index) : phys.find("map"), origin, w.message));
    }
  }
  try {
    return Model{.name = std::move(name),
                 .source = file,
                 .overrides = override_args,
                 .seed = seed,
                 .steps = steps,
                 .memory_limit_gib = memory_limit,
                 .consensus = core::Consensus(std::move(def)),
                 .topology_label = network.label,
                 .partition = network.partition,
                 .convergence = convergence,
                 .expect = std::move(expect),
                 .physics = physics,
                 .robots = robots,
                 .render = render,
                 .output = output,
                 .initial_drawn = drawn,
                 .initial_low = low,
                 .initial_high = high,
                 .graph_uses_seed = graph_uses_seed,
                 .links_use_seed = links_use_seed,
                 .warnings = std::move(warnings),
                 .outputs_refused = std::move(outputs_refused),
                 .keys_read = {known.begin(), known.end()},
                 .values_fingerprint = detail::values_hash(read.values),
                 .key_places = std::move(read.places)};
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, 0, e.what());  // every case is caught above with a position
  }
}

// scene files are small: anything larger is not one (and /dev/zero must not fill the memory)
constexpr std::uintmax_t max_scene_bytes = 64u << 20;

std::string read_text(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path.string(), 0, 0, "is a folder, expected a scene file");
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw InputError(path.string(), 0, 0, "is not a regular file, expected a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, std::string("cannot read the scene file: ") + std::strerror(errno));
  if (fs::file_size(path, ec) > max_scene_bytes)
    throw InputError(path.string(), 0, 0, "is larger than 64 MiB, which no scene file is");
  // read to the bound and one byte more: a file that grows while it is read (or reports no size)
  // is refused, not read to the end of the disk
  std::string text;
  std::vector<char> chunk(std::size_t{1} << 16);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_scene_bytes)
      throw InputError(path.string(), 0, 0, "is larger than 64 MiB, which no scene file is");
  }
  if (in.bad()) throw InputError(path.string(), 0, 0, "error while reading the scene file");
  return text;
}

// the output folder's name when the scene gives none: the file's stem, with anything but letters,
// digits, '-', '_' and '.' made '-' (a file the user named "my scene.toml" is not refused for it)
std::string default_name(const std::string& source_name) {
  std::string stem = fs::path(source_name).stem().string();
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '-';
  if (stem.empty() || stem == "." || stem == "..") return "scene";
  if (stem.size() > max_name_length) stem.resize(max_name_length);  // only ASCII is left: no character cut
  return stem;
}

}  // namespace

Model load_string(std::string_view text, const std::string& source_name,
                  const std::vector<std::string>& overrides, Purpose purpose, int ranks) {
  if (const auto problem = detail::check_text_limits(text))
    throw InputError(source_name, problem->line, problem->column, problem->message);
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, static_cast<std::int64_t>(e.source().begin.line),
                     static_cast<std::int64_t>(e.source().begin.column),
                     "not valid TOML: " + std::string(e.description()));
  }
  Model model = build(root, source_name, default_name(source_name), overrides, purpose, ranks);
  stop::throw_if_requested();  // a signal while loading ends the command before it writes anything
  return model;
}

std::string read_scene_text(const fs::path& path) { return read_text(path); }

Model load_file(const fs::path& path, const std::vector<std::string>& overrides, Purpose purpose, int ranks) {
  return load_string(read_text(path), path.string(), overrides, purpose, ranks);
}

Model load_default(const std::vector<std::string>& overrides, Purpose purpose, int ranks) {
  Model model = build(toml::table{}, "<default>", "ring6-d50-adaptive", overrides, purpose, ranks);
  stop::throw_if_requested();
  return model;
}

MemoryEstimate memory_estimate(const Model& model, int ranks) {
  const core::Consensus& c = model.consensus;
  const bool per_link = c.def().network.active();
  const detail::MemoryNeed need{.agents = static_cast<double>(c.agents()), .dimensions = c.state_rows(),
                                .history_depth = c.history_depth(),
                                .links = static_cast<double>(c.graph().edge_count()),
                                .link_window = per_link ? c.history_depth() + 1.0 : 0.0,
                                .windowed = per_link && core::exchange_kind(c.def().network, c.delay()) ==
                                                            core::ExchangeKind::windowed,
                                .reader_bytes = 0.0,
                                .whole_rows_per_rank = c.graph().topology() == core::Topology::disk};
  const detail::RankMemory rank = detail::rank_memory(need, ranks);
  return {.ranks = ranks,
          .load_gib = detail::gib(rank.load),
          .run_gib = detail::gib(rank.run),
          .rank_gib = detail::gib(rank.bytes()),
          .ranks_needed = detail::ranks_needed(need, model.memory_limit_gib * 1073741824.0)};
}

std::optional<Model> reseed(const Model& m, std::uint32_t seed) {
  // the links' draws (per-link delays drawn at load, loss, jitter, fading) follow the seed when
  // network.link_seed is not given: the scene is loaded again, as for a graph drawn from the seed
  if (m.graph_uses_seed || m.links_use_seed) return std::nullopt;
  // robots start where the drawn states put them: with robots.start = "free" the load redraws
  // them, and new starts that do not fit the arena and the obstacles are the load's to refuse
  // (at the key, with its position)
  const bool robots_drawn = m.physics.enabled && m.initial_drawn;
  if (robots_drawn && m.robots.start == physics::StartRule::free) return std::nullopt;
  core::ConsensusDef def = m.consensus.def();
  if (m.initial_drawn) core::NumpyRandom(seed).uniform(m.initial_low, m.initial_high, def.initial);
  if (robots_drawn) {
    const auto n = static_cast<std::size_t>(m.consensus.agents()), dims = static_cast<std::size_t>(m.consensus.dimensions());
    std::vector<double> x0(def.initial.size());  // agent-major -> coordinate-major
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < dims; ++c) x0[c * n + i] = def.initial[i * dims + c];
    if (!physics::check_layout(m.physics, m.robots, m.consensus.agents(), x0).error.empty()) return std::nullopt;
  }
  Model out = m;  // everything but the seed and what it draws is the same scene
  out.seed = seed;
  out.physics.sensing.seed = seed;  // the sensing and wheel noise are draws of the scene's seed
  out.consensus = core::Consensus(std::move(def));
  return out;
}

std::vector<fs::path> collect_scene_files(std::span<const std::string> paths) {
  std::vector<fs::path> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    const fs::path path(p);
    if (fs::is_directory(path, ec)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
           it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".toml") found.push_back(it->path());
      if (ec) throw InputError(p, 0, 0, "cannot list the folder: " + ec.message());
      if (found.empty()) throw InputError(p, 0, 0, "no *.toml scene files in this folder");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(path, ec)) {
      out.push_back(path);
    } else {
      throw InputError(p, 0, 0, "no such file or folder");
    }
  }
  return out;
}

}  // namespace vipro::scene
