#include <algorithm>
#include <atomic>
#include <cmath>
#include <unistd.h>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "analyze_refusal.hpp"
#include "analyze_report.hpp"
#include "commands.hpp"
#include "render_output.hpp"
#include "signals.hpp"
#include "vipro/analysis/spectrum.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/distributed/refusal.hpp"
#include "vipro/io/manifest.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/figure/draw.hpp"
#include "vipro/figure/stability_map.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

struct Range {
  std::string key;  // "gain" or "delay"
  double lo = 0, hi = 0;
  int count = 0;
  std::string where;          // "--map[2] 'delay=0:80:9'", and the column of HI in it: what a refusal points at
  std::int64_t hi_column = 0;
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
  r.where = where, r.hi_column = static_cast<std::int64_t>(arg.find(':', eq)) + 2;
  return r;
}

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

// the scene (physics and render off) and the --map axes, validated before anything runs. With
// --ranks the memory budget is per rank (as in the split run), and a model the spectral analysis
// cannot take still gets its memory report
scene::Model analysis_model(const AnalyzeOptions& o, std::vector<Range>& maps) {
  std::vector<std::string> sets = o.overrides;
  sets.emplace_back("physics.enabled=false");
  sets.emplace_back("render.enabled=false");
  // it writes none of a run's files and never runs it: output_limit_gib is not asked, and
  // memory_limit_gib refuses only what analyze holds (scene::Purpose)
  constexpr scene::Purpose analysis = scene::Purpose::analysis;
  const int ranks = o.ranks.value_or(1);
  scene::Model m = o.scene.empty() ? scene::load_default(sets, analysis, ranks)
                                   : scene::load_file(o.scene, sets, analysis, ranks);
  for (std::size_t i = 0; i < o.maps.size(); ++i) maps.push_back(parse_map(o.maps[i], static_cast<int>(i) + 1));
  if (!maps.empty() && (maps.size() != 2 || maps[0].key == maps[1].key))
    throw InputError("--map", 0, 0, "a stability map needs both --map gain=LO:HI:N and --map delay=LO:HI:N");
  const AnalysisRefusal beyond = beyond_analysis(m);
  if (beyond.refused() && (!o.ranks || !maps.empty())) throw beyond.error(m);
  for (const Range& r : maps)  // the map's rows run at its delays, the largest the costliest
    if (r.key == "delay") {
      const std::string general = analysis::beyond_general_path(linear_model(m, static_cast<std::int32_t>(r.hi)));
      if (!general.empty()) throw InputError(r.where, 1, r.hi_column, general + " (at the map's largest delay)");
    }
  return m;
}

// What `mpirun -np R vipro run SCENE --no-render` refuses (R > 1), in the split run's own words:
// asked of the scene as that run loads it (analyze's model has the robots turned off, which are a
// reason to refuse). Frames are left out, as a split run is launched without them (the default
// scene renders, and a report that it does not fit for its frames alone would mislead); a scene
// that loads for analysis but not with its robots is refused too.
std::optional<std::string> split_refusal(const AnalyzeOptions& o, int ranks) {
  if (ranks <= 1) return std::nullopt;
  constexpr scene::Purpose analysis = scene::Purpose::analysis;  // the memory is reported, not refused
  std::vector<std::string> sets = o.overrides;
  sets.emplace_back("render.enabled=false");
  try {
    const scene::Model run = o.scene.empty() ? scene::load_default(sets, analysis, ranks)
                                             : scene::load_file(o.scene, sets, analysis, ranks);
    return distributed::refusal(run, ranks);
  } catch (const InputError& e) {
    return std::string(e.what());
  }
}

MemoryReport memory_report(const AnalyzeOptions& o, const scene::Model& m, std::string not_analysed,
                           std::optional<std::string> split_refused) {
  const bool disk = m.consensus.graph().topology() == core::Topology::disk;
  std::optional<PartitionReport> partition;
  if (*o.ranks > 1 && !disk && m.consensus.agents() >= *o.ranks) partition = partition_report(m, *o.ranks);
  return {.estimate = scene::memory_estimate(m, *o.ranks), .limit_gib = m.memory_limit_gib,
          .not_analysed = std::move(not_analysed), .disk = disk, .split_refused = std::move(split_refused),
          .partition = std::move(partition)};
}

}  // namespace

int analyze_command(const AnalyzeOptions& o) {
  if (!o.json_out) exit_on_stop_signals();  // it writes nothing until the end: SIGINT/SIGTERM end it at once,
                                            // exit 130 (not inside Python, whose Ctrl-C is its own)
  // the split run's model first, and gone before analyze's own is loaded: the peak is one model's
  const std::optional<std::string> split_refused = split_refusal(o, o.ranks.value_or(1));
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

  const AnalysisRefusal beyond = beyond_analysis(m);
  if (o.ranks && beyond.refused()) {  // the memory alone: the spectrum is beyond the analysis
    const MemoryReport memory = memory_report(o, m, beyond.why, split_refused);
    const std::string head = m.name + ": " + describe_network(m);
    if (o.json_out) *o.json_out = memory_only_json(m.name, memory).dump(2);
    else std::printf("%s", o.json ? (memory_only_json(m.name, memory).dump(2) + "\n").c_str() : memory_only_text(head, memory).c_str());
    return ok;
  }
  Stage stage;
  AnalyzeReport report = analyse(m, [&](const std::string& what) { stage(what); });
  if (o.ranks) report.memory = memory_report(o, m, "", split_refused);
  if (!maps.empty()) {
    const Range& gr = maps[0].key == "gain" ? maps[0] : maps[1];
    const Range& dr = maps[0].key == "delay" ? maps[0] : maps[1];
    stage("the stability map (" + std::to_string(dr.count) + " delays x " + std::to_string(gr.count) + " gains)");
    write_map(m, report.spectrum, gr, dr, dir, !o.json_out);
    additions->done();
    AnalyzeReport::MapFiles files{.csv = (dir / "stability.csv").string(), .figures = {},
                                  .listed = figure_files(dir / "stability", m.render.figure_formats)};
    for (figure::Format f : m.render.figure_formats)
      files.figures.emplace_back(figure::extension(f), (dir / (std::string("stability.") + figure::extension(f))).string());
    report.map = std::move(files);
  }
  stage.clear();
  if (o.json_out) *o.json_out = report_json(report).dump(2);
  else std::printf("%s", o.json ? (report_json(report).dump(2) + "\n").c_str() : report_text(report).c_str());
  return ok;
}

}  // namespace vipro::app
