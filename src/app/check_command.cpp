#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "render_output.hpp"
#include "signals.hpp"
#include "vipro/io/files.hpp"
#include "vipro/io/manifest.hpp"
#include "vipro/sim/series_recorder.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::app {

namespace {

struct Row {
  std::vector<std::string> cells;
  bool pass = true;
  std::vector<metrics::Check> failures;
};

void print_table(const std::vector<std::string>& header, const std::vector<Row>& rows) {
  std::vector<std::size_t> width(header.size());
  // display width: count UTF-8 code points, not bytes
  auto cols = [](const std::string& s) {
    return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) {
      return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    }));
  };
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = cols(header[c]);
  for (const Row& r : rows)
    for (std::size_t c = 0; c < r.cells.size(); ++c) width[c] = std::max(width[c], cols(r.cells[c]));
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      out += cells[c];
      if (c + 1 < cells.size()) out += std::string(width[c] - cols(cells[c]) + 2, ' ');
    }
    std::printf("%s\n", out.c_str());
  };
  line(header);
  for (const Row& r : rows) line(r.cells);
}

}  // namespace

int check_command(const CheckOptions& o) {
  exit_on_stop_signals();  // it writes nothing until its figures: SIGINT/SIGTERM end it at once, exit 130
  // setup: load and validate every scene before running any
  const auto files = scene::collect_scene_files(o.paths);
  const std::vector<figure::Format> formats = figure_formats(o.formats, {figure::Format::png, figure::Format::svg});
  std::vector<scene::Model> models;
  models.reserve(files.size());
  for (const auto& f : files)  // it writes none of a run's files: output_limit_gib is not asked (scene::Purpose)
    models.push_back(scene::load_file(f, o.overrides, scene::Purpose::no_files));

  std::vector<Row> rows;
  std::vector<figure::Series> series;
  int passed = 0, failed_count = 0, unchecked_count = 0;
  for (const scene::Model& m : models) {
    sim::SeriesRecorder recorder(m, m.name);
    std::vector<sim::StepObserver*> observers;
    if (!o.figures.empty()) observers.push_back(&recorder);
    const metrics::Summary s = sim::run(m, observers);
    if (!o.figures.empty()) series.push_back(recorder.series());
    const metrics::Judgement judged = metrics::judge(m.expect, s);
    const auto& checks = judged.checks;
    Row r;
    for (const auto& c : checks)
      if (!c.pass) r.failures.push_back(c);
    r.pass = judged.pass;
    const std::string run_verdict(metrics::to_string(s.verdict));
    // a scene whose expectations could not all be checked (physics off) neither passes nor fails
    const std::string result = checks.empty() ? (r.pass ? "no expectations" : "FAIL (" + run_verdict + ")")
                               : judged.failed ? "FAIL"
                               : r.pass        ? "pass"
                                               : "not checked";
    if (judged.failed_unexpectedly)
      r.failures.push_back({"verdict", "a run that is neither unstable nor diverged", "verdict " + run_verdict, false});
    r.cells = {m.name,
               describe_delay(m) + (describe_loss(m).empty() ? "" : ", " + describe_loss(m)),
               describe_gain(m),
               s.diverged ? "diverged@" + metrics::format_step(s.divergence_step)
                          : metrics::format_step(s.convergence_step),
               metrics::format_step(s.settling_step),
               run_verdict,
               s.physics ? std::string(metrics::to_string(s.physics->verdict)) : "-",  // where the robots ended
               m.expect.claim.empty() ? "-" : m.expect.claim,
               result};
    (r.pass ? passed : judged.failed ? failed_count : unchecked_count)++;
    rows.push_back(std::move(r));
  }
  if (!o.quiet) print_table({"scenario", "delay", "gain", "first-hit", "settled", "verdict", "robots", "claim", "result"}, rows);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const metrics::Check& c : rows[i].failures)
      if (c.checked)
        std::fprintf(stderr, "%s: expected %s, found %s\n", files[i].c_str(), c.expected.c_str(), c.actual.c_str());
      else
        std::fprintf(stderr, "%s: %s %s\n", files[i].c_str(), c.expected.c_str(), c.actual.c_str());
  if (!o.figures.empty()) {
    // all runs side by side, laid out for their number; from here a signal is a flag again (an exit
    // at once would leave a temporary file), asked before each drawing (figure::write)
    catch_stop_signals();
    std::vector<std::string> names;
    for (figure::Format f : formats) names.push_back(std::string("check.") + figure::extension(f));
    io::FolderAdditions additions(o.figures, std::move(names));
    figure::Page page;
    const figure::Figure fig = figure::check_figure(series, figure::Style{}, page);
    const std::filesystem::path out = std::filesystem::path(o.figures) / "check";
    figure::write(fig, out, formats, page);
    additions.done();
    if (!o.quiet) std::printf("wrote %s\n", figure_files(out, formats).c_str());
  }
  std::printf("%zu scenes: %d passed, %d failed%s\n", rows.size(), passed, failed_count,
              unchecked_count ? (", " + std::to_string(unchecked_count) + " not checked").c_str() : "");
  return failed_count == 0 && unchecked_count == 0 ? ok : failed;
}

}  // namespace vipro::app
