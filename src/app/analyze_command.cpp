#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "signals.hpp"
#include "vipro/analysis/spectrum.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/render/compose.hpp"
#include "vipro/render/encode.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::app {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

struct Range {
  std::string key;  // "gain" or "delay"
  double lo = 0, hi = 0;
  int count = 0;
  double at(int i) const { return count == 1 ? lo : lo + (hi - lo) * i / (count - 1); }
};

Range parse_map(const std::string& arg, int index) {
  const std::string where = "--map[" + std::to_string(index) + "] '" + arg + "'";
  const auto eq = arg.find('=');
  Range r;
  r.key = arg.substr(0, eq);
  if (eq == std::string::npos || (r.key != "gain" && r.key != "delay"))
    throw InputError(where, 1, 1, "expected gain=LO:HI:N or delay=LO:HI:N");
  double lo = 0, hi = 0;
  int n = 0;
  char tail = 0;
  if (std::sscanf(arg.c_str() + eq + 1, "%lf:%lf:%d%c", &lo, &hi, &n, &tail) != 3 || !std::isfinite(lo) ||
      !std::isfinite(hi) || n < 1 || n > 2000 || hi < lo)
    throw InputError(where, 1, static_cast<std::int64_t>(eq) + 2, "expected LO:HI:N with LO <= HI and 1 <= N <= 2000");
  if (r.key == "gain" && lo <= 0) throw InputError(where, 1, static_cast<std::int64_t>(eq) + 2, "gains must be > 0");
  if (r.key == "delay" && (lo < 0 || hi > 10000 || lo != std::floor(lo) || hi != std::floor(hi)))
    throw InputError(where, 1, static_cast<std::int64_t>(eq) + 2, "delays must be whole numbers in 0..10000");
  r.lo = lo, r.hi = hi, r.count = n;
  return r;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

json radius_json(const analysis::Radius& r) {
  return {{"rho", r.rho}, {"root", {r.root.real(), r.root.imag()}}, {"slowest_mode_laplacian", r.mode_laplacian},
          {"period", r.period}, {"method", r.method}, {"accuracy", r.accuracy}};
}

json steps_json(double s) { return std::isfinite(s) ? json(std::ceil(s)) : json(nullptr); }

void write_map(const scene::Model& m, const analysis::Spectrum& spec, const Range& gain, const Range& delay,
               const fs::path& dir) {
  const core::UpdateRule rule = m.consensus.def().rule;
  std::vector<double> rho(static_cast<std::size_t>(gain.count) * static_cast<std::size_t>(delay.count));
  std::string csv = "gain,delay,rho\n";
  for (int j = 0; j < delay.count; ++j)
    for (int i = 0; i < gain.count; ++i) {
      const double a = gain.at(i);
      const auto d = static_cast<std::int32_t>(std::lround(delay.at(j)));
      const double r = analysis::spectral_radius(m.consensus.graph(), spec, rule, a, d).rho;
      rho[static_cast<std::size_t>(j) * static_cast<std::size_t>(gain.count) + static_cast<std::size_t>(i)] = r;
      io::append_number(csv, a);
      csv += ',' + std::to_string(d) + ',';
      io::append_number(csv, r);
      csv += '\n';
    }
  io::write_file(dir / "stability.csv", csv);

  // heat map: ρ < 1 blue (darker: faster), ρ >= 1 red; the ρ = 1 contour in black
  render::Font font("");
  render::GlCanvas canvas(render::Antialiasing::shader, 4, font);
  render::DrawList d(&font);
  constexpr int w = 1000, h = 700;
  render::Series axes_only;
  render::Axes a;
  a.left = 90, a.right = w - 40, a.top = 60, a.bottom = h - 70;
  a.x_lo = gain.lo - (gain.count > 1 ? (gain.hi - gain.lo) / (gain.count - 1) / 2 : 0.5 * gain.lo);
  a.x_hi = gain.hi + (gain.count > 1 ? (gain.hi - gain.lo) / (gain.count - 1) / 2 : 0.5 * gain.lo);
  a.y_lo = delay.lo - (delay.count > 1 ? (delay.hi - delay.lo) / (delay.count - 1) / 2 : 0.5);
  a.y_hi = delay.hi + (delay.count > 1 ? (delay.hi - delay.lo) / (delay.count - 1) / 2 : 0.5);
  const float cw = (a.right - a.left) / static_cast<float>(gain.count), ch = (a.bottom - a.top) / static_cast<float>(delay.count);
  auto cell = [&](int i, int j) { return rho[static_cast<std::size_t>(j) * static_cast<std::size_t>(gain.count) + static_cast<std::size_t>(i)]; };
  for (int j = 0; j < delay.count; ++j)
    for (int i = 0; i < gain.count; ++i) {
      const double r = cell(i, j);
      render::Rgba c;
      // log scale of |1 - ρ| from 1e-4 (pale) to 1 (deep): slow and fast decay both stay visible
      const float t = static_cast<float>(std::clamp((std::log10(std::max(std::fabs(1.0 - r), 1e-12)) + 4.0) / 4.0, 0.0, 1.0));
      if (r < 1.0)
        c = {1.0f - 0.85f * t, 1.0f - 0.55f * t, 1.0f, 1.0f};
      else
        c = {1.0f, 0.85f - 0.6f * t, 0.8f - 0.6f * t, 1.0f};
      d.rect(a.left + (static_cast<float>(i) + 0.5f) * cw, a.bottom - (static_cast<float>(j) + 0.5f) * ch, cw / 2 + 0.5f,
             ch / 2 + 0.5f, 0, c);
    }
  for (int j = 0; j < delay.count; ++j)
    for (int i = 0; i < gain.count; ++i) {
      const bool s = cell(i, j) < 1.0;
      const float x = a.left + static_cast<float>(i) * cw, y = a.bottom - static_cast<float>(j) * ch;
      if (i + 1 < gain.count && (cell(i + 1, j) < 1.0) != s) d.line(x + cw, y, x + cw, y - ch, 2.5f, {0, 0, 0, 1});
      if (j + 1 < delay.count && (cell(i, j + 1) < 1.0) != s) d.line(x, y - ch, x + cw, y - ch, 2.5f, {0, 0, 0, 1});
    }
  // axes over the cells
  for (double t : render::nice_ticks(a.x_lo, a.x_hi, 8)) {
    d.line(a.px(t), a.bottom, a.px(t), a.bottom + 5, 1.2f, {0.15f, 0.15f, 0.15f, 1});
    d.text(a.px(t), a.bottom + 20, num(t), 13, {0.15f, 0.15f, 0.15f, 1}, 0.5f);
  }
  for (double t : render::nice_ticks(a.y_lo, a.y_hi, 8)) {
    d.line(a.left - 5, a.py(t), a.left, a.py(t), 1.2f, {0.15f, 0.15f, 0.15f, 1});
    d.text(a.left - 8, a.py(t) + 4.5f, num(t), 13, {0.15f, 0.15f, 0.15f, 1}, 1.0f);
  }
  d.text((a.left + a.right) / 2, a.bottom + 45, "constant gain a", 14, {0.15f, 0.15f, 0.15f, 1}, 0.5f);
  d.text(a.left, a.top - 12, "delay d (steps)", 14, {0.15f, 0.15f, 0.15f, 1});
  d.text((a.left + a.right) / 2, 30,
         m.name + ": spectral radius ρ (" + std::string(rule == core::UpdateRule::neighbor ? "neighbor" : "full") +
             " model): blue converges, red diverges, deeper = faster (log |1 - ρ|), black: ρ = 1",
         16, {0.15f, 0.15f, 0.15f, 1}, 0.5f);
  canvas.draw(d, w, h, {1, 1, 1});
  render::Image img{w, h, {}};
  canvas.read_rgb(img.rgb);
  render::write_png(dir / "stability.png", img);
}

// the scene (physics and render off) and the --map axes, validated before anything runs
scene::Model analysis_model(const AnalyzeOptions& o, std::vector<Range>& maps) {
  std::vector<std::string> sets = o.overrides;
  sets.emplace_back("physics.enabled=false");
  sets.emplace_back("render.enabled=false");
  scene::Model m = o.scene.empty() ? scene::load_default(sets) : scene::load_file(o.scene, sets);
  for (std::size_t i = 0; i < o.maps.size(); ++i) maps.push_back(parse_map(o.maps[i], static_cast<int>(i) + 1));
  if (!maps.empty() && (maps.size() != 2 || maps[0].key == maps[1].key))
    throw InputError("--map", 0, 0, "a stability map needs both --map gain=LO:HI:N and --map delay=LO:HI:N");
  if (m.consensus.agents() > 4000)
    throw InputError(m.source, 0, 0, "analyze works on graphs of up to 4000 agents (dense eigen-decompositions)");
  return m;
}

}  // namespace

int analyze_command(const AnalyzeOptions& o) {
  exit_on_stop_signals();  // it writes nothing until the end: SIGINT/SIGTERM end it at once, exit 130
  std::vector<Range> maps;
  const scene::Model m = analysis_model(o, maps);
  const fs::path dir = o.out.empty() ? fs::path("renders") / m.name : fs::path(o.out);

  // the graph
  const core::Graph& g = m.consensus.graph();
  const core::UpdateRule rule = m.consensus.def().rule;
  const std::int32_t d = m.consensus.delay();
  const core::GainDef& gain = m.consensus.def().gain;
  const analysis::Spectrum spec = analysis::laplacian_spectrum(g);
  const double tau = sim::threshold(m);
  const double d0 = m.consensus.initial_disagreement();
  const metrics::Summary measured = sim::run(m);

  json j;
  j["scene"] = m.name;
  j["agents"] = m.consensus.agents();
  j["topology"] = m.topology_label;
  j["model"] = rule == core::UpdateRule::neighbor ? "neighbor" : "full";
  j["delay"] = d;
  j["laplacian"] = {{"lambda2", spec.lambda2}, {"lambda_max", spec.lambda_max}, {"symmetric", spec.symmetric},
                    {"eigenvalues", spec.laplacian.size() <= 64 ? json(spec.laplacian) : json(nullptr)}};
  j["degree"] = {{"min", spec.degree_min}, {"max", spec.degree_max}, {"regular", spec.regular}};
  j["threshold"] = tau;
  j["initial_disagreement"] = d0;
  j["measured"] = {{"convergence_step", measured.convergence_step ? json(*measured.convergence_step) : json(nullptr)},
                   {"settling_step", measured.settling_step ? json(*measured.settling_step) : json(nullptr)}};
  const double upper = rule == core::UpdateRule::neighbor ? analysis::convexity_bound(g)
                                                         : analysis::critical_gain_full(spec.lambda_max, d);
  if (rule == core::UpdateRule::neighbor)
    j["convexity_bound"] = upper;
  else
    j["critical_gain"] = upper;
  std::ostringstream txt;
  txt << m.name << ": " << describe_network(m) << "\n";
  txt << "  Laplacian   λ₂ = " << num(spec.lambda2) << ", λ_max = " << num(spec.lambda_max) << "; degrees "
      << num(spec.degree_min) << ".." << num(spec.degree_max) << (spec.regular ? " (regular)" : "") << "\n";
  if (rule == core::UpdateRule::neighbor)
    txt << "  convexity   the update stays a convex combination for a <= 1/Δ_max = " << num(upper) << "\n";
  else
    txt << "  critical    the full model diverges above a*(d) = 2 sin(π/(2(2d+1)))/λ_max = " << num(upper) << "\n";
  auto report = [&](const char* label, double a, const analysis::Radius& r, json& into) {
    const double steps = analysis::predicted_steps(r.rho, d0, tau);
    into = radius_json(r);
    into["gain"] = a;
    into["predicted_steps"] = steps_json(steps);
    txt << "  " << label << " a = " << num(a) << ": ρ = " << num(r.rho) << " (" << r.method;
    if (r.period > 0) txt << "; slowest mode λ = " << num(r.mode_laplacian) << ", period " << num(r.period) << " steps";
    txt << "), predicted steps to δ <= τ: " << (std::isfinite(steps) ? num(std::ceil(steps)) : "never") << "\n";
  };
  if (gain.mode == core::GainMode::constant) {
    json r;
    report("constant   ", gain.value, analysis::spectral_radius(g, spec, rule, gain.value, d), r);
    j["constant"] = r;
  } else {
    json lo, hi;
    report("adaptive, at", gain.max, analysis::spectral_radius(g, spec, rule, gain.max, d), hi);
    report("adaptive, at", gain.min, analysis::spectral_radius(g, spec, rule, gain.min, d), lo);
    j["adaptive"] = {{"at_max", hi}, {"at_min", lo}};
  }
  txt << "  measured    first-hit " << metrics::format_step(measured.convergence_step) << ", settled "
      << metrics::format_step(measured.settling_step) << " (τ = " << num(tau) << ", δ(0) = " << num(d0) << ")\n";
  const analysis::BestGain best = analysis::best_constant_gain(g, spec, rule, d, upper);
  json bj;
  report("best const.", best.gain, best.radius, bj);
  j["best_constant"] = bj;

  if (!maps.empty()) {
    const Range& gr = maps[0].key == "gain" ? maps[0] : maps[1];
    const Range& dr = maps[0].key == "delay" ? maps[0] : maps[1];
    io::ensure_directory(dir);
    write_map(m, spec, gr, dr, dir);
    txt << "  map         " << (dir / "stability.csv").string() << ", " << (dir / "stability.png").string() << "\n";
    j["map"] = {{"csv", (dir / "stability.csv").string()}, {"png", (dir / "stability.png").string()}};
  }
  std::printf("%s", o.json ? (j.dump(2) + "\n").c_str() : txt.str().c_str());
  return ok;
}

}  // namespace vipro::app
