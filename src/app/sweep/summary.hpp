#pragma once
// vipro sweep's summary: one row per combination of the non-seed keys, from the runs' records in
// memory: how many runs agreed (first-hit and settled), the 10th, 50th and 90th percentiles of
// their steps, and how often the scene's expectations held.

#include <string>
#include <vector>

#include "plan.hpp"
#include "record.hpp"
#include "vipro/io/schema.hpp"

namespace vipro::app::sweep {

// the summary's columns (`KEY`: the non-seed varied keys), which summary_csv reads
io::OutputDoc summary_doc();
std::string summary_csv(const Plan& plan, const std::vector<Record>& records);
// vipro plot's y label for a column of the sweep CSV (or, from_summary, the summary's COLUMN_median):
// its name, with its unit from the tables when it has one ("convergence_step (step)")
std::string axis_label(const std::string& column, bool from_summary);
double quantile(std::vector<double> values, double q);  // linear between order statistics; NaN if empty

}  // namespace vipro::app::sweep
