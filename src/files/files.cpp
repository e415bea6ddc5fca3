#include "vipro/io/files.hpp"

#include "process_umask.hpp"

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

const mode_t detail::process_umask = [] {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}();

namespace {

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
  ::fchmod(fd, 0666 & ~detail::process_umask);  // what open(O_CREAT, 0666) would have given
  return fd;
}

// checked again here, just before the rename: what appeared under the final name since the
// command's own check is not replaced either
void rename_into_place(const fs::path& temp, const fs::path& final_path) {
  std::error_code ec;
  try {
    refuse_unless_regular(final_path);
  } catch (const OutputRefused&) {
    fs::remove(temp, ec);
    throw;
  }
  if (::rename(temp.c_str(), final_path.c_str()) != 0) {
    const int e = errno;
    fs::remove(temp, ec);
    throw OutputError(final_path.string() + ": cannot rename into place: " + std::strerror(e));
  }
}

constexpr std::size_t buffer = 1 << 20;

}  // namespace

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  const auto status = fs::status(dir, ec);  // a link to a folder is a folder to write into
  if (fs::exists(status) && !fs::is_directory(status))
    throw OutputRefused(dir.string() + ": exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw OutputError(dir.string() + ": exists and is not a folder");
}

void refuse_unless_regular(const fs::path& file) {
  struct stat st;
  if (::lstat(file.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  const char* what = S_ISDIR(st.st_mode) ? "a folder" : S_ISLNK(st.st_mode) ? "a symbolic link"
                     : S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                     : "not a regular file";
  throw OutputRefused(file.string() + ": exists and is " + what + "; vipro replaces only regular files it wrote "
                      "(give another --out)");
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

OutputLock::OutputLock(const fs::path& target, const std::string& what, const std::string& making) {
  std::string name(1, '.');
  name.append(target.filename().string()).append(".lock");
  const fs::path file = target.parent_path() / name;
  // O_NOFOLLOW | O_NONBLOCK: a planted link is not followed, a planted FIFO does not hang the open
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int e = errno;
    throw OutputError(target.string() + ": cannot create " + making + ": " + std::strerror(e));
  }
  struct stat st;
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw OutputRefused(file.string() + ": is not a regular file; vipro keeps its lock there (move it away)");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw OutputError(target.string() + ": another vipro run is writing " + what + "; wait for it or give another --out");
  }
}

OutputLock::~OutputLock() { ::close(fd_); }

}  // namespace vipro::io
