// A folder of this benchmark's own under the temporary directory, made by mkdtemp (so no other
// process has it) and removed with everything in it when it goes out of scope. The benchmarks that
// write files used fixed names (/tmp/vipro_bench_swarm): two benchmark runs at once wrote the same
// scene and output folder, and the first to finish removed the other's.
#pragma once
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace vipro::bench {

class PrivateDir {
 public:
  explicit PrivateDir(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + ".XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
    path_ = pattern;
  }
  ~PrivateDir() {
    std::error_code ec;  // a destructor does not throw: a folder left behind is the worst case
    std::filesystem::remove_all(path_, ec);
  }
  PrivateDir(const PrivateDir&) = delete;
  PrivateDir& operator=(const PrivateDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace vipro::bench
