#pragma once
// A CSV file vipro wrote (a run's states.csv, robots.csv, network.csv, a sweep's CSV), read back a
// row at a time, its fields found by the header's names. Errors name the file, line and column.
// Given the file's table (vipro/io/schema.hpp), it asks only for columns the table has (a name
// it lacks is a bug in the reader, std::logic_error), and a missing column's error says what the
// column holds.

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "vipro/io/schema.hpp"

namespace vipro::app {

class CsvFile {
 public:
  explicit CsvFile(const std::filesystem::path& file);  // InputError without a header
  CsvFile(const std::filesystem::path& file, const io::OutputDoc& table);
  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  std::optional<std::size_t> find(const std::string& name) const;
  std::size_t column(const std::string& name) const;  // InputError when there is no such column
  // agent i's column of a per-agent pattern of the table ("x{i}")
  std::optional<std::size_t> find(std::string_view pattern, int agent) const;
  std::size_t column(std::string_view pattern, int agent) const;
  // the next non-empty row (false at the end); InputError for a row of another width
  bool next();
  const std::vector<std::string>& fields() const { return fields_; }
  std::int64_t line() const { return line_; }  // the current row's line in the file
  // field c as a number; NaN for an empty field; InputError for anything else
  double number(std::size_t c) const;

 private:
  const io::FieldDoc* field(std::string_view name) const;  // the table's row; nullptr without a table

  std::string file_;
  const io::OutputDoc* table_ = nullptr;
  std::ifstream in_;
  std::vector<std::string> header_, fields_;
  std::int64_t line_ = 1;
};

}  // namespace vipro::app
