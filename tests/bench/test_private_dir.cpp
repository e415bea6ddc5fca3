// The benchmarks' folders (tools/bench/private_dir.hpp): each its own, so that two benchmark runs
// at once (BM_SwarmProcess wrote /tmp/vipro_bench_swarm) never write into or remove each other's.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "../../tools/bench/private_dir.hpp"

namespace fs = std::filesystem;

TEST_CASE("two benchmark folders of one name are two folders, each removed with its files", "[bench]") {
  fs::path first, second;
  {
    const vipro::bench::PrivateDir a("vipro_bench_swarm"), b("vipro_bench_swarm");
    first = a.path(), second = b.path();
    CHECK(first != second);
    CHECK(fs::is_directory(first));
    CHECK(fs::is_directory(second));
    CHECK(first.parent_path() == fs::temp_directory_path());
    std::ofstream(a / "swarm.toml") << "steps = 1\n";
    fs::create_directories(a / "out" / "frames");
    std::ofstream(b / "swarm.toml") << "steps = 2\n";
    std::string kept;
    std::getline(std::ifstream(a / "swarm.toml"), kept);
    CHECK(kept == "steps = 1");  // b's scene went into b
  }
  CHECK_FALSE(fs::exists(first));
  CHECK_FALSE(fs::exists(second));
}
