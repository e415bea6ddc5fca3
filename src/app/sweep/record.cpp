// The sweep CSV, one table: each row is a column's documentation and its field in a run. The
// header and the row are both read off it, so a new column is one row here (docs/extending.md).
#include "record.hpp"

#include <cmath>

#include "vipro/io/writers.hpp"

namespace vipro::app::sweep {

namespace {

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string step_field(const std::optional<std::int64_t>& s) { return s ? std::to_string(*s) : std::string(); }

std::string number_field(double v) {
  if (!std::isfinite(v)) return "";
  std::string s;
  io::append_number(s, v);
  return s;
}

std::string boolean_field(bool b) { return b ? "true" : "false"; }

std::string optional_field(const std::optional<double>& v) { return v ? number_field(*v) : std::string(); }

double total_path(const metrics::PhysicalSummary& p) {
  double total = 0.0;
  for (double l : p.path_length) total += l;
  return total;
}

// what a column's field is read from (s is all defaults in a refused run's, whose fields are empty)
struct Run {
  const Record& rec;
  const metrics::Summary& s;
};

using Field = std::string (*)(const Run&);

struct Column {
  io::FieldDoc doc;
  Field field;  // nullptr for the varied keys (one column each, their values as the plan gives them)
};

using T = io::FieldType;
constexpr std::string_view sd = "state units", st = "step", m = "m", phys = "--with-physics";

// the coordinate c's value; empty when the run diverged (the summary has none then)
std::string coordinate(const metrics::Summary& s, std::size_t c) {
  return c < s.consensus_value.size() ? number_field(s.consensus_value[c]) : std::string();
}

std::string physical(const Run& r, std::string (*of)(const metrics::PhysicalSummary&)) {
  return r.s.physics ? of(*r.s.physics) : std::string();
}

// clang-format off
const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
    {{"run", T::integer, "", "the run's number, 0 to runs − 1, the last --vary fastest", ""},
     [](const Run& r) { return std::to_string(r.rec.run); }},
    {{"KEY", T::varied, "", "one column per --vary key, in their order: this run's value", ""}, nullptr},
    {{"converged", T::boolean, "", "first-hit: δ(k) ≤ τ at some k ≥ 1 (metrics.json's converged)", ""},
     [](const Run& r) { return boolean_field(r.s.converged()); }},
    {{"convergence_step", T::step, st, "the first-hit step", ""},
     [](const Run& r) { return step_field(r.s.convergence_step); }},
    {{"settled", T::boolean, "", "δ stayed within τ from some step to the end", ""},
     [](const Run& r) { return boolean_field(r.s.settled()); }},
    {{"settling_step", T::step, st, "the first step from which δ stays within τ", ""},
     [](const Run& r) { return step_field(r.s.settling_step); }},
    {{"final_disagreement", T::number, sd, "δ(K)", ""},
     [](const Run& r) { return number_field(r.s.final_disagreement); }},
    {{"consensus_value", T::number, sd, "the mean of the final state; empty when it diverged", io::when::one_d},
     [](const Run& r) { return coordinate(r.s, 0); }},
    {{"consensus_value_x", T::number, sd, "the mean of the final state's first coordinate; empty when it"
      " diverged", io::when::two_d},
     [](const Run& r) { return coordinate(r.s, 0); }},
    {{"consensus_value_y", T::number, sd, "the mean of the final state's second coordinate; empty when it"
      " diverged", io::when::two_d},
     [](const Run& r) { return coordinate(r.s, 1); }},
    {{"drift", T::number, sd, "the largest |mean x_c(K) − mean x_c(0)| over the coordinates c (metrics.json"
      " has one per coordinate); empty when it diverged", ""},
     [](const Run& r) { return r.s.diverged ? std::string() : number_field(r.s.drift); }},
    {{"diverged", T::boolean, "", "the state stopped being finite", ""},
     [](const Run& r) { return boolean_field(r.s.diverged); }},
    {{"divergence_step", T::step, st, "the first step whose state was not finite", ""},
     [](const Run& r) { return step_field(r.s.divergence_step); }},
    {{"threshold", T::number, sd, "τ", ""}, [](const Run& r) { return number_field(r.s.threshold); }},
    {{"verdict", T::text, "", "what became of the run (docs/model.md, \"Verdicts\")", ""},
     [](const Run& r) { return r.rec.refused ? std::string("refused") : std::string(metrics::to_string(r.s.verdict)); }},
    {{"error", T::text, "", "why the loader refused the run's scene (verdict \"refused\": the run did not run,"
      " and every other field is empty); empty otherwise", ""},
     [](const Run& r) { return csv_field(r.rec.error); }},
    {{"growth_rate", T::number, "factor per step", "of δ's envelope at the end; empty when not measured", ""},
     [](const Run& r) { return r.s.growth_rate ? number_field(*r.s.growth_rate) : std::string(); }},
    {{"physical_convergence_step", T::step, st, "the robots' first-hit step", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return step_field(p.convergence_step); }); }},
    {{"physical_settling_step", T::step, st, "the robots' settling step", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return step_field(p.settling_step); }); }},
    {{"tracking_rms", T::number, m, "|robot − target|, root mean square over robots and steps k ≥ 1", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return number_field(p.tracking_rms); }); }},
    {{"tracking_max", T::number, m, "the largest |robot − target|", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return number_field(p.tracking_max); }); }},
    {{"collisions", T::integer, "", "collisions begun between robots and with the walls", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return std::to_string(p.robot_contacts + p.wall_contacts); }); }},
    {{"path_length", T::number, m, "the distance the robots drove, all together", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return number_field(total_path(p)); }); }},
    {{"robot_settling_time", T::number, "s", "the last robot's arrival at its target (metrics.json's"
      " physics.settling_time); empty when one never arrived", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return optional_field(p.settling_time()); }); }},
    {{"robot_contacts", T::integer, "", "collisions begun between robots", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return std::to_string(p.robot_contacts); }); }},
    {{"wall_contacts", T::integer, "", "collisions begun with the walls and obstacles", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return std::to_string(p.wall_contacts); }); }},
    {{"min_clearance", T::number, m, "the smaller of physics.min_robot_clearance and physics.min_wall_clearance", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return number_field(p.min_clearance()); }); }},
    {{"physical_verdict", T::text, "", "where the robots ended: settled, not at target, or stuck at the end", phys},
     [](const Run& r) { return physical(r, [](const metrics::PhysicalSummary& p) { return csv_field(std::string(metrics::to_string(p.verdict))); }); }},
    {{"expected", T::maybe_boolean, "", "the scene's [expect] held, judged on the first-hit; empty when it"
      " expects nothing", ""},
     [](const Run& r) { return r.rec.judged ? boolean_field(r.rec.expected) : std::string(); }},
    {{"expected_if_settled", T::maybe_boolean, "", "the same, with every first-hit claim judged on the"
      " settling step", ""},
     [](const Run& r) { return r.rec.judged ? boolean_field(r.rec.expected_if_settled) : std::string(); }},
  };
  return table;
}
// clang-format on

// the conditions of a sweep that pick its columns
std::vector<std::string_view> holding(bool physics, std::int32_t dimensions) {
  std::vector<std::string_view> h = {dimensions == 2 ? io::when::two_d : io::when::one_d};
  if (physics) h.push_back(phys);
  return h;
}

// a record's CSV line, newline included; a refused run's fields are empty but its run, values,
// verdict and error
std::string row_of(const Record& rec, const metrics::Summary& s, bool physics) {
  const auto h = holding(physics, s.dimensions);
  const Run r{rec, s};
  std::string row;
  for (const Column& c : columns()) {
    if (!io::present(c.doc, h)) continue;
    if (!c.field) {
      for (const auto& v : rec.values) row += (row.empty() ? "" : ",") + csv_field(v);
      continue;
    }
    const bool kept = !rec.refused || c.doc.name == "run" || c.doc.name == "verdict" || c.doc.name == "error";
    row += (row.empty() ? "" : ",") + (kept ? c.field(r) : std::string());
  }
  return row + '\n';
}

}  // namespace

io::OutputDoc csv_doc() {
  io::OutputDoc doc{"sweep CSV", "vipro sweep's FILE (and vipro.sweep's rows): one row per run, in run order", {}};
  for (const Column& c : columns()) doc.fields.push_back(c.doc);
  return doc;
}

std::string header(const std::vector<std::string>& keys, bool physics, std::int32_t dimensions) {
  const auto h = holding(physics, dimensions);
  std::string out;
  for (const Column& c : columns()) {
    if (!io::present(c.doc, h)) continue;
    if (c.field)
      out += (out.empty() ? "" : ",") + std::string(c.doc.name);
    else
      for (const auto& k : keys) out += (out.empty() ? "" : ",") + k;
  }
  return out + "\n";
}

Record from_run(std::int64_t run, std::vector<std::string> values, const metrics::Summary& s,
                const metrics::ExpectDef& expect, bool physics) {
  Record rec;
  rec.run = run;
  rec.first_hit = s.convergence_step;
  rec.settled = s.settling_step;
  rec.failed = metrics::is_failure(s.verdict);
  // as written (first-hit), and with every first-hit claim judged on the settling step instead
  const metrics::Judgement judged = metrics::judge(expect, s);
  rec.judged = !judged.checks.empty();
  rec.expected = judged.pass;
  metrics::Summary on_settling = s;
  on_settling.convergence_step = s.settling_step;
  rec.expected_if_settled = metrics::judge(expect, on_settling).pass;
  rec.values = std::move(values);
  if (physics && s.physics) {
    const metrics::PhysicalSummary& p = *s.physics;
    const double clearance = p.min_clearance();
    rec.robots = Record::Robots{total_path(p), p.settling_time(), p.robot_contacts, p.wall_contacts,
                                std::isfinite(clearance) ? std::optional<double>(clearance) : std::nullopt};
  }
  rec.row = row_of(rec, s, physics);
  return rec;
}

Record refused(std::int64_t run, std::vector<std::string> values, const std::string& error, bool physics,
               std::int32_t dimensions) {
  Record rec;
  rec.run = run;
  rec.values = std::move(values);
  rec.refused = true;
  rec.judged = false;
  rec.error = error;
  // one line per row: a --resume reads the partial file line by line
  for (char& c : rec.error)
    if (c == '\n' || c == '\r') c = ' ';
  metrics::Summary none;
  none.dimensions = dimensions;
  rec.row = row_of(rec, none, physics);
  return rec;
}

}  // namespace vipro::app::sweep
