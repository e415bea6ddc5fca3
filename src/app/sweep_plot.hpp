#pragma once
// vipro plot of a sweep's CSV (or its summary): what is drawn, as data. A numeric column is the
// median of the runs behind each point with the p10-p90 band (with the mean too where the median
// is 0 and the mean is not: a count that is mostly 0); true/false the fraction that is true; a
// column of words (verdict, physical_verdict) the fraction of the runs holding each word. The axes
// are named from the outputs' tables (the column's name and unit), and the note says how many runs
// each point stands for.

#include <string>
#include <vector>

#include "commands.hpp"
#include "vipro/figure/sweep_figure.hpp"

namespace vipro::app {

struct Table {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::int64_t> lines;  // each row's line in the file, for errors
  // the column's position; InputError at `option` naming the columns there are
  std::size_t column(const std::string& name, const char* option) const;
};

figure::SweepPlot sweep_plot(const Table& t, const PlotOptions& o);

}  // namespace vipro::app
