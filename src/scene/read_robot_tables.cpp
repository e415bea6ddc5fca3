// [[robot]] tables: where a robot starts, which way it faces, and the goals it drives to.

#include <cmath>
#include <numbers>

#include "sections.hpp"
#include "values.hpp"

namespace vipro::scene::detail {

namespace {

constexpr double big = 1e6;  // m: no coordinate beyond a thousand kilometres, as for the obstacles

physics::Vec2 read_position(Section& s, const toml::node& n, const std::string& what) {
  const auto v = read_numbers(s, expect_array(s, n, what), what);
  if (v.size() != 2) s.fail(n, what + ": expected [x, y] in metres");
  for (double c : v)
    if (!(std::fabs(c) <= big)) s.fail(n, what + ": coordinates must lie within ±1e6 m");
  return {v[0], v[1]};
}

// which robot a table is about: its `id`, or its place in the list
std::int32_t read_id(Section& s, const toml::table& t, std::size_t index, std::int32_t agents, const std::string& what) {
  const toml::node* n = t.get("id");
  if (!n) {
    if (index >= static_cast<std::size_t>(agents))
      s.fail(t, what + ": " + std::to_string(index + 1) + " [[robot]] tables without an id, for " +
                    std::to_string(agents) + " robots (network.agents)");
    return static_cast<std::int32_t>(index);
  }
  const auto id = n->value<std::int64_t>();
  if (!n->is_integer() || !id || *id < 0 || *id >= agents)
    s.fail(*n, what + ".id: expected a robot number 0 .. " + std::to_string(agents - 1) + " (network.agents = " +
                   std::to_string(agents) + "), found " + describe(*n));
  return static_cast<std::int32_t>(*id);
}

physics::RobotPlan read_plan(Section& s, const toml::table& t, const std::string& what) {
  physics::RobotPlan p;
  if (const toml::node* n = t.get("start")) p.start = read_position(s, *n, what + ".start");
  if (const toml::node* n = t.get("heading")) {
    const auto deg = n->value<double>();
    if (!n->is_number() || !deg || !(std::fabs(*deg) <= 360.0)) s.fail(*n, what + ".heading: expected degrees in [-360, 360]");
    p.heading = *deg * std::numbers::pi / 180.0;
  }
  const toml::node* goal = t.get("goal");
  const toml::node* goals = t.get("goals");
  if (goal && goals) s.fail(*goals, what + ": give either goal or goals (the goals visited in order), not both");
  if (goal) p.goals.push_back(read_position(s, *goal, what + ".goal"));
  if (goals) {
    const toml::array& arr = expect_array(s, *goals, what + ".goals");
    if (arr.empty()) s.fail(*goals, what + ".goals: expected at least one [x, y]");
    for (const toml::node& g : arr) p.goals.push_back(read_position(s, g, what + ".goals entry"));
  }
  return p;
}

}  // namespace

std::vector<physics::RobotPlan> read_robot_tables(Section& top, std::int32_t agents, const physics::PhysicsDef& physics,
                                                  const physics::RobotsDef& robots, std::vector<const toml::table*>& where) {
  const toml::node* n = top.find("robot");
  if (!n) return {};
  const toml::array* arr = n->as_array();
  if (!arr) top.fail(*n, "robot: expected [[robot]] tables, found " + describe(*n));
  std::vector<physics::RobotPlan> plans(static_cast<std::size_t>(agents));
  where.assign(static_cast<std::size_t>(agents), nullptr);
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const std::string what = "robot[" + std::to_string(k) + "]";
    const toml::table* t = (*arr)[k].as_table();
    if (!t) top.fail((*arr)[k], what + ": expected a table ([[robot]])");
    check_keys(*t, "robot", {"id", "start", "heading", "goal", "goals"});
    if (!physics.enabled) top.fail(*t, what + ": [[robot]] tables need the robots (physics.enabled = true)");
    const std::int32_t id = read_id(top, *t, k, agents, what);
    const auto u = static_cast<std::size_t>(id);
    if (where[u]) {
      const toml::node* at = t->get("id") ? t->get("id") : static_cast<const toml::node*>(t);
      top.fail(*at, what + ": robot " + std::to_string(id) + " already has a [[robot]] table");
    }
    plans[u] = read_plan(top, *t, what);
    where[u] = t;
    if (!plans[u].goals.empty() && robots.assignment == physics::Assignment::optimal)
      top.fail(*t, what + ": a robot with a goal holds no formation slot, and robots.assignment = \"optimal\" "
                          "assigns one to every robot; use assignment = \"fixed\"");
  }
  return plans;
}

}  // namespace vipro::scene::detail
