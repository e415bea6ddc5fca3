#pragma once
// vipro plot's figure of a sweep: a column's median against a varied key, one line per value of
// a grouping key, with the band from the 10th to the 90th percentile of the runs behind each
// point (the seeds of one combination, say), and where asked the mean as a dashed line.

#include <string>
#include <utility>
#include <vector>

#include "vipro/figure/figure.hpp"
#include "vipro/figure/run_figures.hpp"

namespace vipro::figure {

struct SweepGroup {
  std::string label;  // "protocol.gain_mode = adaptive"; "" without a grouping key
  std::vector<double> x, median, p10, p90;  // by x; p10 == p90 == median for a single run
  std::vector<std::size_t> n;   // the runs behind each point
  std::vector<double> mean;     // each point's mean, drawn dashed with SweepPlot::show_mean
};

struct SweepPlot {
  std::string title;
  Axis x, y;  // labels, log scales, and for a key of names its categories as ticks
  std::vector<SweepGroup> groups;
  std::string note;  // under the legend: what the points leave out, how many runs a point is
  std::string line_label = "median";  // a single group's line in the legend
  bool show_mean = false;  // a median of 0 hides a count that is mostly 0: the mean goes beside it
};

Figure sweep_figure(const SweepPlot& plot, const Style& style);

}  // namespace vipro::figure
