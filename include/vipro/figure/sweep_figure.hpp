#pragma once
// vipro plot's figure of a sweep: a column's median against a varied key, one line per value of
// a grouping key, with the band from the 10th to the 90th percentile of the runs behind each
// point (the seeds of one combination, say).

#include <string>
#include <utility>
#include <vector>

#include "vipro/figure/figure.hpp"
#include "vipro/figure/run_figures.hpp"

namespace vipro::figure {

struct SweepGroup {
  std::string label;  // "protocol.gain_mode = adaptive"; "" without a grouping key
  std::vector<double> x, median, p10, p90;  // by x; p10 == p90 == median for a single run
};

struct SweepPlot {
  std::string title;
  Axis x, y;  // labels, log scales, and for a key of names its categories as ticks
  std::vector<SweepGroup> groups;
  std::string note;  // under the legend: what the points leave out
};

Figure sweep_figure(const SweepPlot& plot, const Style& style);

}  // namespace vipro::figure
