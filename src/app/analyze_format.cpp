// `vipro analyze`'s report in words (report_text) and as JSON (report_json, --json): the same
// AnalyzeReport, each number computed once by analyze_report.cpp.
#include <charconv>
#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>

#include "analyze_report.hpp"
#include "vipro/core/factor_text.hpp"

namespace vipro::app {

using json = nlohmann::ordered_json;

std::string report_number(double v) {
  if (std::isnan(v)) return "not resolved";  // a ρ the method could not vouch for
  if (!std::isfinite(v)) return "inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string report_factor(double v) { return std::isfinite(v) ? core::factor_text(v) : report_number(v); }

namespace {

const auto num = report_number;
const auto factor = report_factor;

// the scene's own gain as it was given (the shortest text that reads back as it): at 6 digits a
// gain of 0.49999999 printed as 0.5, right under "ρ < 1 for constant gains below a = 0.5"
std::string given(double v) {
  if (!std::isfinite(v)) return report_number(v);
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

json radius_json(const analysis::Radius& r) {
  return {{"rho", r.rho}, {"root", {r.root.real(), r.root.imag()}}, {"slowest_mode_laplacian", r.mode_laplacian},
          {"period", r.period}, {"method", r.method}, {"accuracy", r.accuracy}};
}

json steps_json(double s) { return std::isfinite(s) ? json(std::ceil(s)) : json(nullptr); }

json step_json(const std::optional<std::int64_t>& k) { return k ? json(*k) : json(nullptr); }

// how far the predicted settling step may be from the true one, from ρ's accuracy alone: the step
// k ≈ ln(A/τ)/(1 − ρ) moves by k·Δρ/(1 − ρ) when ρ moves by Δρ, which near ρ = 1 is many steps
// (NaN without a step)
double settling_spread(const GainReport& g) {
  if (!g.settling || !g.settling->step || !(g.radius.rho < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(*g.settling->step) * g.radius.accuracy / (1.0 - g.radius.rho);
}

json gain_json(const GainReport& g) {
  json j = radius_json(g.radius);
  j["gain"] = g.gain;
  j["predicted_steps"] = steps_json(g.predicted_steps);
  j["slowest_mode"] = g.slowest_mode;
  if (g.settling) {
    j["predicted_settling_step"] = step_json(g.settling->step);
    const double spread = settling_spread(g);
    j["predicted_settling_step_within"] = std::isfinite(spread) ? json(std::ceil(spread)) : json(nullptr);
    j["common_mode_growth"] = g.settling->common_growth;
  }
  return j;
}

void gain_text(std::ostringstream& txt, const char* label, const GainReport& g, bool scene_gain = false) {
  txt << "  " << label << " a = " << (scene_gain ? given(g.gain) : num(g.gain)) << ": ρ = " << factor(g.radius.rho) << " (" << g.radius.method << ")\n";
  txt << "              slowest mode: " << g.slowest_mode << "\n";
  if (!g.settling) return;
  const analysis::SettlingPrediction& p = *g.settling;
  txt << "              predicted settling step: "
      << (p.step ? std::to_string(*p.step) + " (the initial state in its " + std::to_string(p.modes) + " modes)"
                 : "none (" + p.note + ")")
      << "; from ρ alone " << (std::isfinite(g.predicted_steps) ? num(std::ceil(g.predicted_steps)) : "never") << "\n";
  if (const double spread = settling_spread(g); spread >= 1.0)
    txt << "              that step is within about ±" << num(std::ceil(spread)) << " steps: ρ is known to ±"
        << num(g.radius.accuracy) << ", and near 1 each Δρ moves the step by k·Δρ/(1 − ρ)\n";
  if (p.step && !p.note.empty()) txt << "              WARNING: " << p.note << "\n";
}

void stability_text(std::ostringstream& txt, const AnalyzeReport& r) {
  const analysis::CriticalGain& limit = r.limit;
  if (limit.gain)
    txt << "  stability   ρ < 1 for constant gains below a = " << num(*limit.gain) << " ("
        << (r.neighbor ? "neighbor" : "full") << " model, this graph and "
        << (r.per_link_delays ? "these link delays" : "delay") << ")"
        << (r.closed_form ? ": a*(d) = 2 sin(π/(2(2d+1)))/λ_max" : "") << "\n";
  else if (!limit.resolved)
    txt << "  stability   the limit is not resolved (" << limit.method
        << (limit.below > 0.0 ? "; ρ just below and above the crossing: " + factor(limit.below) + ", " + factor(limit.above) : "")
        << ")\n";
  else if (r.best.radius.rho >= 1.0)
    txt << "  stability   no constant gain up to " << num(r.search_upper) << " gives ρ < 1\n";
  else
    txt << "  stability   ρ < 1 for every constant gain up to 1000 times the best one\n";
  if (r.neighbor)
    txt << "  convexity   the update stays a convex combination for a <= 1/Δ_max = " << num(r.convexity) << "\n";
}

}  // namespace

std::string report_text(const AnalyzeReport& r) {
  const analysis::Spectrum& spec = r.spectrum;
  std::ostringstream txt;
  txt << r.scene << ": " << r.network << "\n";
  txt << "  Laplacian   λ₂ = " << num(spec.lambda2) << ", λ_max = " << num(spec.lambda_max) << "; degrees "
      << num(spec.degree_min) << ".." << num(spec.degree_max) << (spec.regular ? " (regular)" : "") << "\n";
  stability_text(txt, r);
  if (r.constant) gain_text(txt, "constant   ", *r.constant, /*scene_gain=*/true);
  if (r.at_max) gain_text(txt, "adaptive, at", *r.at_max);
  if (r.at_min) gain_text(txt, "adaptive, at", *r.at_min);
  txt << "  measured    first-hit " << metrics::format_step(r.convergence_step) << ", settled "
      << metrics::format_step(r.settling_step) << ", verdict " << metrics::to_string(r.verdict)
      << " (τ = " << num(r.threshold) << ", δ(0) = " << num(r.initial_disagreement) << ")\n";
  txt << "  best const. a = " << num(r.best.gain) << ": ρ = " << factor(r.best.radius.rho) << " (the smallest ρ for a <= "
      << num(r.search_upper) << ")\n";
  for (std::size_t i = 0; i < r.ignored.size(); ++i)
    txt << (i == 0 ? "  ignored     " : "              ") << r.ignored[i] << "\n";
  if (r.map) txt << "  map         " << r.map->csv << ", " << r.map->listed << "\n";
  if (r.memory) txt << memory_text(*r.memory);
  return txt.str();
}

json report_json(const AnalyzeReport& r) {
  const analysis::Spectrum& spec = r.spectrum;
  json j;
  j["scene"] = r.scene;
  j["agents"] = r.agents;
  j["topology"] = r.topology;
  j["model"] = r.neighbor ? "neighbor" : "full";
  // as metrics.json: d when every message takes it, else null and the range (per-link delays, jitter)
  const bool uniform = r.delay_min == r.delay_max;
  j["delay"] = uniform ? json(r.delay_min) : json(nullptr);
  if (!uniform) j["delay_min"] = r.delay_min, j["delay_max"] = r.delay_max;
  j["per_link_delays"] = r.per_link_delays;
  j["laplacian"] = {{"lambda2", spec.lambda2}, {"lambda_max", spec.lambda_max}, {"symmetric", spec.symmetric},
                    {"eigenvalues", spec.laplacian.size() <= 64 ? json(spec.laplacian) : json(nullptr)}};
  j["degree"] = {{"min", spec.degree_min}, {"max", spec.degree_max}, {"regular", spec.regular}};
  j["threshold"] = r.threshold;
  j["initial_disagreement"] = r.initial_disagreement;
  j["measured"] = {{"convergence_step", step_json(r.convergence_step)},
                   {"settling_step", step_json(r.settling_step)},
                   {"verdict", std::string(metrics::to_string(r.verdict))}};
  j["ignored"] = r.ignored;
  j["critical_gain"] = r.limit.gain ? json(*r.limit.gain) : json(nullptr);
  j["critical_gain_check"] = {{"resolved", r.limit.resolved}, {"method", r.limit.method},
                              {"rho_below", r.limit.below}, {"rho_above", r.limit.above}};
  if (r.neighbor) j["convexity_bound"] = r.convexity;
  if (r.constant) {  // the scene's gain: its settling prediction is the report's too
    j["predicted_settling_step"] = step_json(r.constant->settling ? r.constant->settling->step : std::nullopt);
    j["constant"] = gain_json(*r.constant);
  } else {
    j["adaptive"] = {{"at_max", gain_json(*r.at_max)}, {"at_min", gain_json(*r.at_min)}};
    j["predicted_settling_step"] = nullptr;
  }
  json best = radius_json(r.best.radius);
  best["gain"] = r.best.gain;
  best["predicted_steps"] = steps_json(r.best_predicted_steps);
  j["best_constant"] = best;
  if (r.map) {
    j["map"] = {{"csv", r.map->csv}};
    for (const auto& [extension, path] : r.map->figures) j["map"][extension] = path;
  }
  if (r.memory) j["memory"] = memory_json(*r.memory);
  if (r.memory && r.memory->partition) j["partition"] = partition_json(*r.memory->partition);
  return j;
}

}  // namespace vipro::app
