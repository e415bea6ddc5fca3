#pragma once
// vipro sweep --resume: which rows of a killed sweep's partial file can be kept. A row is kept
// when it is complete (it ends in a newline), numbered in order from 0, and holds exactly the
// values this plan gives its run; the first row that is not ends what is kept. A header that is
// not this sweep's refuses the resume.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plan.hpp"
#include "record.hpp"

namespace vipro::app::sweep {

struct Kept {
  bool header_matches = false;
  std::uintmax_t bytes = 0;        // of the file to keep (header and kept rows)
  std::vector<Record> records;     // the kept rows, read back for the summary
};

Kept read_partial(const std::filesystem::path& partial, const std::string& header, const Plan& plan);
// a row of this sweep (without its newline) back into the record of run `run`; nullopt if it is
// not that run's row under this header
std::optional<Record> parse_row(const std::string& line, const std::string& header, const Plan& plan, std::int64_t run);
// one CSV line into fields (quotes as csv_field writes them)
std::vector<std::string> split_csv(const std::string& line);

}  // namespace vipro::app::sweep
