#include "resume.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace vipro::app::sweep {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else quoted = !quoted;
    } else if (c == ',' && !quoted) {
      f.push_back(cur), cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

namespace {

// a kept row back into a record, by the header's column names
struct Columns {
  std::size_t hit = 0, settled = 0, verdict = 0, error = 0, expected = 0, expected_settled = 0, count = 0;
  // --with-physics: the robots' columns (count when the header has none)
  std::size_t path = 0, settling_time = 0, robot_contacts = 0, wall_contacts = 0, clearance = 0;
  bool physics = false;
  explicit Columns(const std::string& header) {
    std::string h = header;
    if (!h.empty() && h.back() == '\n') h.pop_back();
    const auto names = split_csv(h);
    static const io::OutputDoc table = csv_doc();
    auto at = [&](const char* name) {
      if (!io::find_field(table, name))
        throw std::logic_error(std::string("the sweep CSV's table has no column ") + name);
      return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    };
    hit = at("convergence_step"), settled = at("settling_step"), verdict = at("verdict"), error = at("error");
    expected = at("expected"), expected_settled = at("expected_if_settled");
    path = at("path_length"), settling_time = at("robot_settling_time"), robot_contacts = at("robot_contacts");
    wall_contacts = at("wall_contacts"), clearance = at("min_clearance");
    count = names.size();
    physics = path < count;
  }
};

std::optional<std::int64_t> step_of(const std::string& field) {
  if (field.empty()) return std::nullopt;
  return std::stoll(field);
}

std::optional<double> number_of(const std::string& field) {
  if (field.empty()) return std::nullopt;
  return std::stod(field);
}

// the robots' figures of a kept row (std::invalid_argument or std::out_of_range when one is not a number)
Record::Robots robots_of(const std::vector<std::string>& f, const Columns& cols) {
  Record::Robots r;
  r.path_length = number_of(f[cols.path]).value_or(NAN);
  r.settling_time = number_of(f[cols.settling_time]);
  r.robot_contacts = std::stoll(f[cols.robot_contacts]);
  r.wall_contacts = std::stoll(f[cols.wall_contacts]);
  r.min_clearance = number_of(f[cols.clearance]);
  return r;
}

}  // namespace

std::optional<Record> parse_row(const std::string& line, const std::string& header, const Plan& plan, std::int64_t n) {
  const Columns cols(header);
  const auto f = split_csv(line);
  if (f.size() != cols.count || f[0] != std::to_string(n)) return std::nullopt;
  const std::vector<std::string> values(f.begin() + 1, f.begin() + 1 + static_cast<std::ptrdiff_t>(plan.keys.size()));
  if (values != plan.assignment(n)) return std::nullopt;  // another sweep's row
  Record r;
  r.run = n;
  r.values = values;
  if (f[cols.verdict] == "refused") {  // its scene was refused: nothing but its message to keep
    r.refused = true;
    r.judged = false;
    r.error = f[cols.error];
    r.row = line + "\n";
    return r;
  }
  try {
    r.first_hit = step_of(f[cols.hit]);
    r.settled = step_of(f[cols.settled]);
    if (cols.physics) r.robots = robots_of(f, cols);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const auto verdict = metrics::parse_verdict(f[cols.verdict]);
  if (!verdict) return std::nullopt;
  r.failed = metrics::is_failure(*verdict);
  r.judged = !f[cols.expected].empty();
  r.expected = f[cols.expected] == "true";
  r.expected_if_settled = f[cols.expected_settled] == "true";
  r.row = line + "\n";
  return r;
}

Kept read_partial(const std::filesystem::path& partial, const std::string& header, const Plan& plan) {
  Kept kept;
  std::ifstream in(partial, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != header) return kept;
  kept.header_matches = true;
  kept.bytes = header.size();
  for (std::int64_t n = 0; n < plan.runs && std::getline(in, line); ++n) {
    if (in.eof()) break;  // no newline: a row cut short by the kill
    auto r = parse_row(line, header, plan, n);
    if (!r) break;
    kept.bytes += r->row.size();
    kept.records.push_back(std::move(*r));
  }
  return kept;
}

}  // namespace vipro::app::sweep
