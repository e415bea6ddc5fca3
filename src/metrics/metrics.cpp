#include "vipro/metrics/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace vipro::metrics {

std::string_view to_string(Reference r) {
  switch (r) {
    case Reference::mean: return "mean";
    case Reference::spread: return "spread";
    case Reference::absolute: return "absolute";
  }
  return "?";
}

double threshold(const ConvergenceDef& def, double initial_mean_abs, double initial_disagreement) {
  switch (def.reference) {
    case Reference::mean: return def.tolerance * initial_mean_abs;
    case Reference::spread: return def.tolerance * initial_disagreement;
    case Reference::absolute: return def.tolerance;
  }
  return def.tolerance;
}

std::string_view to_string(RunEnd e) {
  switch (e) {
    case RunEnd::completed: return "completed";
    case RunEnd::diverged: return "diverged";
    case RunEnd::stopped: return "stopped";
  }
  return "?";
}

std::string format_step(const std::optional<std::int64_t>& step) {
  return step ? std::to_string(*step) : std::string("none");
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string yes_no(bool b) { return b ? "true" : "false"; }

// the physical [expect] keys a scene gives, "all_arrived, max_robot_contacts": what a run without
// robots could not check
std::string physical_keys(const ExpectDef& e) {
  const std::pair<const char*, bool> keys[] = {
      {"physical_converged", e.physical_converged.has_value()}, {"physical_within", e.physical_within.has_value()},
      {"physical_settled", e.physical_settled.has_value()},     {"max_collisions", e.max_collisions.has_value()},
      {"tracking_max_below", e.tracking_max_below.has_value()}, {"physical_verdict", e.physical_verdict.has_value()},
      {"max_robot_contacts", e.max_robot_contacts.has_value()}, {"max_wall_contacts", e.max_wall_contacts.has_value()},
      {"all_arrived", e.all_arrived.has_value()},               {"min_clearance_above", e.min_clearance_above.has_value()}};
  std::string out;
  for (const auto& [key, given] : keys)
    if (given) out += (out.empty() ? "" : ", ") + std::string(key);
  return out;
}

}  // namespace

std::vector<Check> evaluate(const ExpectDef& e, const Summary& s) {
  std::vector<Check> out;
  const std::string hit = "first-hit " + format_step(s.convergence_step);
  const std::string set = "settled " + format_step(s.settling_step);
  if (e.converged)
    out.push_back({"converged", "converged = " + yes_no(*e.converged), hit,
                   s.converged() == *e.converged});
  if (e.within)
    out.push_back({"within", "first-hit <= " + std::to_string(*e.within), hit,
                   s.convergence_step && *s.convergence_step <= *e.within});
  if (e.later_than)
    out.push_back({"later_than", "first-hit > " + std::to_string(*e.later_than), hit,
                   s.convergence_step && *s.convergence_step > *e.later_than});
  if (e.settled)
    out.push_back({"settled", "settled = " + yes_no(*e.settled), set, s.settled() == *e.settled});
  if (e.settled_within)
    out.push_back({"settled_within", "settled <= " + std::to_string(*e.settled_within), set,
                   s.settling_step && *s.settling_step <= *e.settled_within});
  if (e.diverged)
    out.push_back({"diverged", "diverged = " + yes_no(*e.diverged),
                   s.diverged ? "diverged at step " + format_step(s.divergence_step) : "finite",
                   s.diverged == *e.diverged});
  if (e.verdict)
    out.push_back({"verdict", "verdict = " + std::string(to_string(*e.verdict)),
                   "verdict " + std::string(to_string(s.verdict)), s.verdict == *e.verdict});
  if (e.final_disagreement_below)
    out.push_back({"final_disagreement_below", "final δ < " + number(*e.final_disagreement_below),
                   "final δ " + number(s.final_disagreement),
                   s.final_disagreement < *e.final_disagreement_below});
  if (e.max_drift)
    out.push_back({"max_drift", "drift <= " + number(*e.max_drift), "drift " + number(s.drift),
                   s.drift <= *e.max_drift});
  if (e.consensus_value) {
    double worst = 0.0;
    for (double v : s.consensus_value) worst = std::fmax(worst, std::fabs(v - *e.consensus_value));
    out.push_back({"consensus_value",
                   "consensus value " + number(*e.consensus_value) + " ± " +
                       number(e.consensus_tolerance),
                   "consensus value " + (s.consensus_value.empty() ? std::string("none")
                                                                   : number(s.consensus_value[0])),
                   !s.diverged && worst <= e.consensus_tolerance});
  }
  if (e.needs_physics() && !s.physics) {
    out.push_back({"physics", physical_keys(e), "not checked (physics off)", false, false});
  } else if (e.needs_physics()) {
    const PhysicalSummary* p = &*s.physics;
    const std::string none = "no physics in this run";
    const std::string phit = p ? "physical first-hit " + format_step(p->convergence_step) : none;
    if (e.physical_converged)
      out.push_back({"physical_converged", "physical_converged = " + yes_no(*e.physical_converged), phit,
                     p && p->convergence_step.has_value() == *e.physical_converged});
    if (e.physical_within)
      out.push_back({"physical_within", "physical first-hit <= " + std::to_string(*e.physical_within), phit,
                     p && p->convergence_step && *p->convergence_step <= *e.physical_within});
    if (e.physical_settled)
      out.push_back({"physical_settled", "physical_settled = " + yes_no(*e.physical_settled),
                     p ? "physically settled " + format_step(p->settling_step) : none,
                     p && p->settling_step.has_value() == *e.physical_settled});
    if (e.max_collisions) {
      const std::int64_t c = p ? p->robot_contacts + p->wall_contacts : 0;
      out.push_back({"max_collisions", "collisions <= " + std::to_string(*e.max_collisions),
                     p ? std::to_string(c) + " collisions" : none, p && c <= *e.max_collisions});
    }
    if (e.max_robot_contacts)
      out.push_back({"max_robot_contacts", "robot contacts <= " + std::to_string(*e.max_robot_contacts),
                     std::to_string(p->robot_contacts) + " robot contacts", p->robot_contacts <= *e.max_robot_contacts});
    if (e.max_wall_contacts)
      out.push_back({"max_wall_contacts", "wall contacts <= " + std::to_string(*e.max_wall_contacts),
                     std::to_string(p->wall_contacts) + " wall contacts", p->wall_contacts <= *e.max_wall_contacts});
    if (e.all_arrived) {
      std::int64_t away = 0;
      for (const auto& t : p->arrival_time) away += !t;
      out.push_back({"all_arrived", "all_arrived = " + yes_no(*e.all_arrived),
                     away ? std::to_string(away) + " of " + std::to_string(p->arrival_time.size()) + " robots not at their targets"
                          : "every robot at its target, the last from " + number(p->settling_time().value_or(0.0)) + " s",
                     p->all_arrived() == *e.all_arrived});
    }
    if (e.min_clearance_above)
      out.push_back({"min_clearance_above", "clearance > " + number(*e.min_clearance_above) + " m",
                     "clearance " + number(p->min_clearance()) + " m (robots " + number(p->min_robot_clearance) +
                         ", walls " + number(p->min_wall_clearance) + ")",
                     p->min_clearance() > *e.min_clearance_above});
    if (e.tracking_max_below)
      out.push_back({"tracking_max_below", "tracking error < " + number(*e.tracking_max_below) + " m",
                     p ? "tracking error " + number(p->tracking_max) + " m" : none,
                     p && p->tracking_max < *e.tracking_max_below});
    if (e.physical_verdict)
      out.push_back({"physical_verdict", "robots " + std::string(to_string(*e.physical_verdict)),
                     p ? "robots " + std::string(to_string(p->verdict)) : none,
                     p && p->verdict == *e.physical_verdict});
  }
  if (e.reference_within || e.reference_error_below) {
    const LeaderSummary* l = s.leader ? &*s.leader : nullptr;
    const std::string none = "no leader";
    if (e.reference_within)
      out.push_back({"reference_within", "tracking error <= τ by step " + std::to_string(*e.reference_within),
                     l ? (l->first_within ? "within at step " + std::to_string(*l->first_within) : std::string("never within"))
                       : none,
                     l && l->first_within && *l->first_within <= *e.reference_within});
    if (e.reference_error_below)
      out.push_back({"reference_error_below", "final tracking error < " + number(*e.reference_error_below),
                     l ? "final tracking error " + number(l->final_mean_error) : none,
                     l && l->final_mean_error < *e.reference_error_below});
  }
  if (e.saved_above)
    out.push_back({"saved_above", "saved > " + number(*e.saved_above),
                   s.trigger ? "saved " + number(s.trigger->saved_fraction) : "sent every step",
                   s.trigger && s.trigger->saved_fraction > *e.saved_above});
  if (e.stays_connected || e.min_lambda2_above) {
    const NetworkSummary::Connectivity* c = s.network && s.network->connectivity ? &*s.network->connectivity : nullptr;
    const std::string none = "no connectivity measured";
    if (e.stays_connected)
      out.push_back({"stays_connected", "stays_connected = " + yes_no(*e.stays_connected),
                     c ? (c->first_disconnection ? "disconnected at step " + std::to_string(*c->first_disconnection)
                                                 : std::string("connected throughout"))
                       : none,
                     c && (c->connected_fraction == 1.0) == *e.stays_connected});
    if (e.min_lambda2_above)
      out.push_back({"min_lambda2_above", "min λ₂ > " + number(*e.min_lambda2_above),
                     c && c->lambda2_unresolved > 0 ? "λ₂ not resolved " + std::to_string(c->lambda2_unresolved) + " times"
                     : c && c->min_lambda2          ? "min λ₂ " + number(*c->min_lambda2)
                                                    : "λ₂ not computed",
                     c && c->lambda2_unresolved == 0 && c->min_lambda2 && *c->min_lambda2 > *e.min_lambda2_above});
  }
  return out;
}

Judgement judge(const ExpectDef& expect, const Summary& summary) {
  Judgement j;
  j.checks = evaluate(expect, summary);
  const bool expected = expect.verdict == summary.verdict ||
                        (summary.verdict == Verdict::diverged && expect.diverged.value_or(false));
  j.failed_unexpectedly = is_failure(summary.verdict) && !expected;
  j.failed = j.failed_unexpectedly;
  for (const Check& c : j.checks) {
    j.unchecked = j.unchecked || !c.checked;
    j.failed = j.failed || (c.checked && !c.pass);
  }
  j.pass = !j.failed && !j.unchecked;
  return j;
}

}  // namespace vipro::metrics
