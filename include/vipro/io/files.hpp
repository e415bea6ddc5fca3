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
#include <span>
#include <optional>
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

// An output folder vipro will not write into (it holds files vipro did not write, is a symbolic
// link, a file or the root): found before anything is written, so the command line treats it as
// bad input (exit 2).
class OutputRefused : public OutputError {
 public:
  using OutputError::OutputError;
};

// Creates dir and its parents; OutputError if that fails or dir is not a folder.
void ensure_directory(const std::filesystem::path& dir);

// OutputRefused unless `file` is absent or a regular file: vipro renames its outputs onto their
// names, and a device, a FIFO, a folder or a symbolic link there (`--out /dev/null`) is not its own
void refuse_unless_regular(const std::filesystem::path& file);

// One vipro command at a time writing `target`: an flock on `.NAME.lock` beside it, held until
// destroyed. The lock file stays (removing it would race with a waiter). OutputError when another
// process holds it; `what` says what it is writing, as in "another vipro run is writing WHAT";
// `making` what cannot be created when the lock file cannot ("the output folder").
class OutputLock {
 public:
  OutputLock(const std::filesystem::path& target, const std::string& what, const std::string& making);
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

 private:
  int fd_ = -1;
};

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

// A run's output folder as one transaction. The run writes into a fresh staging folder beside the
// target (`.NAME.XXXXXX.staging`, made by mkdtemp: never a name someone prepared); commit() lists
// what it holds in its manifest (manifest.hpp) and swaps it into place whole (renameat2
// RENAME_EXCHANGE where the file system has it), then removes what the earlier run's manifest
// lists, and nothing else. Until then the target is exactly as it was: a run that is interrupted,
// fails or is killed leaves it untouched, and its staging folder is removed (a kill -9 leaves the
// staging folder; the next run into the same target removes it when it holds only outputs). Two
// runs into one target: the second fails at once (OutputLock), never a mixed folder.
class OutputFolder {
 public:
  // names: the entries a run may leave in the folder (files and sub-folders), by which a killed
  // run's staging folder is recognised. A target that holds anything its manifest does not list,
  // is read-only, a file, a symbolic link or the root is refused (OutputRefused), before anything
  // is written and again at commit()
  OutputFolder(std::filesystem::path target, std::span<const std::string_view> names);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();  // not committed: removes the staging folder; releases the lock

  const std::filesystem::path& staging() const { return staging_; }  // where the run writes
  const std::filesystem::path& target() const { return target_; }
  void commit();  // the staging folder becomes the target; the earlier outputs are removed
  // a run that finished but whose outputs are incomplete: the staging folder becomes
  // TARGET.incomplete (replacing an older one vipro wrote; TARGET.incomplete-2, -3, ... when that
  // holds anything else), the target stays as it was; returns that folder
  std::filesystem::path keep_incomplete();

 private:
  void swap_into(const std::filesystem::path& place);  // the staging folder onto place, whole
  std::filesystem::path target_, staging_;
  std::optional<OutputLock> lock_;
  bool committed_ = false;
};

// why vipro will not replace the folder `dir` with a run's outputs (it is a link, a file,
// read-only, or holds an entry its manifest does not list), or nullopt
std::optional<std::string> folder_in_the_way(const std::filesystem::path& dir);

}  // namespace vipro::io
