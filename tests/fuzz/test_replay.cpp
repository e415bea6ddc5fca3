// Replays the fuzz target's seeds and kept regressions through LLVMFuzzerTestOneInput in the normal
// build: every scene, every bad-input case, every file in tests/fuzz/regressions.
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int vipro_fuzz_map(const std::uint8_t* data, std::size_t size);  // fuzz_map.cpp

TEST_CASE("the fuzz seeds and regressions load or fail with an InputError", "[fuzz]") {
  namespace fs = std::filesystem;
  int files = 0;
  for (const char* dir : {"scenes", "tests/cli/bad", "tests/fuzz/regressions"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(VIPRO_SOURCE_DIR) / dir)) {
      if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO(e.path().string());
      CHECK_NOTHROW(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      ++files;
    }
  }
  CHECK(files > 30);
}

TEST_CASE("the map fuzz seeds and regressions decode or fail with a MapImageError", "[fuzz][map]") {
  namespace fs = std::filesystem;
  int files = 0;
  for (const char* dir : {"scenes/maps", "tests/cli/bad", "tests/fuzz/map_regressions"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(VIPRO_SOURCE_DIR) / dir)) {
      if (!e.is_regular_file() || e.path().extension() != ".pgm") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO(e.path().string());
      CHECK_NOTHROW(vipro_fuzz_map(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      ++files;
    }
  }
  CHECK(files >= 10);
}
