#include "csv_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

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

}  // namespace

CsvFile::CsvFile(const std::filesystem::path& file) : file_(file.string()), in_(regular(file)) {
  std::string line;
  if (!in_ || !std::getline(in_, line)) throw InputError(file_, 1, 1, "cannot read a CSV header");
  header_ = sweep::split_csv(line);
}

std::optional<std::size_t> CsvFile::find(const std::string& name) const {
  const auto at = std::find(header_.begin(), header_.end(), name);
  if (at == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(at - header_.begin());
}

std::size_t CsvFile::column(const std::string& name) const {
  if (auto c = find(name)) return *c;
  throw InputError(file_, 1, 1, "no column '" + name + "'");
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
  if (!end || *end != '\0')
    throw InputError(file_, line_, static_cast<std::int64_t>(c) + 1, "expected a number, found '" + f + "'");
  return v;
}

}  // namespace vipro::app
