#include "csv_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "sweep/resume.hpp"
#include "vipro/scene/error.hpp"

namespace vipro::app {

namespace {

// opened only when it is a regular file: a FIFO would block the open, a device never end
const std::filesystem::path& regular(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(file.string(), 0, 0, "is not a regular file, expected a CSV file vipro wrote");
  return file;
}

constexpr std::string_view utf8_bom = "\xEF\xBB\xBF";
// states.csv has a column per agent and coordinate; at the output limit's default that is far
// fewer than this
constexpr std::ptrdiff_t max_columns = 10'000'000;

}  // namespace

CsvFile::CsvFile(const std::filesystem::path& file) : file_(file.string()), in_(regular(file)) {
  std::string line;
  if (!in_ || !std::getline(in_, line)) throw InputError(file_, 1, 1, "cannot read a CSV header");
  // a spreadsheet's "CSV UTF-8" starts with a byte-order mark; it is no part of the first name
  if (line.starts_with(utf8_bom)) line.erase(0, utf8_bom.size());
  // counted before the split: a header of 50 million commas would take 1.5 GB as strings
  if (const auto columns = std::count(line.begin(), line.end(), ',') + 1; columns > max_columns)
    throw InputError(file_, 1, 1, "a header of " + std::to_string(columns) + " columns, more than the " +
                                      std::to_string(max_columns) + " of any CSV vipro writes");
  header_ = sweep::split_csv(line);
}

CsvFile::CsvFile(const std::filesystem::path& file, const io::OutputDoc& table) : CsvFile(file) { table_ = &table; }

const io::FieldDoc* CsvFile::field(std::string_view name) const {
  if (!table_) return nullptr;
  if (const io::FieldDoc* f = io::find_field(*table_, name)) return f;
  throw std::logic_error(std::string(table_->file) + " has no column '" + std::string(name) +
                         "' in its table (src/io/schema.cpp)");
}

std::optional<std::size_t> CsvFile::find(const std::string& name) const {
  field(name);
  const auto at = std::find(header_.begin(), header_.end(), name);
  if (at == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(at - header_.begin());
}

std::size_t CsvFile::column(const std::string& name) const {
  if (auto c = find(name)) return *c;
  const io::FieldDoc* f = field(name);
  throw InputError(file_, 1, 1,
                   "no column '" + name + "'" + (f ? " (" + std::string(f->meaning) + ")" : std::string()));
}

std::optional<std::size_t> CsvFile::find(std::string_view pattern, int agent) const {
  field(pattern);
  const std::string name = io::agent_column(pattern, agent);
  const auto at = std::find(header_.begin(), header_.end(), name);
  if (at == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(at - header_.begin());
}

std::size_t CsvFile::column(std::string_view pattern, int agent) const {
  if (auto c = find(pattern, agent)) return *c;
  const io::FieldDoc* f = field(pattern);
  throw InputError(file_, 1, 1,
                   "no column '" + io::agent_column(pattern, agent) + "'" +
                       (f ? " (" + std::string(f->meaning) + ")" : std::string()));
}

bool CsvFile::next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (line.empty()) continue;
    fields_ = sweep::split_csv(line);
    if (fields_.size() != header_.size())
      throw InputError(file_, line_, 1, std::to_string(fields_.size()) + " fields where the header has " +
                                            std::to_string(header_.size()));
    return true;
  }
  return false;
}

double CsvFile::number(std::size_t c) const {
  const std::string& f = fields_[c];
  if (f.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (!end || end != f.c_str() + f.size())  // the whole field: "2\0junk" is no number, though strtod stops at the NUL
    throw InputError(file_, line_, static_cast<std::int64_t>(c) + 1, "expected a number, found '" + f + "'");
  return v;
}

}  // namespace vipro::app
