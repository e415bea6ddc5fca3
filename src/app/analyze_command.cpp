#include <algorithm>
#include <atomic>
#include <cmath>
#include <unistd.h>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "render_output.hpp"
#include "signals.hpp"
#include "vipro/analysis/spectrum.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/io/manifest.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/figure/draw.hpp"
#include "vipro/figure/stability_map.hpp"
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
  if (std::isnan(v)) return "not resolved";  // a ρ the method could not vouch for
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

// ρ on the map's cells: one row of gains per delay, each row a continuation along the gains
// (analysis::RadiusTracker), rows shared out to the cores (largest delay first); the numbers do
// not depend on the number of threads
std::vector<double> map_cells(const scene::Model& m, const analysis::Spectrum& spec, const Range& gain,
                              const Range& delay) {
  std::vector<double> rho(static_cast<std::size_t>(gain.count) * static_cast<std::size_t>(delay.count));
  std::atomic<int> next{0};
  auto work = [&] {
    for (int q; (q = next.fetch_add(1)) < delay.count;) {
      const int j = delay.count - 1 - q;
      const auto d = static_cast<std::int32_t>(std::lround(delay.at(j)));
      analysis::RadiusTracker tracker({&m.consensus.graph(), m.consensus.def().rule, d, {}}, spec);
      for (int i = 0; i < gain.count; ++i)
        rho[static_cast<std::size_t>(j) * static_cast<std::size_t>(gain.count) + static_cast<std::size_t>(i)] =
            tracker.at(gain.at(i)).rho;
    }
  };
  const unsigned threads = std::max(1u, std::min(std::thread::hardware_concurrency(), static_cast<unsigned>(delay.count)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return rho;
}

// own_signals: SIGINT/SIGTERM are the command's (not Python's), and exit at once until the writing
void write_map(const scene::Model& m, const analysis::Spectrum& spec, const Range& gain, const Range& delay,
               const fs::path& dir, bool own_signals) {
  const core::UpdateRule rule = m.consensus.def().rule;
  const std::vector<double> rho = map_cells(m, spec, gain, delay);
  std::string csv = "gain,delay,rho\n";
  for (int j = 0; j < delay.count; ++j)
    for (int i = 0; i < gain.count; ++i) {
      io::append_number(csv, gain.at(i));
      csv += ',' + std::to_string(std::lround(delay.at(j))) + ',';
      io::append_number(csv, rho[static_cast<std::size_t>(j) * static_cast<std::size_t>(gain.count) + static_cast<std::size_t>(i)]);
      csv += '\n';
    }
  const figure::Figure map = figure::stability_map(m.name, rule == core::UpdateRule::neighbor ? "neighbor model" : "full model",
                                                   {gain.lo, gain.hi, gain.count}, {delay.lo, delay.hi, delay.count}, rho);
  // from here a signal is a flag again (an exit at once would leave a temporary file), and the figure
  // goes first: it is drawn before any file is written, so a signal while it is drawn ends the
  // command with Stopped before stability.csv is replaced
  if (own_signals) catch_stop_signals();
  figure::write(map, dir / "stability", m.render.figure_formats, figure_page(m.render));
  io::write_file(dir / "stability.csv", csv);
}

// the measured run asks the stop check every 256 steps: from Python (analyze_json) it is the only
// way a Ctrl-C reaches a run of 10^9 steps
class StopBetweenSteps final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView& v) override {
    if (v.consensus.step() % 256 == 0) stop::throw_if_requested();
  }
};

// about a minute of Aberth sweeps on the modes' polynomials at this delay
constexpr std::int32_t max_analysed_delay = 20000;

// what analyze is doing, on one line of the terminal (nothing when stderr is not one)
class Stage {
 public:
  Stage() : on_(::isatty(STDERR_FILENO) != 0) {}
  ~Stage() { clear(); }
  void operator()(const std::string& what) {
    if (!on_) return;
    std::fprintf(stderr, "\r\033[Kanalyze: %s …", what.c_str());
    std::fflush(stderr);
  }
  void clear() {
    if (on_) std::fprintf(stderr, "\r\033[K"), std::fflush(stderr);
  }

 private:
  bool on_;
};

// the scene (physics and render off) and the --map axes, validated before anything runs
scene::Model analysis_model(const AnalyzeOptions& o, std::vector<Range>& maps) {
  std::vector<std::string> sets = o.overrides;
  sets.emplace_back("physics.enabled=false");
  sets.emplace_back("render.enabled=false");
  scene::Model m = o.scene.empty() ? scene::load_default(sets) : scene::load_file(o.scene, sets);
  for (std::size_t i = 0; i < o.maps.size(); ++i) maps.push_back(parse_map(o.maps[i], static_cast<int>(i) + 1));
  if (!maps.empty() && (maps.size() != 2 || maps[0].key == maps[1].key))
    throw InputError("--map", 0, 0, "a stability map needs both --map gain=LO:HI:N and --map delay=LO:HI:N");
  if (m.consensus.graph().topology() == core::Topology::disk)
    throw InputError(m.source, 0, 0,
                     "analyze models a fixed graph, and topology = \"disk\" has none (the radio decides who hears "
                     "whom at every step); run the scene, or analyse the graph the robots end on as a custom topology");
  if (m.consensus.order() == 2)
    throw InputError(m.source, 0, 0,
                     "analyze models the first-order laws, and protocol.law = \"second-order\" is outside it (a double "
                     "integrator's modes have a characteristic equation of their own); run the scene, or sweep it");
  if (m.consensus.agents() > 4000)
    throw InputError(m.source, 0, 0, "analyze works on graphs of up to 4000 agents (dense eigen-decompositions)");
  const std::int32_t depth = m.consensus.def().network.history_depth(m.consensus.delay());
  if (depth > max_analysed_delay)
    throw InputError(m.source, 0, 0,
                     "analyze works on delays of up to " + std::to_string(max_analysed_delay) + " steps (this scene: " +
                         std::to_string(depth) + "); each mode's polynomial has d + 1 roots, found in O(d²) a sweep");
  return m;
}

// what the linear analysis leaves out of the scene, in words
std::vector<std::string> ignored_by_analysis(const scene::Model& m) {
  const core::ConsensusDef& def = m.consensus.def();
  const core::NetworkDef& net = def.network;
  std::vector<std::string> out;
  if (def.gain.mode != core::GainMode::constant)
    out.push_back("the " + std::string(core::to_string(def.gain.mode)) +
                  " gain (not linear: analysed at the constant gains a = min and a = max)");
  if (net.loss_model != core::LossModel::none)
    out.push_back("message loss (" + describe_loss(m) + "): the analysis assumes every message arrives");
  if (net.jitter != core::Jitter::none)
    out.push_back("delay jitter (up to " + std::to_string(net.jitter_max) + " extra steps): analysed at the base delays");
  if (!net.schedule.empty())
    out.push_back("switching links (network.schedule): analysed on the union of every phase's links");
  if (def.protocol.saturated())
    out.push_back("the saturation (protocol.max_step, not linear): analysed without it");
  if (def.protocol.event_triggered())
    out.push_back("event-triggered sending (protocol.trigger): analysed as if every agent sent every step");
  if (def.protocol.led())
    out.push_back("the leader (protocol.leader): analysed as if it ran the law with the others");
  if (net.radio.on)
    out.push_back("the radio ([network.radio]): analysed as if every message were in reach");
  if (net.link_timeout >= 0)
    out.push_back("silent neighbours dropping out (network.link_timeout): analysed as if every neighbour always counted");
  return out;
}

}  // namespace

int analyze_command(const AnalyzeOptions& o) {
  if (!o.json_out) exit_on_stop_signals();  // it writes nothing until the end: SIGINT/SIGTERM end it at once,
                                            // exit 130 (not inside Python, whose Ctrl-C is its own)
  std::vector<Range> maps;
  const scene::Model m = analysis_model(o, maps);
  const fs::path dir = o.out.empty() ? fs::path("renders") / m.name : fs::path(o.out);
  // the map's files: refused before the work when something other than a regular file holds a name
  std::optional<io::FolderAdditions> additions;
  if (!maps.empty()) {
    std::vector<std::string> names = {"stability.csv"};
    for (figure::Format f : m.render.figure_formats) names.push_back(std::string("stability.") + figure::extension(f));
    additions.emplace(dir, std::move(names));
  }

  // the graph
  const core::Graph& g = m.consensus.graph();
  const core::UpdateRule rule = m.consensus.def().rule;
  const std::int32_t d = m.consensus.delay();
  const core::GainDef& gain = m.consensus.def().gain;
  const analysis::Spectrum spec = analysis::laplacian_spectrum(g);
  const analysis::LinearModel linear{&g, rule, d, m.consensus.def().network.link_delay};
  const bool per_link = !linear.link_delay.empty();
  const double tau = sim::threshold(m);
  const double d0 = m.consensus.initial_disagreement();
  Stage stage;
  stage("the run itself (" + std::to_string(m.steps) + " steps)");
  StopBetweenSteps stop_check;  // vipro.analyze's Ctrl-C (the command line ends at once)
  sim::StepObserver* observers[] = {&stop_check};
  const metrics::Summary measured = sim::run(m, observers);
  const std::vector<std::string> ignored = ignored_by_analysis(m);

  json j;
  j["scene"] = m.name;
  j["agents"] = m.consensus.agents();
  j["topology"] = m.topology_label;
  j["model"] = rule == core::UpdateRule::neighbor ? "neighbor" : "full";
  j["delay"] = d;
  j["per_link_delays"] = per_link;
  j["laplacian"] = {{"lambda2", spec.lambda2}, {"lambda_max", spec.lambda_max}, {"symmetric", spec.symmetric},
                    {"eigenvalues", spec.laplacian.size() <= 64 ? json(spec.laplacian) : json(nullptr)}};
  j["degree"] = {{"min", spec.degree_min}, {"max", spec.degree_max}, {"regular", spec.regular}};
  j["threshold"] = tau;
  j["initial_disagreement"] = d0;
  j["measured"] = {{"convergence_step", measured.convergence_step ? json(*measured.convergence_step) : json(nullptr)},
                   {"settling_step", measured.settling_step ? json(*measured.settling_step) : json(nullptr)},
                   {"verdict", std::string(metrics::to_string(measured.verdict))}};
  j["ignored"] = ignored;
  std::ostringstream txt;
  txt << m.name << ": " << describe_network(m) << "\n";
  txt << "  Laplacian   λ₂ = " << num(spec.lambda2) << ", λ_max = " << num(spec.lambda_max) << "; degrees "
      << num(spec.degree_min) << ".." << num(spec.degree_max) << (spec.regular ? " (regular)" : "") << "\n";

  // the limits: the neighbor law's convexity bound and stability limit, the full law's a*(d)
  const bool closed_form = rule == core::UpdateRule::full && spec.symmetric && !per_link;
  const double convexity = analysis::convexity_bound(g);
  const double search_upper = rule == core::UpdateRule::neighbor
                                  ? convexity
                                  : (closed_form ? analysis::critical_gain_full(spec.lambda_max, d) : convexity);
  stage("the best constant gain (80 gains, then a golden-section search)");
  const analysis::BestGain best = analysis::best_constant_gain(linear, spec, search_upper);
  stage("the stability limit (bisection on ρ = 1)");
  analysis::CriticalGain limit;
  if (closed_form) limit.gain = analysis::critical_gain_full(spec.lambda_max, d), limit.method = "closed form";
  else if (best.radius.rho < 1.0) limit = analysis::critical_gain(linear, spec, best.gain);
  else limit.resolved = !std::isnan(best.radius.rho);  // no stable gain to start from
  const std::optional<double>& critical = limit.gain;
  j["critical_gain"] = critical ? json(*critical) : json(nullptr);
  j["critical_gain_check"] = {{"resolved", limit.resolved}, {"method", limit.method},
                              {"rho_below", limit.below}, {"rho_above", limit.above}};
  if (rule == core::UpdateRule::neighbor) j["convexity_bound"] = convexity;
  const std::string model_name = rule == core::UpdateRule::neighbor ? "neighbor" : "full";
  if (critical)
    txt << "  stability   ρ < 1 for constant gains below a = " << num(*critical) << " (" << model_name
        << " model, this graph and " << (per_link ? "these link delays" : "delay") << ")"
        << (closed_form ? ": a*(d) = 2 sin(π/(2(2d+1)))/λ_max" : "") << "\n";
  else if (!limit.resolved)
    txt << "  stability   the limit is not resolved (" << limit.method
        << (limit.below > 0.0 ? "; ρ just below and above the crossing: " + num(limit.below) + ", " + num(limit.above) : "")
        << ")\n";
  else if (best.radius.rho >= 1.0)
    txt << "  stability   no constant gain up to " << num(search_upper) << " gives ρ < 1\n";
  else
    txt << "  stability   ρ < 1 for every constant gain up to 1000 times the best one\n";
  if (rule == core::UpdateRule::neighbor)
    txt << "  convexity   the update stays a convex combination for a <= 1/Δ_max = " << num(convexity) << "\n";

  auto report = [&](const char* label, double a, json& into, bool predict) {
    stage("ρ and the slowest mode at a = " + num(a));
    const analysis::Radius r = analysis::spectral_radius(linear, spec, a);
    const double steps = analysis::predicted_steps(r.rho, d0, tau);
    into = radius_json(r);
    into["gain"] = a;
    into["predicted_steps"] = steps_json(steps);
    txt << "  " << label << " a = " << num(a) << ": ρ = " << num(r.rho) << " (" << r.method << ")\n";
    const analysis::SlowestMode slow = analysis::slowest_mode(linear, a, spec);
    into["slowest_mode"] = slow.description;
    txt << "              slowest mode: " << slow.description << "\n";
    if (!predict) return;
    stage("the settling step from the initial state's modes");
    const analysis::SettlingPrediction p =
        analysis::predict_settling(linear, a, m.consensus.initial(), m.consensus.dimensions(), tau);
    into["predicted_settling_step"] = p.step ? json(*p.step) : json(nullptr);
    j["predicted_settling_step"] = into["predicted_settling_step"];
    txt << "              predicted settling step: "
        << (p.step ? std::to_string(*p.step) + " (the initial state in its " + std::to_string(p.modes) + " modes)"
                   : "none (" + p.note + ")")
        << "; from ρ alone " << (std::isfinite(steps) ? num(std::ceil(steps)) : "never") << "\n";
    if (p.step && !p.note.empty()) txt << "              WARNING: " << p.note << "\n";
    into["common_mode_growth"] = p.common_growth;
  };
  if (gain.mode == core::GainMode::constant) {
    json r;
    report("constant   ", gain.value, r, true);
    j["constant"] = r;
  } else {
    json lo, hi;
    report("adaptive, at", gain.max, hi, false);
    report("adaptive, at", gain.min, lo, false);
    j["adaptive"] = {{"at_max", hi}, {"at_min", lo}};
    j["predicted_settling_step"] = nullptr;
  }
  txt << "  measured    first-hit " << metrics::format_step(measured.convergence_step) << ", settled "
      << metrics::format_step(measured.settling_step) << ", verdict " << metrics::to_string(measured.verdict)
      << " (τ = " << num(tau) << ", δ(0) = " << num(d0) << ")\n";
  json bj = radius_json(best.radius);
  bj["gain"] = best.gain;
  bj["predicted_steps"] = steps_json(analysis::predicted_steps(best.radius.rho, d0, tau));
  txt << "  best const. a = " << num(best.gain) << ": ρ = " << num(best.radius.rho) << " (the smallest ρ for a <= "
      << num(search_upper) << ")\n";
  j["best_constant"] = bj;
  for (std::size_t i = 0; i < ignored.size(); ++i)
    txt << (i == 0 ? "  ignored     " : "              ") << ignored[i] << "\n";

  if (!maps.empty()) {
    const Range& gr = maps[0].key == "gain" ? maps[0] : maps[1];
    const Range& dr = maps[0].key == "delay" ? maps[0] : maps[1];
    stage("the stability map (" + std::to_string(dr.count) + " delays x " + std::to_string(gr.count) + " gains)");
    write_map(m, spec, gr, dr, dir, !o.json_out);
    additions->done();
    txt << "  map         " << (dir / "stability.csv").string() << ", " << figure_files(dir / "stability", m.render.figure_formats) << "\n";
    j["map"] = {{"csv", (dir / "stability.csv").string()}};
    for (figure::Format f : m.render.figure_formats)
      j["map"][figure::extension(f)] = (dir / (std::string("stability.") + figure::extension(f))).string();
  }
  stage.clear();
  if (o.json_out) *o.json_out = j.dump(2);
  else std::printf("%s", o.json ? (j.dump(2) + "\n").c_str() : txt.str().c_str());
  return ok;
}

}  // namespace vipro::app
