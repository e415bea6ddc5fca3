#pragma once
// vipro sweep, one run's result: the row of the CSV, and what the summary needs of it. A record is
// made from a run (from_run) or read back from a kept row when a sweep resumes (csv.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vipro/io/schema.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::app::sweep {

struct Record {
  std::int64_t run = 0;
  std::vector<std::string> values;              // the plan's values of this run
  std::optional<std::int64_t> first_hit, settled;
  bool failed = false;             // verdict unstable or diverged
  bool judged = true;              // the scene expects something ([expect] has checks)
  bool expected = false;           // the scene's [expect] held (metrics::judge); CSV: empty unless judged
  bool expected_if_settled = false;  // ... with every first-hit claim judged on the settling step
  bool refused = false;            // the loader refused this run's scene (verdict "refused"): it did not run
  std::string error;               // why, as the loader said it; empty unless refused
  std::string row;                 // the CSV line, newline included
  // --with-physics: the robots' figures the summary gathers (none without the physics)
  struct Robots {
    double path_length = 0.0;                   // m, all robots together
    std::optional<double> settling_time;        // s, the last arrival; none when one never arrived
    std::int64_t robot_contacts = 0, wall_contacts = 0;
    std::optional<double> min_clearance;        // m (robots and walls); none when not finite
  };
  std::optional<Robots> robots;
};

// the sweep CSV's columns (name, type, unit, meaning; `KEY`: the varied keys), which header and
// from_run read
io::OutputDoc csv_doc();
// the header line
std::string header(const std::vector<std::string>& keys, bool physics, std::int32_t dimensions = 1);  // 2-D: x and y values
Record from_run(std::int64_t run, std::vector<std::string> values, const metrics::Summary& s,
                const metrics::ExpectDef& expect, bool physics);
// the row of a run whose scene the loader refused (its starts inside an obstacle, say): the run's
// values, verdict "refused", the message in `error`, every other field empty
Record refused(std::int64_t run, std::vector<std::string> values, const std::string& error, bool physics,
               std::int32_t dimensions);

}  // namespace vipro::app::sweep
