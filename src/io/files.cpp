#include "vipro/io/files.hpp"

#include <cerrno>
#include <cstring>

namespace vipro::io {

namespace fs = std::filesystem;

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw OutputError(dir.string() + ": exists and is not a folder");
}

AtomicFile::AtomicFile(fs::path final_path) : final_(std::move(final_path)) {
  // built with append: GCC 12 gives a false -Wrestrict for "." + string + ".tmp"
  std::string name(1, '.');
  name.append(final_.filename().string()).append(".tmp");
  temp_ = final_.parent_path() / name;
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) fail("cannot create", errno);
  static constexpr std::size_t buffer = 1 << 20;
  std::setvbuf(file_, nullptr, _IOFBF, buffer);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::fail(const std::string& what, int error) {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    fs::remove(temp_, ec);
  }
  throw OutputError(final_.string() + ": " + what + ": " + std::strerror(error));
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write failed", errno);
}

void AtomicFile::commit() {
  if (std::fflush(file_) != 0) fail("write failed", errno);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    const int e = errno;
    std::error_code ec;
    fs::remove(temp_, ec);
    throw OutputError(final_.string() + ": write failed: " + std::strerror(e));
  }
  std::error_code ec;
  fs::rename(temp_, final_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw OutputError(final_.string() + ": cannot rename into place: " + ec.message());
  }
}

}  // namespace vipro::io
