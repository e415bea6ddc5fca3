#pragma once
// Bad input: a scene, a flag or a --set. Carries the position so that every message starts with
// file:line:column; the command line turns it into exit code 2. The file name and the message are
// kept printable (printable.hpp): they quote what the user's file holds.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "vipro/scene/printable.hpp"

namespace vipro {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::int64_t line, std::int64_t column, const std::string& message)
      : std::runtime_error(format(printable(file), line, column, printable(message))),
        file_(std::move(file)),
        line_(line),
        column_(column),
        message_(printable(message)) {}

  const std::string& file() const { return file_; }
  std::int64_t line() const { return line_; }      // 1-based; 0 when the file has no position
  std::int64_t column() const { return column_; }  // 1-based
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, std::int64_t line, std::int64_t column,
                            const std::string& message) {
    if (line <= 0) return file + ": " + message;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }

  std::string file_;
  std::int64_t line_;
  std::int64_t column_;
  std::string message_;
};

}  // namespace vipro
