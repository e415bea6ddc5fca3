#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace vipro::app::sweep {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

namespace {

struct Group {
  std::int64_t count = 0, converged = 0, settled = 0, expected = 0, expected_settled = 0, failed = 0;  // failed: unstable or diverged
  std::int64_t judged = 0;  // runs whose scene expects something
  std::int64_t refused = 0;  // runs whose scene was refused: in no other count
  std::vector<double> hit, set;
  // --with-physics: each run's robots (settling: of the runs whose robots all arrived)
  std::int64_t arrived = 0, robot_contacts = 0, wall_contacts = 0;
  std::vector<double> path, settling, clearance;
};

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string fraction(std::int64_t part, std::int64_t whole) {
  if (whole == 0) return "";  // every run of the group was refused
  return short_number(static_cast<double>(part) / static_cast<double>(whole));
}

// the numbers of a group's steps at q; empty when no run reached it
std::string at_quantile(const std::vector<double>& v, double q) {
  const double value = quantile(v, q);
  return std::isnan(value) ? std::string() : short_number(value);
}

// the summary's columns after the keys; each row a column's documentation and its field
struct Column {
  io::FieldDoc doc;
  std::string (*field)(const Group&);
};

using T = io::FieldType;
constexpr std::string_view st = "step", phys = "--with-physics";

std::string mean_of(std::int64_t total, std::int64_t count) { return fraction(total, count); }

std::string smallest(const std::vector<double>& v) {
  return v.empty() ? std::string() : short_number(*std::min_element(v.begin(), v.end()));
}

// clang-format off
const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
    {{"KEY", T::varied, "", "one column per --vary key but seed, in their order: the group's value", ""}, nullptr},
    {{"runs", T::integer, "", "the runs of the group (its seeds) that ran; the fractions below are of these", ""},
     [](const Group& g) { return std::to_string(g.count); }},
    {{"refused", T::integer, "", "the runs of the group whose scene the loader refused (verdict \"refused\" in the"
      " sweep CSV), counted nowhere else", ""},
     [](const Group& g) { return std::to_string(g.refused); }},
    {{"converged", T::number, "", "the fraction that first-hit", ""},
     [](const Group& g) { return fraction(g.converged, g.count); }},
    {{"settled", T::number, "", "the fraction that settled", ""},
     [](const Group& g) { return fraction(g.settled, g.count); }},
    {{"first_hit_p10", T::number, st, "the 10 % quantile of the first-hit steps (of the runs that first-hit)", ""},
     [](const Group& g) { return at_quantile(g.hit, 0.1); }},
    {{"first_hit_median", T::number, st, "their median", ""}, [](const Group& g) { return at_quantile(g.hit, 0.5); }},
    {{"first_hit_p90", T::number, st, "their 90 % quantile", ""},
     [](const Group& g) { return at_quantile(g.hit, 0.9); }},
    {{"settled_p10", T::number, st, "the 10 % quantile of the settling steps (of the runs that settled)", ""},
     [](const Group& g) { return at_quantile(g.set, 0.1); }},
    {{"settled_median", T::number, st, "their median", ""}, [](const Group& g) { return at_quantile(g.set, 0.5); }},
    {{"settled_p90", T::number, st, "their 90 % quantile", ""}, [](const Group& g) { return at_quantile(g.set, 0.9); }},
    {{"unstable", T::number, "", "the fraction whose verdict is unstable or diverged", ""},
     [](const Group& g) { return fraction(g.failed, g.count); }},
    {{"expected", T::number, "", "the fraction whose [expect] held; empty when the scene expects nothing", ""},
     [](const Group& g) { return g.judged ? fraction(g.expected, g.judged) : std::string(); }},
    {{"expected_if_settled", T::number, "", "the same, judged on the settling step", ""},
     [](const Group& g) { return g.judged ? fraction(g.expected_settled, g.judged) : std::string(); }},
    {{"all_arrived", T::number, "", "the fraction whose robots all arrived (a robot_settling_time)", phys},
     [](const Group& g) { return fraction(g.arrived, g.count); }},
    {{"robot_settling_time_median", T::number, "s", "the median robot_settling_time of those runs", phys},
     [](const Group& g) { return at_quantile(g.settling, 0.5); }},
    {{"robot_settling_time_p90", T::number, "s", "their 90 % quantile", phys},
     [](const Group& g) { return at_quantile(g.settling, 0.9); }},
    {{"path_length_median", T::number, "m", "the median of the runs' path_length", phys},
     [](const Group& g) { return at_quantile(g.path, 0.5); }},
    {{"robot_contacts_mean", T::number, "", "robot_contacts per run (a mean: a median of mostly 0 hides the rest)", phys},
     [](const Group& g) { return mean_of(g.robot_contacts, g.count); }},
    {{"robot_contacts_total", T::integer, "", "robot_contacts over the group's runs", phys},
     [](const Group& g) { return std::to_string(g.robot_contacts); }},
    {{"wall_contacts_mean", T::number, "", "wall_contacts per run", phys},
     [](const Group& g) { return mean_of(g.wall_contacts, g.count); }},
    {{"wall_contacts_total", T::integer, "", "wall_contacts over the group's runs", phys},
     [](const Group& g) { return std::to_string(g.wall_contacts); }},
    {{"min_clearance_min", T::number, "m", "the smallest min_clearance of the group's runs", phys},
     [](const Group& g) { return smallest(g.clearance); }},
    {{"min_clearance_median", T::number, "m", "their median", phys},
     [](const Group& g) { return at_quantile(g.clearance, 0.5); }},
  };
  return table;
}
// clang-format on

}  // namespace

std::string summary_csv(const Plan& plan, const std::vector<Record>& records) {
  std::vector<std::size_t> group_keys;  // every key but the seed
  for (std::size_t k = 0; k < plan.keys.size(); ++k)
    if (plan.keys[k] != "seed") group_keys.push_back(k);
  std::map<std::string, Group> groups;
  std::vector<std::string> order;
  for (const Record& r : records) {
    std::string key;
    for (std::size_t k : group_keys) key += (key.empty() ? "" : ",") + r.values[k];
    if (!groups.count(key)) order.push_back(key);
    Group& g = groups[key];
    if (r.refused) {
      ++g.refused;
      continue;
    }
    ++g.count;
    if (r.first_hit) ++g.converged, g.hit.push_back(static_cast<double>(*r.first_hit));
    if (r.settled) ++g.settled, g.set.push_back(static_cast<double>(*r.settled));
    g.failed += r.failed;
    g.judged += r.judged;
    g.expected += r.judged && r.expected;
    g.expected_settled += r.judged && r.expected_if_settled;
    if (r.robots) {
      g.arrived += r.robots->settling_time.has_value();
      if (r.robots->settling_time) g.settling.push_back(*r.robots->settling_time);
      if (std::isfinite(r.robots->path_length)) g.path.push_back(r.robots->path_length);
      if (r.robots->min_clearance) g.clearance.push_back(*r.robots->min_clearance);
      g.robot_contacts += r.robots->robot_contacts;
      g.wall_contacts += r.robots->wall_contacts;
    }
  }
  // the robots' columns when the runs had robots (every run of a --with-physics sweep)
  const bool physics = std::any_of(records.begin(), records.end(), [](const Record& r) { return r.robots.has_value(); });
  auto shown = [&](const Column& c) { return physics || c.doc.when != phys; };
  std::string out, line;
  auto add = [&](const std::string& field) { line += (line.empty() ? "" : ",") + field; };
  for (const Column& c : columns()) {
    if (!shown(c)) continue;
    if (c.field)
      add(std::string(c.doc.name));
    else
      for (std::size_t k : group_keys) add(plan.keys[k]);
  }
  out = line + "\n";
  for (const auto& key : order) {
    const Group& g = groups[key];
    line.clear();
    for (const Column& c : columns()) {
      if (!shown(c)) continue;
      if (c.field)
        add(c.field(g));
      else if (!key.empty())
        add(key);  // the group's values, already joined by commas
    }
    out += line + "\n";
  }
  return out;
}

std::string axis_label(const std::string& y, bool from_summary) {
  const io::OutputDoc doc = from_summary ? summary_doc() : csv_doc();
  const io::FieldDoc* field = io::find_field(doc, from_summary ? y + "_median" : y);
  const std::string unit = field ? std::string(field->unit) : std::string();
  if (from_summary) return y + " (" + (unit.empty() ? "" : unit + "; ") + "median of the runs)";
  return field ? io::axis_label(*field) : y;
}

io::OutputDoc summary_doc() {
  io::OutputDoc doc{"sweep summary CSV",
                    "FILE with `.summary.csv` for its extension (and vipro.sweep's summary): one row per group of the "
                    "non-seed keys, in order of appearance",
                    {}};
  for (const Column& c : columns()) doc.fields.push_back(c.doc);
  return doc;
}

}  // namespace vipro::app::sweep
