// metrics.json, one table: each row is a field's documentation and the value it takes in a run.
// The writer walks the rows in order (ordered keys: the file's order is the table's), so a new
// field is one row here (or in metrics_network_rows.cpp, the network object's); docs/outputs-reference.md
// is generated from the same rows. The run's settings come first in each object: with the scene
// file and `overrides`, they say what made the numbers.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics_json.hpp"
#include "metrics_rows.hpp"
#include "vipro/io/writers.hpp"

namespace vipro::io {

namespace {

using namespace detail::metrics_rows;

json step_or_null(const std::optional<std::int64_t>& s) { return s ? json(*s) : json(nullptr); }
json per_coordinate(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  if (v.size() == 1) return v[0];
  return v;
}

const metrics::PhysicalSummary& phys(const Run& r) { return *r.s.physics; }
const core::ProtocolDef& proto(const Run& r) { return r.m.consensus.def().protocol; }

constexpr std::string_view with_robots = "with robots", sd = "state units", st = "step", m = "m";
// when a field is there
constexpr std::string_view trig = "protocol.trigger = \"event\"", nav = "robots.controller = \"navigate\"",
                           second = "protocol.law = \"second-order\"", split = "over MPI ranks (mpirun -np R, R > 1)", lead = "with a leader",
                           map = "with [physics.map]", per_delay = "delay is null";

// clang-format off
const std::vector<Row>& opening_rows() {
  static const std::vector<Row> table = {
    {{"scene", T::text, "", "the scene's name", ""}, [](const Run& r) -> json { return r.s.scene; }},
    {{"source", T::text, "", "the scene file, or `<default>`", ""}, [](const Run& r) -> json { return r.m.source; }},
    {{"overrides", T::array, "", "the --set KEY=VALUE overrides applied over the source, as given, in order (vipro.load's "
      "keywords as the same strings; its graph= as `graph=KIND: N agents, E links, sha256 HEX`, vipro.graph_summary's, "
      "in place of its links, which graph.csv holds); with the source they make the run's scene again", ""},
     [](const Run& r) -> json { return r.m.overrides; }},
    {{"agents", T::integer, "", "N", ""}, [](const Run& r) -> json { return r.s.agents; }},
    {{"dimensions", T::integer, "", "D, the coordinates of a state (1 or 2)", ""},
     [](const Run& r) -> json { return r.s.dimensions; }},
    {{"topology", T::text, "", "the graph, as the scene names it", ""},
     [](const Run& r) -> json { return r.m.topology_label; }},
    {{"model", T::text, "", "the update rule the law is closest to: `neighbor` or `full`", ""},
     [](const Run& r) -> json { return r.m.consensus.def().rule == core::UpdateRule::neighbor ? "neighbor" : "full"; }},
    {{"delay", T::integer, "steps", "d, the delay of every message; null when they differ (per-link delays, jitter)", ""},
     [](const Run& r) -> json { return r.s.uniform_delay() ? json(r.s.delay_min) : json(nullptr); }},
    {{"delay_min", T::integer, "steps", "the fewest steps a message may take: the shortest link's base delay", per_delay},
     [](const Run& r) -> json { return r.s.uniform_delay() ? absent() : json(r.s.delay_min); }},
    {{"delay_max", T::integer, "steps", "the most: the longest link's base delay plus jitter_max", per_delay},
     [](const Run& r) -> json { return r.s.uniform_delay() ? absent() : json(r.s.delay_max); }},
    {{"gain", T::object, "", "the gain law", ""}, [](const Run&) -> json { return json::object(); }},
    {{"gain.mode", T::text, "", "`constant`, `adaptive`, `local` or `age`", ""},
     [](const Run& r) -> json { return std::string(core::to_string(r.m.consensus.def().gain.mode)); }},
    {{"gain.value", T::number, "", "the constant gain a", "gain.mode = constant"}, [](const Run& r) -> json {
       const core::GainDef& g = r.m.consensus.def().gain;
       return g.mode == core::GainMode::constant ? json(g.value) : absent(); }},
    {{"gain.min", T::number, "", "a_min", "gain.mode ≠ constant"}, [](const Run& r) -> json {
       const core::GainDef& g = r.m.consensus.def().gain;
       return g.mode == core::GainMode::constant ? absent() : json(g.min); }},
    {{"gain.max", T::number, "", "a_max", "gain.mode ≠ constant"}, [](const Run& r) -> json {
       const core::GainDef& g = r.m.consensus.def().gain;
       return g.mode == core::GainMode::constant ? absent() : json(g.max); }},
    {{"gain.age_scale", T::number, "steps", "the age that halves the gain's range", "gain.mode = age"},
     [](const Run& r) -> json {
       const core::GainDef& g = r.m.consensus.def().gain;
       return g.mode == core::GainMode::age ? json(g.age_scale) : absent(); }},
    {{"protocol", T::object, "", "the update law's settings ([protocol], docs/protocols.md)", ""},
     [](const Run&) -> json { return json::object(); }},
    {{"protocol.law", T::text, "", "`first-order` or `second-order`", ""},
     [](const Run& r) -> json { return proto(r).law == core::Law::second_order ? "second-order" : "first-order"; }},
    {{"protocol.dt", T::number, "", "T, the integration step", second},
     [](const Run& r) -> json { return proto(r).law == core::Law::second_order ? json(proto(r).dt) : absent(); }},
    {{"protocol.damping", T::number, "", "γ, the weight of the velocity differences", second},
     [](const Run& r) -> json { return proto(r).law == core::Law::second_order ? json(proto(r).damping) : absent(); }},
    {{"protocol.max_step", T::number, sd, "the saturation: each agent's change per step clamped to ± this; null: none",
      ""},
     [](const Run& r) -> json { return proto(r).saturated() ? json(proto(r).max_step) : json(nullptr); }},
    {{"protocol.trigger", T::text, "", "`periodic` or `event`", ""},
     [](const Run& r) -> json { return proto(r).event_triggered() ? "event" : "periodic"; }},
    {{"protocol.threshold", T::number, sd, "c0 of the event threshold c0 + c1 exp(−α k)", trig},
     [](const Run& r) -> json { return proto(r).event_triggered() ? json(proto(r).threshold) : absent(); }},
    {{"protocol.threshold_decay_start", T::number, sd, "c1", trig},
     [](const Run& r) -> json { return proto(r).event_triggered() ? json(proto(r).threshold_decay_start) : absent(); }},
    {{"protocol.threshold_decay_rate", T::number, "per step", "α", trig},
     [](const Run& r) -> json { return proto(r).event_triggered() ? json(proto(r).threshold_decay_rate) : absent(); }},
    {{"protocol.own_term", T::text, "", "the neighbor law's own term: `state` or `broadcast`", trig},
     [](const Run& r) -> json {
       if (!proto(r).event_triggered()) return absent();
       return proto(r).own_term == core::OwnTerm::broadcast ? "broadcast" : "state"; }},
    {{"seed", T::integer, "", "the scene's seed", ""}, [](const Run& r) -> json { return r.m.seed; }},
    {{"steps", T::integer, "steps", "K, the steps asked for", ""}, [](const Run& r) -> json { return r.s.steps; }},
    {{"steps_run", T::integer, "steps", "the steps run (fewer when the state diverged or the run was stopped)", ""},
     [](const Run& r) -> json { return r.s.steps_run; }},
    {{"tolerance", T::number, "", "τ as a fraction of the reference", ""},
     [](const Run& r) -> json { return r.s.tolerance; }},
    {{"reference", T::text, "", "what the tolerance is a fraction of: `mean`, `spread` or `absolute`", ""},
     [](const Run& r) -> json { return std::string(metrics::to_string(r.s.reference)); }},
    {{"threshold", T::number, sd, "τ, the band δ must be within", ""},
     [](const Run& r) -> json { return r.s.threshold; }},
    {{"initial_disagreement", T::number, sd, "δ(0)", ""},
     [](const Run& r) -> json { return r.s.initial_disagreement; }},
    {{"initial_mean", T::coordinates, sd, "the mean of x(0), per coordinate", ""},
     [](const Run& r) -> json { return per_coordinate(r.s.initial_mean); }},
    {{"consensus_value", T::coordinates, sd, "the mean of the final state, per coordinate; null when it diverged", ""},
     [](const Run& r) -> json { return per_coordinate(r.s.consensus_value); }},
    {{"drift", T::coordinates, sd, "|mean x(K) − mean x(0)|, per coordinate; null when it diverged", ""},
     [](const Run& r) -> json { return r.s.diverged ? json(nullptr) : per_coordinate(r.s.coordinate_drift); }},
    {{"final_disagreement", T::number, sd, "δ(K); null when it diverged", ""},
     [](const Run& r) -> json { return r.s.diverged ? json(nullptr) : json(r.s.final_disagreement); }},
    {{"converged", T::boolean, "", "the study's first-hit: δ(k) ≤ τ at some k ≥ 1", ""},
     [](const Run& r) -> json { return r.s.converged(); }},
    {{"convergence_step", T::step, st, "the first-hit step", ""},
     [](const Run& r) -> json { return step_or_null(r.s.convergence_step); }},
    {{"settled", T::boolean, "", "δ stayed within τ from some step to the end", ""},
     [](const Run& r) -> json { return r.s.settled(); }},
    {{"settling_step", T::step, st, "the first step from which δ stays within τ", ""},
     [](const Run& r) -> json { return step_or_null(r.s.settling_step); }},
    {{"diverged", T::boolean, "", "the state stopped being finite", ""},
     [](const Run& r) -> json { return r.s.diverged; }},
    {{"divergence_step", T::step, st, "the first step whose state was not finite", ""},
     [](const Run& r) -> json { return step_or_null(r.s.divergence_step); }},
    {{"ended", T::text, "", "why the run ended early: `diverged` or `stopped`", "a run that did not run every step"},
     [](const Run& r) -> json {
       return r.s.end == metrics::RunEnd::completed ? absent() : json(std::string(metrics::to_string(r.s.end)));
     }},
    {{"verdict", T::text, "", "what became of the run (docs/model.md, \"Verdicts\")", ""},
     [](const Run& r) -> json { return std::string(metrics::to_string(r.s.verdict)); }},
    {{"growth_rate", T::number, "factor per step", "(E₂ / E₁)^(1/W) of δ's envelope at the end; null when not measured",
      ""},
     [](const Run& r) -> json {
       return r.s.growth_rate && std::isfinite(*r.s.growth_rate) ? json(*r.s.growth_rate) : json(nullptr);
     }},
    {{"growth_window", T::integer, "steps", "W, the window of that measurement (0: not measured)", ""},
     [](const Run& r) -> json { return r.s.growth_window; }},
    {{"physics", T::object, "", "what the robots did; null without robots", ""},
     [](const Run& r) -> json { return r.s.physics ? json::object() : json(nullptr); }},
    {{"physics.coupling", T::text, "", "how the robots without [[robot]] goals follow the consensus: `reference` "
      "or `feedback`; `none` when every robot has goals (none follows it)", with_robots},
     [](const Run& r) -> json {
       return physics::coupling_name(r.m.physics.coupling, r.m.robots, r.m.consensus.agents());
     }},
    {{"physics.robot_time", T::number, "s", "robot time simulated", with_robots},
     [](const Run& r) -> json { return phys(r).robot_time; }},
    {{"physics.threshold", T::number, sd, "the robots' band: τ + 2 position_tolerance / scale", with_robots},
     [](const Run& r) -> json { return phys(r).threshold; }},
    {{"physics.converged", T::boolean, "", "the robots' spread was once within their band", with_robots},
     [](const Run& r) -> json { return phys(r).convergence_step.has_value(); }},
    {{"physics.convergence_step", T::step, st, "the robots' first-hit step", with_robots},
     [](const Run& r) -> json { return step_or_null(phys(r).convergence_step); }},
    {{"physics.settled", T::boolean, "", "the robots' spread stayed within their band to the end", with_robots},
     [](const Run& r) -> json { return phys(r).settling_step.has_value(); }},
    {{"physics.settling_step", T::step, st, "the robots' settling step", with_robots},
     [](const Run& r) -> json { return step_or_null(phys(r).settling_step); }},
    {{"physics.final_disagreement", T::number, sd, "the spread of the robots' positions at the end", with_robots},
     [](const Run& r) -> json { return phys(r).final_disagreement; }},
    {{"physics.tracking_rms", T::number, m, "|robot − target|, root mean square over robots and steps k ≥ 1",
      with_robots},
     [](const Run& r) -> json { return phys(r).tracking_rms; }},
    {{"physics.tracking_max", T::number, m, "the largest |robot − target|", with_robots},
     [](const Run& r) -> json { return phys(r).tracking_max; }},
    {{"physics.robot_collisions", T::integer, "", "collisions begun between robots", with_robots},
     [](const Run& r) -> json { return phys(r).robot_contacts; }},
    {{"physics.wall_collisions", T::integer, "", "collisions begun with the arena's walls", with_robots},
     [](const Run& r) -> json { return phys(r).wall_contacts; }},
    {{"physics.max_wheel_force", T::number, "N", "the largest wheel force", with_robots},
     [](const Run& r) -> json { return phys(r).max_wheel_force; }},
    {{"physics.path_length", T::array, m, "the distance each robot drove, per robot", with_robots},
     [](const Run& r) -> json { return phys(r).path_length; }},
    {{"physics.arrival_time", T::array, "s", "per robot: from when it stayed at its target (its last [[robot]] goal) to "
      "the end; null for a robot not at its target at the end", with_robots},
     [](const Run& r) -> json {
       json a = json::array();
       for (const auto& t : phys(r).arrival_time) a.push_back(value_or_null(t));
       return a;
     }},
    {{"physics.all_arrived", T::boolean, "", "every robot at its target at the end", with_robots},
     [](const Run& r) -> json { return phys(r).all_arrived(); }},
    {{"physics.settling_time", T::number, "s", "the last robot's arrival time; null when one never arrived", with_robots},
     [](const Run& r) -> json { return value_or_null(phys(r).settling_time()); }},
    {{"physics.min_robot_distance", T::number, m, "the smallest distance between two robots' centres over the rows; "
      "null for one robot", with_robots},
     [](const Run& r) -> json { return finite_or_null(phys(r).min_robot_distance); }},
    {{"physics.min_robot_clearance", T::number, m, "that minus the chassis' bounding diameter (the box's diagonal, the "
      "disc's diameter): below 0, two robots' bounding discs overlapped", with_robots},
     [](const Run& r) -> json { return finite_or_null(phys(r).min_robot_clearance); }},
    {{"physics.min_wall_clearance", T::number, m, "the smallest distance from a robot's centre to a wall or obstacle "
      "over the rows, minus the chassis' reach (half its bounding diameter)", with_robots},
     [](const Run& r) -> json { return finite_or_null(phys(r).min_wall_clearance); }},
    {{"physics.verdict", T::text, "", "where the robots ended: `settled`, `not at target` or `stuck at the end`",
      with_robots},
     [](const Run& r) -> json { return std::string(metrics::to_string(phys(r).verdict)); }},
    {{"physics.at_target", T::number, m, "a robot this close to its target is at it", with_robots},
     [](const Run& r) -> json { return phys(r).at_target; }},
    {{"physics.stuck_time", T::number, "s", "time without approaching its target that makes a robot stuck",
      with_robots},
     [](const Run& r) -> json { return phys(r).stuck_time; }},
    {{"physics.not_at_target", T::array, "", "the robots not at their targets at the end", with_robots},
     [](const Run& r) -> json { return phys(r).not_at_target; }},
    {{"physics.stuck", T::array, "", "the robots stuck at the end", with_robots},
     [](const Run& r) -> json { return phys(r).stuck; }},
    {{"physics.stuck_episodes", T::integer, "", "times a robot became stuck over the run (it may recover)",
      with_robots},
     [](const Run& r) -> json { return phys(r).stuck_episodes; }},
    {{"physics.final_distance", T::array, m, "each robot's distance to its target at the end", with_robots},
     [](const Run& r) -> json { return phys(r).final_distance; }},
    {{"physics.navigation", T::object, "", "what the navigator did", nav},
     [](const Run& r) -> json { return phys(r).navigation ? json::object() : absent(); }},
    {{"physics.navigation.plans", T::integer, "", "paths planned", nav},
     [](const Run& r) -> json { return phys(r).navigation->plans; }},
    {{"physics.navigation.failed_plans", T::integer, "", "of them, with no free way (the robot then heads straight on)",
      nav},
     [](const Run& r) -> json { return phys(r).navigation->failed_plans; }},
    {{"physics.navigation.avoiding_periods", T::integer, "", "robot-periods in which ORCA overrode the go-to law", nav},
     [](const Run& r) -> json { return phys(r).navigation->avoiding; }},
    {{"physics.obstacles", T::integer, "", "the obstacles' count", "with obstacles"},
     [](const Run& r) -> json {
       return r.m.physics.obstacles.empty() ? absent() : json(r.m.physics.obstacles.size());
     }},
    {{"physics.map", T::object, "", "the occupancy map", map},
     [](const Run& r) -> json { return r.m.physics.map ? json::object() : absent(); }},
    {{"physics.map.image", T::text, "", "the image, as the scene names it", map},
     [](const Run& r) -> json { return r.m.physics.map->image; }},
    {{"physics.map.width", T::integer, "pixels", "the image's width", map},
     [](const Run& r) -> json { return r.m.physics.map->width; }},
    {{"physics.map.height", T::integer, "pixels", "the image's height", map},
     [](const Run& r) -> json { return r.m.physics.map->height; }},
    {{"physics.map.occupied_cells", T::integer, "", "its occupied cells", map},
     [](const Run& r) -> json { return r.m.physics.map->occupied_cells; }},
    {{"physics.map.boxes", T::integer, "", "the static boxes they became", map},
     [](const Run& r) -> json { return r.m.physics.map->boxes; }},
    {{"leader", T::object, "", "how the others follow the leader's reference r(k) (docs/protocols.md)", lead},
     [](const Run& r) -> json { return r.s.leader ? json::object() : absent(); }},
    {{"leader.agent", T::integer, "", "the leader", lead},
     [](const Run& r) -> json { return r.s.leader->agent; }},
    {{"leader.first_within", T::step, st, "the first step with e(k) = max_i |x_i(k) − r(k)| ≤ τ", lead},
     [](const Run& r) -> json { return value_or_null(r.s.leader->first_within); }},
    {{"leader.final_mean_error", T::number, sd, "the mean of e(k) over the last 10 % of the steps run", lead},
     [](const Run& r) -> json { return finite_or_null(r.s.leader->final_mean_error); }},
    {{"leader.max_error", T::number, sd, "the largest e(k) after step 0", lead},
     [](const Run& r) -> json { return finite_or_null(r.s.leader->max_error); }},
    {{"trigger", T::object, "", "what sending only on events saved", trig},
     [](const Run& r) -> json { return r.s.trigger ? json::object() : absent(); }},
    {{"trigger.saved_until_settled", T::number, "", "1 − messages(0..S) / ((S + 1) E), up to the settling"
      " step S; null when not settled",
      trig},
     [](const Run& r) -> json { return value_or_null(r.s.trigger->saved_until_settled); }},
    {{"trigger.messages_until_settled", T::integer, "", "messages sent up to the settling step; null when not settled",
      trig},
     [](const Run& r) -> json { return value_or_null(r.s.trigger->messages_until_settled); }},
    {{"trigger.broadcasts", T::integer, "", "broadcasts over steps 0..K, all N at step 0", trig},
     [](const Run& r) -> json { return r.s.trigger->broadcasts; }},
    {{"trigger.messages", T::integer, "", "broadcasts times the sender's links", trig},
     [](const Run& r) -> json { return r.s.trigger->messages; }},
    {{"trigger.periodic_messages", T::integer, "", "what sending every step would have sent: (K + 1) E", trig},
     [](const Run& r) -> json { return r.s.trigger->periodic_messages; }},
    {{"trigger.saved_fraction", T::number, "", "1 − messages / periodic_messages", trig},
     [](const Run& r) -> json { return r.s.trigger->saved_fraction; }},
    {{"trigger.mean_interval", T::number, "steps", "between an agent's broadcasts, after step 0", trig},
     [](const Run& r) -> json { return r.s.trigger->mean_interval; }},
    {{"trigger.max_interval", T::integer, "steps", "the longest of them", trig},
     [](const Run& r) -> json { return r.s.trigger->max_interval; }},
    {{"velocities", T::object, "", "the velocities at the end", second},
     [](const Run& r) -> json { return r.s.velocities ? json::object() : absent(); }},
    {{"velocities.final_spread", T::number, "state units per step", "the largest per-coordinate max_i v_i(K)"
      " − min_i v_i(K)",
      second},
     [](const Run& r) -> json { return finite_or_null(r.s.velocities->final_spread); }},
    {{"velocities.final_mean", T::array, "state units per step", "the mean of v(K), per coordinate; null when"
      " not finite",
      second},
     [](const Run& r) -> json {
       const auto& v = *r.s.velocities; return std::isfinite(v.final_spread) ? json(v.final_mean) : json(nullptr);
     }},
  };
  return table;
}
// clang-format on

// the rows after the network object's
// clang-format off
const std::vector<Row>& closing_rows() {
  static const std::vector<Row> table = {
    {{"expectations", T::array, "", "the scene's [expect] checks, in order", ""},
     [](const Run& r) -> json { return objects(r.checks.size()); }},
    {{"expectations[].key", T::text, "", "the [expect] key", ""},
     [](const Run& r) -> json { return r.checks[r.item].key; }},
    {{"expectations[].expected", T::text, "", "what it expects (\"first-hit <= 900\")", ""},
     [](const Run& r) -> json { return r.checks[r.item].expected; }},
    {{"expectations[].actual", T::text, "", "what the run did (\"first-hit 800\")", ""},
     [](const Run& r) -> json { return r.checks[r.item].actual; }},
    {{"expectations[].pass", T::boolean, "", "it was checked and held (false for physical expectations in a run without robots: actual \"not checked (physics off)\")", ""},
     [](const Run& r) -> json { return r.checks[r.item].pass; }},
    {{"expectations_met", T::boolean, "", "every check was checked and held", ""}, [](const Run& r) -> json {
       bool pass = true;
       for (const metrics::Check& c : r.checks) pass = pass && c.pass;
       return pass; }},
    // last, so that the rest of the file is the single process's, byte for byte
    {{"distributed", T::object, "", "the halo traffic of a run split over MPI ranks (docs/distributed.md)", split},
     [](const Run& r) -> json { return r.s.split ? json::object() : absent(); }},
    {{"distributed.ranks", T::integer, "", "R, the MPI ranks the agents were split over", split},
     [](const Run& r) -> json { return r.s.split->ranks; }},
    {{"distributed.batch", T::integer, "steps",
      "rows of halo values per exchange: min(d, 64), 1 for d = 0 (per-link delays: d of the shortest link between two ranks; "
      "a disk: 1, its ghosts' rows each step)",
      split},
     [](const Run& r) -> json { return r.s.split->batch; }},
    {{"distributed.exchanges", T::integer, "", "halo exchanges over the run", split},
     [](const Run& r) -> json { return r.s.split->exchanges; }},
    {{"distributed.messages_per_exchange", T::integer, "", "messages of one exchange, over all ranks (one per neighbour rank; a disk: the run's mean, one each way between ranks whose strips are within range)", split},
     [](const Run& r) -> json { return r.s.split->messages; }},
    {{"distributed.bytes_per_exchange", T::integer, "bytes", "the values those messages carry (a disk: the run's mean; each ghost's id and values, 8 B each)", split},
     [](const Run& r) -> json { return r.s.split->bytes; }},
    {{"distributed.partition", T::text, "", "the order the agents were cut into rank blocks along: index, rcm, or `index (rcm not narrower)` (network.partition = \"rcm\" whose order would not shrink the halo, nor at the same halo the bandwidth); a disk: strips (of where the agents start)", split},
     [](const Run& r) -> json { return r.s.split->partition; }},
    {{"distributed.bandwidth", T::integer, "",
      "the largest distance in that order between two agents a link joins (a fixed graph; the halo of a block is within it)",
      "over MPI ranks, a fixed graph (not topology disk)"},
     [](const Run& r) -> json { return r.s.split->bandwidth ? json(*r.s.split->bandwidth) : absent(); }},
    {{"distributed.halo_agents", T::integer, "",
      "Σ over the ranks of the agents of other blocks that a block's agents hear (a disk: its ghosts, the run's mean)", split},
     [](const Run& r) -> json { return r.s.split->halo_agents ? json(*r.s.split->halo_agents) : absent(); }},
  };
  return table;
}
// clang-format on

// every row, in the file's order
const std::vector<Row>& rows() {
  static const std::vector<Row> table = [] {
    std::vector<Row> all = opening_rows();
    for (const auto* part : {&network_rows(), &closing_rows()}) all.insert(all.end(), part->begin(), part->end());
    return all;
  }();
  return table;
}

// the objects a key path's parents name in `j`, with each one's index in the array it is in
void place(json& j, std::string_view path, const Row& row, const Run& run) {
  std::vector<std::pair<json*, std::size_t>> parents = {{&j, 0}};
  for (std::size_t dot = path.find('.'); dot != std::string_view::npos; dot = path.find('.')) {
    std::string_view part = path.substr(0, dot);
    path.remove_prefix(dot + 1);
    const bool each = part.ends_with("[]");
    if (each) part.remove_suffix(2);
    std::vector<std::pair<json*, std::size_t>> next;
    for (auto [parent, item] : parents) {
      const auto at = parent->find(std::string(part));
      if (at == parent->end()) continue;
      if (each && at->is_array())
        for (std::size_t e = 0; e < at->size(); ++e) next.emplace_back(&(*at)[e], e);
      else if (!each && at->is_object())
        next.emplace_back(&*at, item);
    }
    parents = std::move(next);
  }
  for (auto [parent, item] : parents) {
    Run at = run;
    at.item = item;
    json v = row.value(at);
    if (!v.is_discarded()) (*parent)[std::string(path)] = std::move(v);
  }
}

}  // namespace

namespace detail {

OutputDoc metrics_doc() {
  OutputDoc doc{"metrics.json", "One object per run: its model, its verdicts and what its parts did", {}};
  for (const Row& r : rows()) doc.fields.push_back(r.doc);
  return doc;
}

}  // namespace detail

std::string metrics_json(const scene::Model& m, const metrics::Summary& s, const std::vector<metrics::Check>& checks) {
  const Run run{m, s, checks};
  json j = json::object();
  for (const Row& r : rows()) place(j, r.doc.name, r, run);
  return j.dump(2) + "\n";
}

}  // namespace vipro::io
