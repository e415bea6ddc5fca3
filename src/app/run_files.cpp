// A run's folder back into a Series: the CSV files by their headers' names, metrics.json by keys.
#include "run_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "csv_file.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/io/schema.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/scene/error.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/frames.hpp"
#include "vipro/sim/series_recorder.hpp"

namespace vipro::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr std::int64_t max_points = sim::SeriesRecorder::max_points;
constexpr std::int32_t max_agents = sim::SeriesRecorder::max_agents;


// a file of the run's folder is read only when it is a regular file: a FIFO named states.csv
// would hang the read, a device would never end
bool present(const fs::path& file) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (!fs::exists(status)) return false;
  if (!fs::is_regular_file(status)) throw InputError(file.string(), 0, 0, "is not a regular file: not a file vipro wrote");
  return true;
}

json read_metrics(const fs::path& file) {
  if (!present(file)) throw InputError(file.string(), 0, 0, "no metrics.json: not a folder vipro run wrote");
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, 0, "cannot be read");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file.string(), 0, 0, std::string("not valid JSON: ") + e.what());
  }
}

std::optional<std::int64_t> step_or_none(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<std::int64_t>();
}

void read_verdicts(const json& m, figure::Series& s) {
  s.title = m.value("scene", std::string("run"));
  s.total_steps = m.value("steps", std::int64_t{0});
  s.total_agents = m.value("agents", 0);
  s.agents = std::min(s.total_agents, max_agents);
  s.threshold = m.value("threshold", 0.0);
  // a number (1-D) or one per coordinate; null when the run did not agree: the initial mean's
  json cv = m.contains("consensus_value") && !m["consensus_value"].is_null() ? m["consensus_value"] : m.value("initial_mean", json());
  if (cv.is_number()) cv = json::array({cv});
  if (cv.is_array() && !cv.empty() && cv[0].is_number()) s.consensus_value = cv[0].get<double>();
  if (cv.is_array() && cv.size() > 1 && cv[1].is_number()) s.consensus_value_y = cv[1].get<double>();
  s.first_hit = step_or_none(m, "convergence_step");
  s.settled = step_or_none(m, "settling_step");
  if (m.contains("physics") && m["physics"].is_object()) {
    const json& p = m["physics"];
    s.physical_threshold = p.value("threshold", 0.0);
    s.physical_first_hit = step_or_none(p, "convergence_step");
    s.physical_settled = step_or_none(p, "settling_step");
    if (s.total_steps > 0) s.period = p.value("robot_time", 0.0) / static_cast<double>(s.total_steps);
  }
}

// states.csv: step, gain, disagreement, then x0, x1, ... or x0, y0, x1, y1, ... (and velocities)
void read_states(const fs::path& file, figure::Series& s) {
  if (!present(file)) throw InputError(file.string(), 0, 0, "no states.csv (output.states = false?): nothing to redraw");
  CsvFile csv(file, io::run_output("states.csv"));
  const std::size_t step = csv.column("step"), gain = csv.column("gain"), delta = csv.column("disagreement");
  std::vector<std::size_t> xs, ys;
  for (std::int32_t i = 0; i < s.agents; ++i) {
    xs.push_back(csv.column("x{i}", i));
    if (auto y = csv.find("y{i}", i)) ys.push_back(*y);
  }
  const std::int64_t stride = std::max<std::int64_t>(1, (s.total_steps + max_points - 1) / max_points);
  std::vector<std::vector<float>> by_agent(xs.size()), by_agent_y(ys.size());
  while (csv.next()) {
    const auto k = static_cast<std::int64_t>(csv.number(step));
    if (k % stride != 0 && k != s.total_steps) continue;
    s.steps.push_back(k);
    s.gain.push_back(csv.number(gain));
    s.disagreement.push_back(csv.number(delta));
    for (std::size_t i = 0; i < xs.size(); ++i) by_agent[i].push_back(static_cast<float>(csv.number(xs[i])));
    for (std::size_t i = 0; i < ys.size(); ++i) by_agent_y[i].push_back(static_cast<float>(csv.number(ys[i])));
  }
  for (const auto& a : by_agent) s.states.insert(s.states.end(), a.begin(), a.end());
  for (const auto& a : by_agent_y) s.states_y.insert(s.states_y.end(), a.begin(), a.end());
}

// network.csv: step, links, components, lambda2 (empty where it was not computed)
void read_network(const fs::path& file, figure::Series& s) {
  if (!present(file)) return;
  CsvFile csv(file, io::run_output("network.csv"));
  const auto step = csv.find("step"), components = csv.find("components"), lambda2 = csv.find("lambda2");
  if (!step || !components || !lambda2) return;  // a network.csv of per-link figures only
  s.has_connectivity = true;
  while (csv.next()) {
    const auto k = static_cast<std::int64_t>(csv.number(*step));
    const double l2 = csv.number(*lambda2);
    if (!std::isnan(l2)) s.lambda2_steps.push_back(k), s.lambda2.push_back(l2);
    if (csv.number(*components) > 1 && s.split_steps.size() < static_cast<std::size_t>(max_points)) s.split_steps.push_back(k);
  }
}

// robots.csv: a row per robot per written step; kept at the states' steps. With the scene's map
// (fixed slots), also the robots' disagreement in state units, as the run measured it.
void read_robots(const fs::path& file, const scene::Model* model, figure::Series& s, std::string& note) {
  if (!present(file)) return;
  CsvFile csv(file, io::run_output("robots.csv"));
  const std::size_t step = csv.column("step"), robot = csv.column("robot"), x = csv.column("x"), y = csv.column("y"),
                    theta = csv.column("theta"), tx = csv.column("target_x"), ty = csv.column("target_y");
  std::map<std::int64_t, std::size_t> point_of;
  for (std::size_t p = 0; p < s.steps.size(); ++p) point_of[s.steps[p]] = p;
  const std::size_t n = s.steps.size();
  const std::int32_t all = s.total_agents;
  s.robots = s.agents;
  s.robot_x.assign(static_cast<std::size_t>(s.robots) * n, NAN);
  s.robot_y.assign(s.robot_x.size(), NAN);
  s.tracking.assign(s.robot_x.size(), NAN);
  s.slot_x.assign(static_cast<std::size_t>(s.robots), NAN);
  s.slot_y.assign(s.slot_x.size(), NAN);
  const bool mapped = model && model->robots.assignment == physics::Assignment::fixed;
  std::optional<physics::TargetMap> map;
  if (mapped) map.emplace(model->robots, all);
  const std::int32_t dims = model ? model->consensus.dimensions() : 1;
  std::vector<double> positions(static_cast<std::size_t>(all) * static_cast<std::size_t>(dims));
  std::int64_t current = -1;
  std::int32_t seen = 0;
  auto close_step = [&] {
    if (mapped && current >= 0 && seen == all && point_of.count(current))
      s.physical_disagreement.push_back(core::disagreement(positions, all, dims));
  };
  while (csv.next()) {
    const auto k = static_cast<std::int64_t>(csv.number(step));
    const auto i = static_cast<std::int32_t>(csv.number(robot));
    if (k != current) close_step(), current = k, seen = 0;
    ++seen;
    const auto at = point_of.find(k);
    if (at == point_of.end() || i < 0 || i >= all) continue;
    const double px = csv.number(x), py = csv.number(y), gx = csv.number(tx), gy = csv.number(ty);
    if (map) {
      double sx = 0.0, sy = 0.0;
      map->to_state(i, {px, py, csv.number(theta)}, sx, sy);
      positions[static_cast<std::size_t>(i)] = sx;
      if (dims == 2) positions[static_cast<std::size_t>(all + i)] = sy;
    }
    if (i >= s.robots) continue;
    const std::size_t u = static_cast<std::size_t>(i) * n + at->second;
    s.robot_x[u] = static_cast<float>(px), s.robot_y[u] = static_cast<float>(py);
    s.tracking[u] = static_cast<float>(std::hypot(px - gx, py - gy));
    s.slot_x[static_cast<std::size_t>(i)] = gx, s.slot_y[static_cast<std::size_t>(i)] = gy;
  }
  close_step();
  if (s.physical_disagreement.size() != n) {
    s.physical_disagreement.clear();
    if (!model) note += "note: the robots' δ is left out: their map back to states is the scene's, which did not load\n";
    else if (!mapped) note += "note: the robots' δ is left out: with assignment = \"optimal\" the run chose the slots\n";
  }
}

// vipro.load's graph= is named in metrics.json by its summary ("graph=networkx Graph: ..."), its
// links left to graph.csv: the scene is loaded on graph.csv's links, which carry the run's delays
// (so no network.delay beside them). Without graph.csv the scene does not load (the note says so).
void graph_from_its_file(std::vector<std::string>& sets, const fs::path& graph_csv) {
  const auto named = std::find_if(sets.begin(), sets.end(), [](const std::string& s) { return s.starts_with("graph="); });
  if (named == sets.end() || !fs::is_regular_file(graph_csv)) return;
  *named = "network.edges_file=" + nlohmann::json(fs::absolute(graph_csv).string()).dump();  // a TOML basic string
  std::erase_if(sets, [](const std::string& s) { return s.starts_with("network.delay=") || s.starts_with("network.directed="); });
  sets.push_back("network.directed=true");  // every link is a row of graph.csv
}

}  // namespace

RunFiles read_run_files(const fs::path& dir, const std::string& scene_file) {
  RunFiles out;
  const json metrics = read_metrics(dir / "metrics.json");
  figure::Series& s = out.series;
  try {
    read_verdicts(metrics, s);
  } catch (const json::exception&) {  // a key of another type: not what a run wrote (what it holds is not quoted)
    throw InputError((dir / "metrics.json").string(), 0, 0, "is not a metrics.json vipro wrote (a key holds a value of the wrong type)");
  }
  if (s.total_agents < 2 || s.total_steps < 0)  // what a run writes: at least two agents, no negative step count
    throw InputError((dir / "metrics.json").string(), 0, 0, "is not a metrics.json vipro wrote (agents or steps out of range)");
  // the scene: for the obstacles, the arena, the map back to states, and its [render]
  std::optional<scene::Model> model;
  const json::const_iterator named = metrics.find("source");
  const std::string source = !scene_file.empty()                      ? scene_file
                             : named != metrics.end() && named->is_string() ? named->get<std::string>()
                                                                            : std::string();
  // the run's --set (metrics.json's overrides), so that the scene is the one that ran: its arena,
  // obstacles and [render] as the run had them; a scene the user names is taken as it is
  std::vector<std::string> sets;
  if (const json::const_iterator given = metrics.find("overrides"); scene_file.empty() && given != metrics.end() &&
                                                                       given->is_array())
    for (const json& set : *given)
      if (set.is_string()) sets.push_back(set.get<std::string>());
  graph_from_its_file(sets, dir / "graph.csv");
  if (!source.empty() && source != "<default>") {
    std::error_code ec;
    try {
      // a file metrics.json names is read only if it is a regular file, and what it holds is never
      // quoted: the user did not name it, and it may be anything
      if (scene_file.empty() && !fs::is_regular_file(fs::status(source, ec)))
        throw InputError(source, 0, 0, "not a regular file");
      model = scene::load_file(source, sets);
    } catch (const InputError&) {
      if (!scene_file.empty()) throw;  // the user named it: its error is theirs to see
      out.note += "note: the scene " + source + " (named in metrics.json) did not load: the figures leave out its "
                  "obstacles (pass --scene FILE)\n";
    }
  } else if (source == "<default>") {
    try {
      model = scene::load_default(sets);
    } catch (const InputError&) {  // overrides a vipro of another version wrote: the default as it is
      model = scene::load_default({});
      out.note += "note: the run's overrides (named in metrics.json) did not load: the figures use the default scene\n";
    }
  }
  read_states(dir / "states.csv", s);
  read_network(dir / "network.csv", s);
  read_robots(dir / "robots.csv", model ? &*model : nullptr, s, out.note);
  if (model) {
    out.render = model->render;
    s.obstacles = sim::obstacle_glyphs(*model);
    if (model->physics.enabled && s.robots > 0) {
      const physics::Arena a = sim::arena_of(*model);
      s.min_x = a.min_x, s.min_y = a.min_y, s.max_x = a.max_x, s.max_y = a.max_y;
    }
  }
  if (!out.note.empty() && out.note.back() == '\n') out.note.pop_back();
  return out;
}

}  // namespace vipro::app
