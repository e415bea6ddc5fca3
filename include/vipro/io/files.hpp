#pragma once
// Output files that appear whole or not at all. Every output vipro writes (states.csv, metrics.json,
// frames, figures, video.mp4, sweep CSVs) goes through one of the two classes here: written under a
// temporary name in the same folder and renamed onto its final name only when complete, so that a
// crash, a full disk or an interrupt never leaves a half-written file under a final name and never
// replaces a complete one.
//
// Temporary names are `.NAME.XXXXXX.tmp` with six random characters, created exclusively
// (mkstemps: O_CREAT | O_EXCL), so a name another process prepared, a symbolic link among them, is
// never opened. This is the base of the io module, a library of its own (vipro::files) so that the
// renderer can use it too.

#include <cstdint>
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

// A fresh temporary file beside `final_path`, for a writer that is another program (ffmpeg writes
// the video to temp()). commit() renames it into place; otherwise the destructor removes it.
class TempPath {
 public:
  explicit TempPath(std::filesystem::path final_path);
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  ~TempPath();

  const std::filesystem::path& temp() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  int take_descriptor();  // the open descriptor of temp() (once; the caller closes it)
  void commit();          // rename onto the final name (OutputError on failure)
  void discard();         // remove the temporary file now

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool done_ = false;
};

// A file written through stdio. With a resume point, the temporary file is a named partial file
// that survives failures (a sweep's `.partial`, kept for --resume) and writing continues after
// its first `keep_bytes` bytes.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);  // a fresh temporary name
  struct Resume {
    std::filesystem::path partial;  // the partial file, created if missing
    std::uintmax_t keep_bytes = 0;  // bytes of it to keep
  };
  AtomicFile(std::filesystem::path final_path, Resume resume);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed (a partial file is kept)

  void write(std::string_view bytes);
  void flush();            // to the operating system (a partial file then survives a kill)
  std::FILE* stream();     // for writers that take a FILE* (libpng); check with write errors in commit
  void commit();           // flush, close and rename to the final name
  const std::filesystem::path& path() const { return final_; }
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error);
  void close_and_remove();

  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool keep_partial_ = false;
};

}  // namespace vipro::io
