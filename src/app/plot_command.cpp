// vipro plot: figures from files already written. A sweep's CSV (or its summary): a column
// against a varied key, grouped by another (sweep_plot.hpp). A run's folder:
// its figures redrawn from states.csv, robots.csv, network.csv and metrics.json (run_files.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "commands.hpp"
#include "csv_file.hpp"
#include "render_output.hpp"
#include "run_files.hpp"
#include "signals.hpp"
#include "sweep_plot.hpp"
#include "vipro/figure/sweep_figure.hpp"
#include "vipro/io/files.hpp"
#include "vipro/io/manifest.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

Table read_table(const fs::path& file) {
  CsvFile csv(file);
  Table t{csv.file(), csv.header(), {}, {}};
  while (csv.next()) {
    t.rows.push_back(csv.fields());
    t.lines.push_back(csv.line());
  }
  if (t.rows.empty()) throw InputError(t.file, 2, 1, "no rows under the header");
  return t;
}

figure::Page page_of(const PlotOptions& o, figure::Page page = {}) {
  if (!o.size.empty()) {
    if (o.size.size() != 2 || !(o.size[0] >= 1 && o.size[0] <= 40 && o.size[1] >= 1 && o.size[1] <= 40))
      throw InputError("--size", 0, 0, "expected WIDTH HEIGHT in inches, each from 1 to 40");
    page.width_in = o.size[0], page.height_in = o.size[1];
  }
  if (o.dpi) {
    if (!(*o.dpi >= 30 && *o.dpi <= 1200)) throw InputError("--dpi", 0, 0, "expected 30 to 1200 pixels per inch");
    page.dpi = *o.dpi;
  }
  return page;
}

// the files of one figure in each format: STEM.png, STEM.svg, ...
std::vector<std::string> figure_names(const std::string& stem, const std::vector<figure::Format>& formats) {
  std::vector<std::string> names;
  for (figure::Format f : formats) names.push_back(stem + "." + figure::extension(f));
  return names;
}

int plot_sweep(const PlotOptions& o) {
  const Table t = read_table(o.source);
  const figure::SweepPlot plot = sweep_plot(t, o);
  const figure::Page page = page_of(o);
  const std::vector<figure::Format> formats = figure_formats(o.formats, {figure::Format::png, figure::Format::svg});
  // default: beside the CSV, named for what it plots (sweep.first_hit.png)
  const fs::path stem = !o.out.empty() ? fs::path(o.out) : fs::path(fs::path(o.source).replace_extension("").string() + "." + o.y);
  if (stem.filename().empty() || fs::is_directory(stem))
    throw InputError("--out", 0, 0, stem.string() + " is a folder; --out names the figures' stem (as in " +
                                        (stem / o.y).lexically_normal().string() + ", for " + o.y + ".png)");
  io::refuse_unless_regular(stem);  // --out /dev/null: not a name to write beside
  io::FolderAdditions additions(stem.parent_path().empty() ? fs::path(".") : stem.parent_path(),
                                figure_names(stem.filename().string(), formats));
  figure::write(figure::sweep_figure(plot, figure::Style{}), stem, formats, page);
  additions.done();
  if (!o.quiet) std::printf("wrote %s\n", figure_files(stem, formats).c_str());
  return ok;
}

int plot_run(const PlotOptions& o) {
  const fs::path dir(o.source);
  const std::pair<const char*, const std::string*> sweep_only[] = {{"--x", &o.x}, {"--y", &o.y}, {"--group", &o.group}};
  for (const auto& [option, value] : sweep_only)
    if (!value->empty()) throw InputError(option, 0, 0, std::string(option) + " is for a sweep's CSV; " + dir.string() + " is a run's folder");
  const RunFiles files = read_run_files(dir, o.scene);
  const figure::Series& series = files.series;
  // the scene's look and figure keys, then the options over them
  const render::RenderDef def = files.render.value_or(render::RenderDef{});
  figure::Page base = page_of(o, figure_page(def));
  const std::vector<figure::Format> formats = figure_formats(o.formats, def.figure_formats);
  const figure::Style style = figure_style(def);
  const fs::path out = o.out.empty() ? dir : fs::path(o.out);
  std::vector<figure::Kind> kinds = figure::kinds_of(series);
  if (!o.figures.empty()) {
    std::vector<figure::Kind> chosen;
    for (const std::string& name : o.figures) {
      const auto at = std::find_if(kinds.begin(), kinds.end(), [&](figure::Kind k) { return name == figure::name(k); });
      if (at == kinds.end()) {
        std::string names;
        for (figure::Kind k : kinds) names += (names.empty() ? "" : ", ") + std::string(figure::name(k));
        throw InputError("--figure", 0, 0, "'" + name + "': this run has the figures " + names);
      }
      chosen.push_back(*at);
    }
    kinds = chosen;
  }
  std::string written;
  std::vector<std::string> names;
  for (figure::Kind k : kinds)
    for (std::string& n : figure_names(std::string(figure::name(k)), formats)) names.push_back(std::move(n));
  io::FolderAdditions additions(out, std::move(names));  // a run's folder: listed in its manifest
  std::vector<figure::Output> figures;
  for (figure::Kind k : kinds) {
    figures.push_back({figure::run_figure(k, series, style), out / figure::name(k)});
    written += (written.empty() ? "" : ", ") + std::string(figure::name(k));
  }
  figure::write(figures, formats, base);
  additions.done();
  if (!o.quiet) {
    if (!files.note.empty()) std::fprintf(stderr, "%s\n", files.note.c_str());
    std::string exts;
    for (figure::Format f : formats) exts += (exts.empty() ? "" : ", ") + std::string(figure::extension(f));
    std::printf("wrote %s (%s) in %s\n", written.c_str(), exts.c_str(), out.string().c_str());
  }
  return ok;
}

}  // namespace

int plot_command(const PlotOptions& o) {
  exit_on_stop_signals();  // the figures are drawn in memory and written at the end: Ctrl-C leaves the files as they were
  std::error_code ec;
  const auto status = fs::status(o.source, ec);
  if (fs::is_directory(status)) return plot_run(o);
  if (!fs::exists(status)) throw InputError(o.source, 0, 0, "no such file or folder");
  if (!fs::is_regular_file(status)) throw InputError(o.source, 0, 0, "is not a regular file, expected a sweep's CSV or a run's folder");
  return plot_sweep(o);
}

}  // namespace vipro::app
