#include "sweep_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>

#include "sweep/record.hpp"
#include "sweep/summary.hpp"
#include "vipro/scene/error.hpp"
#include "vipro/scene/printable.hpp"

namespace vipro::app {

namespace {

// a field as a number: true/false as 1/0, "" as missing (NaN), a word NaN
double value_of(const std::string& field) {
  if (field == "true") return 1.0;
  if (field == "false") return 0.0;
  if (field.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  return end && *end == '\0' ? v : NAN;
}

// A control byte (what vipro/scene/printable.hpp escapes: C0 but the tab, DEL, C1) in a plotted
// field: vipro writes none there, and such a field would become a word, drawn raw into a legend or
// an axis (an SVG may not hold it at all). Refused at its line and column, the field quoted
// escaped, as the CSV reader refuses "2\0junk" as a number (csv_file.cpp).
void refuse_control_bytes(const Table& t, std::initializer_list<std::size_t> columns) {
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c : columns) {
      const std::string& f = t.rows[r][c];
      const std::string shown = printable(f);
      if (shown.size() == f.size()) continue;  // printable only ever adds, to escape
      throw InputError(t.file, r < t.lines.size() ? t.lines[r] : 0, static_cast<std::int64_t>(c) + 1,
                       "'" + t.header[c] + "': the field '" + shown.substr(0, 80) +
                           "' holds a control byte (no CSV vipro writes has one there)");
    }
}

bool numeric(const Table& t, std::size_t column) {
  for (const auto& r : t.rows)
    if (!r[column].empty() && std::isnan(value_of(r[column]))) return false;
  return true;
}

bool boolean(const Table& t, std::size_t column) {
  bool any = false;
  for (const auto& r : t.rows) {
    if (r[column].empty()) continue;
    if (r[column] != "true" && r[column] != "false") return false;
    any = true;
  }
  return any;
}

// a summary CSV names its percentiles: first_hit_median, first_hit_p10, first_hit_p90
bool summary_column(const Table& t, const std::string& y) {
  return std::find(t.header.begin(), t.header.end(), y + "_median") != t.header.end() &&
         std::find(t.header.begin(), t.header.end(), y + "_p10") != t.header.end();
}

// a column's axis label from the sweep CSV's table: its name and unit; a count says so, and a
// fraction of what
std::string column_label(const std::string& name, bool from_summary, bool fraction) {
  if (fraction) return name + " (fraction of runs)";
  if (from_summary) return sweep::axis_label(name, true);
  const io::OutputDoc doc = sweep::csv_doc();
  const io::FieldDoc* f = io::find_field(doc, name);
  if (!f) return name;  // a varied key: the key is its name
  if (f->unit.empty() && (f->type == io::FieldType::integer)) return name + " (count)";
  return io::axis_label(*f);
}

// "n = 10 runs a point", or their range and, for a few points, each one's
std::string runs_note(const std::vector<figure::SweepGroup>& groups, bool from_summary) {
  if (from_summary) return "";
  std::size_t lo = SIZE_MAX, hi = 0, points = 0;
  std::string each;
  for (const auto& g : groups)
    for (std::size_t n : g.n) {
      lo = std::min(lo, n), hi = std::max(hi, n), ++points;
      each += (each.empty() ? "" : ", ") + std::to_string(n);
    }
  if (points == 0) return "";
  if (lo == hi) return "n = " + std::to_string(lo) + (lo == 1 ? " run" : " runs") + " a point";
  if (points <= 12) return "n (runs a point) = " + each;
  return "n = " + std::to_string(lo) + " to " + std::to_string(hi) + " runs a point";
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

void join_note(std::string& note, const std::string& more) {
  if (!more.empty()) note += (note.empty() ? "" : "; ") + more;
}

}  // namespace

std::size_t Table::column(const std::string& name, const char* option) const {
  const auto at = std::find(header.begin(), header.end(), name);
  if (at != header.end()) return static_cast<std::size_t>(at - header.begin());
  std::string names;
  for (const std::string& h : header) names += (names.empty() ? "" : ", ") + h;
  throw InputError(option, 0, 0, "'" + name + "' is not a column of " + file + " (its columns: " + names + ")");
}

figure::SweepPlot sweep_plot(const Table& t, const PlotOptions& o) {
  if (o.x.empty()) throw InputError("--x", 0, 0, "plotting a sweep needs --x KEY (a varied key, a column of " + t.file + ")");
  if (o.y.empty()) throw InputError("--y", 0, 0, "plotting a sweep needs --y COLUMN (first_hit, settled, converged, ...)");
  const std::size_t xc = t.column(o.x, "--x");
  const bool from_summary = summary_column(t, o.y);
  const std::size_t yc = from_summary ? t.column(o.y + "_median", "--y") : t.column(o.y, "--y");
  const std::size_t lo_c = from_summary ? t.column(o.y + "_p10", "--y") : yc, hi_c = from_summary ? t.column(o.y + "_p90", "--y") : yc;
  const bool grouped = !o.group.empty();
  const std::size_t gc = grouped ? t.column(o.group, "--group") : 0;
  refuse_control_bytes(t, {xc, yc, lo_c, hi_c, gc});
  const bool words = !numeric(t, yc);             // verdict, physical_verdict: a fraction per word
  const bool fraction = !words && !from_summary && boolean(t, yc);  // true/false: the fraction true
  if (words && o.log_y) throw InputError("--log-y", 0, 0, "'" + o.y + "' holds words: it is plotted as fractions, on a linear axis");
  figure::SweepPlot plot;
  plot.x.label = column_label(o.x, false, false), plot.y.label = words ? "fraction of runs" : column_label(o.y, from_summary, fraction);
  plot.x.log = o.log_x, plot.y.log = o.log_y;
  if (fraction) plot.line_label = "fraction true";
  // x: numbers, or names placed 0, 1, 2, ... in order of appearance
  const bool x_numeric = numeric(t, xc);
  if (!x_numeric && o.log_x) throw InputError("--log-x", 0, 0, "'" + o.x + "' holds words: it has no log scale");
  std::vector<std::string> categories;
  auto x_of = [&](const std::string& f) {
    if (x_numeric) return value_of(f);
    auto at = std::find(categories.begin(), categories.end(), f);
    if (at == categories.end()) at = categories.insert(categories.end(), f);
    return static_cast<double>(at - categories.begin());
  };
  // rows by group, then by x: the fields behind each point; a column of words is a group per word
  std::vector<std::string> group_order, word_order;
  std::size_t missing = 0;
  std::map<std::string, std::map<double, std::vector<std::size_t>>> cells;  // row indices
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const std::string g = grouped ? r[gc] : "";
    if (std::find(group_order.begin(), group_order.end(), g) == group_order.end()) group_order.push_back(g);
    if (words && !r[yc].empty() && std::find(word_order.begin(), word_order.end(), r[yc]) == word_order.end())
      word_order.push_back(r[yc]);
    const double x = x_of(r[xc]);
    if (std::isnan(x)) continue;
    cells[g][x].push_back(i);
  }
  bool zero_medians = false;  // a median of 0 where the mean is not: the mean is drawn too
  double total = 0.0;
  std::size_t above_zero = 0, counted = 0;
  for (const std::string& g : group_order) {
    const std::string group_label = grouped ? o.group + " = " + g : "";
    if (words) {  // the fraction of the runs behind each point holding each word
      for (const std::string& w : word_order) {
        figure::SweepGroup sg;
        sg.label = (group_label.empty() ? "" : group_label + ": ") + w;
        for (const auto& [x, rows] : cells[g]) {
          std::size_t with = 0, valued = 0;
          for (std::size_t i : rows) {
            if (t.rows[i][yc].empty()) continue;
            ++valued, with += t.rows[i][yc] == w;
          }
          if (valued == 0) continue;
          const double f = static_cast<double>(with) / static_cast<double>(valued);
          sg.x.push_back(x), sg.median.push_back(f), sg.p10.push_back(f), sg.p90.push_back(f), sg.n.push_back(valued);
        }
        plot.groups.push_back(std::move(sg));
      }
      continue;
    }
    figure::SweepGroup sg;
    sg.label = group_label;
    for (const auto& [x, rows] : cells[g]) {
      std::vector<double> v, lo, hi;
      for (std::size_t i : rows) {
        const auto& r = t.rows[i];
        const double y = value_of(r[yc]);
        if (!std::isnan(y)) v.push_back(y), lo.push_back(value_of(r[lo_c])), hi.push_back(value_of(r[hi_c]));
      }
      if (v.empty()) continue;  // no run of this point reached it (first_hit of runs that never agreed)
      sg.x.push_back(x);
      sg.n.push_back(v.size());
      if (from_summary) {  // one row a point, its percentiles already taken
        sg.median.push_back(v.front()), sg.p10.push_back(lo.front()), sg.p90.push_back(hi.front());
      } else if (fraction) {
        const double f = mean_of(v);
        sg.median.push_back(f), sg.p10.push_back(f), sg.p90.push_back(f);
      } else {
        const double median = sweep::quantile(v, 0.5), mean = mean_of(v);
        sg.median.push_back(median), sg.p10.push_back(sweep::quantile(v, 0.1)), sg.p90.push_back(sweep::quantile(v, 0.9));
        sg.mean.push_back(mean);
        zero_medians |= median == 0.0 && mean != 0.0;
        for (double y : v) total += y, above_zero += y > 0, ++counted;
      }
    }
    plot.groups.push_back(std::move(sg));
  }
  // rows without a value (never agreed, or refused), counted once whatever the words
  for (const auto& r : t.rows) missing += r[yc].empty();
  if (zero_medians) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the median is 0 where most runs have none: %zu of %zu runs above 0, %g in all (dashed: the mean)",
                  above_zero, counted, total);
    plot.note = buf;
    plot.show_mean = true;
  }
  for (auto& g : plot.groups)
    if (!plot.show_mean) g.mean.clear();
  if (missing > 0)
    join_note(plot.note, std::to_string(missing) + " of " + std::to_string(t.rows.size()) + (from_summary ? " rows" : " runs") +
                             " have no " + o.y + " and are left out");
  join_note(plot.note, runs_note(plot.groups, from_summary));
  for (std::size_t i = 0; i < categories.size(); ++i) plot.x.ticks.emplace_back(static_cast<double>(i), categories[i]);
  plot.title = std::filesystem::path(t.file).filename().string() + ": " + o.y + (words ? ", fraction of runs by value," : "") +
               " against " + o.x + (grouped ? ", by " + o.group : "");
  return plot;
}

}  // namespace vipro::app
