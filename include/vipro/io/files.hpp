#pragma once
// Output files that appear whole or not at all: written to a temporary name in the same folder and
// renamed when complete, so that a crash never leaves a half-written file under a final name.

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vipro::io {

// An output that failed (disk full, read-only folder): the message names the file and the error.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates dir and its parents; OutputError if that fails or dir is not a folder.
void ensure_directory(const std::filesystem::path& dir);

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);  // opens DIR/.NAME.tmp
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed

  void write(std::string_view bytes);
  void commit();  // flush, close and rename to the final name
  const std::filesystem::path& path() const { return final_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error);

  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
};

}  // namespace vipro::io
