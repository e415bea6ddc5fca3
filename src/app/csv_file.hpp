#pragma once
// A CSV file vipro wrote (a run's states.csv, robots.csv, network.csv, a sweep's CSV), read back a
// row at a time, its fields found by the header's names. Errors name the file, line and column.

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace vipro::app {

class CsvFile {
 public:
  explicit CsvFile(const std::filesystem::path& file);  // InputError without a header
  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  std::optional<std::size_t> find(const std::string& name) const;
  std::size_t column(const std::string& name) const;  // InputError when there is no such column
  // the next non-empty row (false at the end); InputError for a row of another width
  bool next();
  const std::vector<std::string>& fields() const { return fields_; }
  // field c as a number; NaN for an empty field; InputError for anything else
  double number(std::size_t c) const;

 private:
  std::string file_;
  std::ifstream in_;
  std::vector<std::string> header_, fields_;
  std::int64_t line_ = 1;
};

}  // namespace vipro::app
