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

}  // namespace

std::string header(const std::vector<std::string>& keys, bool physics, std::int32_t dimensions) {
  std::string h = "run";
  for (const auto& k : keys) h += "," + k;
  h += ",converged,convergence_step,settled,settling_step,final_disagreement,";
  h += dimensions == 2 ? "consensus_value_x,consensus_value_y" : "consensus_value";
  h += ",drift,diverged,divergence_step,threshold,verdict,growth_rate";
  if (physics)
    h += ",physical_convergence_step,physical_settling_step,tracking_rms,tracking_max,collisions,physical_verdict";
  return h + ",expected,expected_if_settled\n";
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

  std::string& r = rec.row;
  r = std::to_string(run);
  for (const auto& v : values) r += "," + csv_field(v);
  r += s.converged() ? ",true," : ",false,";
  r += step_field(s.convergence_step);
  r += s.settled() ? ",true," : ",false,";
  r += step_field(s.settling_step) + ",";
  r += number_field(s.final_disagreement) + ",";
  for (std::int32_t c = 0; c < s.dimensions; ++c)  // one column per coordinate, empty when it diverged
    r += (static_cast<std::size_t>(c) < s.consensus_value.size() ? number_field(s.consensus_value[static_cast<std::size_t>(c)])
                                                               : std::string()) + ",";
  r += (s.diverged ? std::string() : number_field(s.drift)) + ",";
  r += s.diverged ? "true," : "false,";
  r += step_field(s.divergence_step) + ",";
  r += number_field(s.threshold) + "," + std::string(metrics::to_string(s.verdict)) + ",";
  r += s.growth_rate ? number_field(*s.growth_rate) : std::string();
  if (physics) {
    const auto& p = s.physics;
    r += "," + (p ? step_field(p->convergence_step) : "") + "," + (p ? step_field(p->settling_step) : "") + "," +
         (p ? number_field(p->tracking_rms) : "") + "," + (p ? number_field(p->tracking_max) : "") + "," +
         (p ? std::to_string(p->robot_contacts + p->wall_contacts) : "") + "," +
         (p ? csv_field(std::string(metrics::to_string(p->verdict))) : "");
  }
  if (!rec.judged) r += ",,\n";  // nothing to expect: neither true nor false
  else r += std::string(rec.expected ? ",true" : ",false") + (rec.expected_if_settled ? ",true\n" : ",false\n");
  rec.values = std::move(values);
  return rec;
}

}  // namespace vipro::app::sweep
