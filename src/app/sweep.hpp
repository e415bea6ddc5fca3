#pragma once
// Internal to vipro sweep (and its MPI variant): the plan of runs and the CSV rows.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vipro/metrics/metrics.hpp"

namespace vipro::app {

struct SweepPlan {
  std::vector<std::string> keys;                 // in --vary order
  std::vector<std::vector<std::string>> values;  // per key, as --set values
  std::int64_t runs = 0;                         // product of the list lengths
  // the values of run `run`: the first --vary varies slowest
  std::vector<std::string> assignment(std::int64_t run) const;
};

// KEY=LIST arguments -> the plan; LIST is LO:HI (whole numbers), LO:HI:N (N values) or a,b,c
SweepPlan plan_sweep(const std::vector<std::string>& vary);
std::vector<std::string> expand_values(const std::string& list, const std::string& where, std::size_t offset);
std::string sweep_header(const SweepPlan& plan, bool physics);
std::string sweep_row(std::int64_t run, const std::vector<std::string>& values, const metrics::Summary& s,
                      const metrics::ExpectDef& expect, bool physics);

}  // namespace vipro::app
