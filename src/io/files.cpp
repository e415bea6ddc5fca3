#include "vipro/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <vector>

namespace vipro::io {

namespace fs = std::filesystem;

namespace {

// the process' umask, read once before any thread starts: mkstemps and mkdtemp create private
// (0600, 0700) entries, which the outputs should not stay, a folder shared on a cluster included
const mode_t process_umask = [] {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}();

// `.NAME.XXXXXX.tmp` beside `final`, created exclusively; returns its descriptor
int make_temp(const fs::path& final_path, fs::path& temp) {
  std::string name(1, '.');  // appended: GCC 12 gives a false -Wrestrict for "." + string + ".tmp"
  name.append(final_path.filename().string()).append(".XXXXXX.tmp");
  std::string full = (final_path.parent_path() / name).string();
  std::vector<char> buf(full.begin(), full.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), 4);
  if (fd < 0) {
    const int e = errno;
    throw OutputError(final_path.string() + ": cannot create: " + std::strerror(e));
  }
  temp = fs::path(buf.data());
  ::fchmod(fd, 0666 & ~process_umask);  // what open(O_CREAT, 0666) would have given
  return fd;
}

void rename_into_place(const fs::path& temp, const fs::path& final_path) {
  std::error_code ec;
  fs::rename(temp, final_path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw OutputError(final_path.string() + ": cannot rename into place: " + ec.message());
  }
}

constexpr std::size_t buffer = 1 << 20;

}  // namespace

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw OutputError(dir.string() + ": exists and is not a folder");
}

TempPath::TempPath(fs::path final_path) : final_(std::move(final_path)) { fd_ = make_temp(final_, temp_); }

TempPath::~TempPath() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_) discard();
}

int TempPath::take_descriptor() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void TempPath::commit() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
  done_ = true;
  rename_into_place(temp_, final_);
}

void TempPath::discard() {
  done_ = true;
  std::error_code ec;
  fs::remove(temp_, ec);
}

AtomicFile::AtomicFile(fs::path final_path) : final_(std::move(final_path)) {
  const int fd = make_temp(final_, temp_);
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int e = errno;
    ::close(fd);
    std::error_code ec;
    fs::remove(temp_, ec);
    throw OutputError(final_.string() + ": cannot create: " + std::strerror(e));
  }
  std::setvbuf(file_, nullptr, _IOFBF, buffer);
}

AtomicFile::AtomicFile(fs::path final_path, Resume resume)
    : final_(std::move(final_path)), temp_(std::move(resume.partial)), keep_partial_(true) {
  // O_NOFOLLOW: a partial file that is a symbolic link is refused, not followed
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    throw OutputError(temp_.string() + ": cannot open: " + std::strerror(e));
  }
  if (::ftruncate(fd, static_cast<off_t>(resume.keep_bytes)) != 0 ||
      ::lseek(fd, static_cast<off_t>(resume.keep_bytes), SEEK_SET) < 0) {
    const int e = errno;
    ::close(fd);
    throw OutputError(temp_.string() + ": cannot resume: " + std::strerror(e));
  }
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int e = errno;
    ::close(fd);
    throw OutputError(temp_.string() + ": cannot open: " + std::strerror(e));
  }
  std::setvbuf(file_, nullptr, _IOFBF, buffer);
}

void AtomicFile::close_and_remove() {
  if (file_) std::fclose(file_), file_ = nullptr;
  if (keep_partial_) return;
  std::error_code ec;
  fs::remove(temp_, ec);
}

AtomicFile::~AtomicFile() { close_and_remove(); }

void AtomicFile::fail(const std::string& what, int error) {
  close_and_remove();
  throw OutputError((keep_partial_ ? temp_ : final_).string() + ": " + what + ": " + std::strerror(error));
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write failed", errno);
}

void AtomicFile::flush() {
  if (std::fflush(file_) != 0) fail("write failed", errno);
}

std::FILE* AtomicFile::stream() { return file_; }

void AtomicFile::commit() {
  if (std::fflush(file_) != 0 || std::ferror(file_)) fail("write failed", errno ? errno : EIO);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    const int e = errno;
    std::error_code ec;
    if (!keep_partial_) fs::remove(temp_, ec);
    throw OutputError(final_.string() + ": write failed: " + std::strerror(e));
  }
  rename_into_place(temp_, final_);
}

namespace {

std::string hidden_beside(const fs::path& target, const char* suffix) {
  std::string name(1, '.');
  name.append(target.filename().string()).append(suffix);
  return (target.parent_path() / name).string();
}

// staging folders of earlier runs into this target that were killed before they could clean up
void remove_stale_staging(const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) == 0 && n.size() == prefix.size() + 6 + 8 && n.ends_with(".staging") &&
        e.is_directory(ec) && !e.is_symlink(ec))
      fs::remove_all(e.path(), ec);
  }
}

}  // namespace

std::optional<std::string> OutputFolder::foreign_entry(const fs::path& target,
                                                       std::span<const std::string_view> names) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(target, ec))) return std::nullopt;
  for (const auto& e : fs::directory_iterator(target, ec)) {
    const std::string n = e.path().filename().string();
    if (std::find(names.begin(), names.end(), n) == names.end() && !(n.starts_with(".") && n.ends_with(".tmp")))
      return n;
  }
  return std::nullopt;
}

OutputFolder::OutputFolder(fs::path target, std::span<const std::string_view> names) {
  target_ = fs::absolute(std::move(target)).lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();  // a trailing slash
  const std::string shown = target_.string();
  if (target_ == target_.root_path() || target_.filename().empty())
    throw OutputRefused(shown + ": cannot be the output folder (give a folder of its own)");
  std::error_code ec;
  const auto status = fs::symlink_status(target_, ec);
  if (fs::is_symlink(status)) throw OutputRefused(shown + ": is a symbolic link; give the folder itself as --out");
  if (fs::exists(status) && !fs::is_directory(status)) throw OutputRefused(shown + ": exists and is not a folder");
  if (const auto n = foreign_entry(target_, names))
    throw OutputRefused(shown + ": holds '" + *n + "', which vipro did not write; give another --out or move it away "
                      "(a run replaces the whole folder)");
  const fs::path parent = target_.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw OutputError(shown + ": cannot create the output folder: " + ec.message());
  // one run at a time into a target: the lock file stays (removing it would race with a waiter)
  lock_ = ::open(hidden_beside(target_, ".lock").c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (lock_ < 0) {
    const int e = errno;
    throw OutputError(shown + ": cannot create the output folder: " + std::strerror(e));
  }
  if (::flock(lock_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_);
    lock_ = -1;
    throw OutputError(shown + ": another vipro run is writing into this folder; wait for it or give another --out");
  }
  remove_stale_staging(target_);
  // mkdtemp needs the X's last: make the folder exclusively, then give it the suffix
  std::string base = hidden_beside(target_, ".XXXXXX");
  std::vector<char> made(base.begin(), base.end());
  made.push_back('\0');
  if (!::mkdtemp(made.data())) {
    const int e = errno;
    throw OutputError(shown + ": cannot create the output folder: " + std::strerror(e));
  }
  ::chmod(made.data(), 0777 & ~process_umask);  // what mkdir would have given
  staging_ = fs::path(std::string(made.data()) + ".staging");
  fs::rename(made.data(), staging_, ec);
  if (ec) {
    fs::remove(made.data(), ec);
    throw OutputError(shown + ": cannot create the output folder: " + ec.message());
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
  if (lock_ >= 0) ::close(lock_);
}

void OutputFolder::commit() {
  std::error_code ec;
  const bool earlier = fs::exists(fs::symlink_status(target_, ec));
  if (!earlier) {
    fs::rename(staging_, target_, ec);
    if (ec) throw OutputError(target_.string() + ": cannot move the outputs into place: " + ec.message());
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    // no atomic exchange on this file system: the earlier folder aside, then the new one in
    const std::string aside = staging_.string() + ".old";
    fs::rename(target_, aside, ec);
    if (ec) throw OutputError(target_.string() + ": cannot move the earlier outputs aside: " + ec.message());
    fs::rename(staging_, target_, ec);
    if (ec) {
      fs::rename(aside, target_, ec);
      throw OutputError(target_.string() + ": cannot move the outputs into place: " + ec.message());
    }
    fs::remove_all(aside, ec);
    committed_ = true;
    return;
  }
  committed_ = true;
  if (earlier) fs::remove_all(staging_, ec);  // after the exchange it holds the earlier outputs
}

fs::path OutputFolder::keep_incomplete() {
  fs::path kept = target_;
  kept += ".incomplete";
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(kept, ec))) fs::remove_all(kept, ec);
  fs::rename(staging_, kept, ec);
  if (ec) throw OutputError(kept.string() + ": cannot keep this run's outputs there: " + ec.message());
  committed_ = true;
  return kept;
}

}  // namespace vipro::io
