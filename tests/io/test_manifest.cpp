// The manifest (vipro/io/manifest.hpp): what it proves, and that removal stays inside what it lists.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "vipro/io/manifest.hpp"

namespace fs = std::filesystem;
using namespace vipro;

namespace {

fs::path fresh(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void put(const fs::path& file, const char* text) { std::ofstream(file) << text; }

}  // namespace

TEST_CASE("a manifest lists what is in the folder, in byte order, and proves exactly that", "[io][manifest]") {
  const fs::path dir = fresh("vipro_test_manifest");
  fs::create_directories(dir / "frames");
  put(dir / "states.csv", "a");
  put(dir / "frames" / "frame_000001.png", "b");
  put(dir / "Z.csv", "c");  // 'Z' sorts before 'f' and 's' in byte order
  io::write_manifest(dir);
  std::ifstream in(dir / io::manifest_name);
  std::string header, l1, l2, l3, l4, more;
  std::getline(in, header), std::getline(in, l1), std::getline(in, l2), std::getline(in, l3), std::getline(in, l4);
  CHECK(header.starts_with("#"));
  CHECK(l1 == "f Z.csv");
  CHECK(l2 == "d frames");
  CHECK(l3 == "f frames/frame_000001.png");
  CHECK(l4 == "f states.csv");
  CHECK_FALSE(std::getline(in, more));
  CHECK_FALSE(io::unproven_entry(dir));

  put(dir / "frames" / "notes.txt", "mine");
  REQUIRE(io::unproven_entry(dir));
  CHECK(*io::unproven_entry(dir) == "holds 'frames/notes.txt', which vipro did not write");
  fs::remove(dir / "frames" / "notes.txt");
  fs::remove(dir / "states.csv");
  fs::create_directory(dir / "states.csv");
  CHECK(*io::unproven_entry(dir) == "holds 'states.csv' as a folder, where vipro wrote a file");
  fs::remove(dir / "states.csv");
  fs::create_symlink("Z.csv", dir / "states.csv");
  CHECK(*io::unproven_entry(dir) == "holds 'states.csv' as neither a file nor a folder, where vipro wrote a file");
  fs::remove(dir / "states.csv");
  CHECK_FALSE(io::unproven_entry(dir));  // a listed entry that is gone proves nothing against the folder
  fs::permissions(dir / "frames", fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  CHECK(*io::unproven_entry(dir) == "holds 'frames' read-only, so vipro does not replace it (make it writable)");
  fs::permissions(dir / "frames", fs::perms::owner_write, fs::perm_options::add);
  fs::remove_all(dir);
}

TEST_CASE("a manifest naming anything outside its folder is not one vipro wrote, and removes nothing", "[io][manifest]") {
  const fs::path dir = fresh("vipro_test_manifest_escape");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  put(dir / "victim", "precious");
  for (const char* line : {"f ../victim", "f /etc/passwd", "f ./x", "f a//b", "x y", "f ", "d frames/"}) {
    put(out / io::manifest_name, (std::string("# vipro manifest 1\n") + line + "\n").c_str());
    INFO(line);
    REQUIRE(io::unproven_entry(out));
    CHECK(io::unproven_entry(out)->find("is not one vipro wrote (line 2)") != std::string::npos);
    CHECK_FALSE(io::remove_listed(out));
    CHECK(fs::exists(dir / "victim"));
    CHECK(fs::exists(out / io::manifest_name));
  }
  fs::remove_all(dir);
}

TEST_CASE("removal takes only the listed entries of the listed kind, and leaves the folder when more is in it", "[io][manifest]") {
  const fs::path dir = fresh("vipro_test_manifest_remove");
  fs::create_directories(dir / "frames");
  put(dir / "metrics.json", "{}");
  put(dir / "frames" / "frame_000001.png", "b");
  io::write_manifest(dir);
  const fs::path copy = fs::temp_directory_path() / "vipro_test_manifest_remove2";
  fs::remove_all(copy);
  fs::copy(dir, copy, fs::copy_options::recursive);
  CHECK(io::remove_listed(dir));  // everything listed: the folder goes
  CHECK_FALSE(fs::exists(dir));

  fs::remove(copy / "metrics.json");
  fs::create_directory(copy / "metrics.json");  // now a folder, where the manifest lists a file
  put(copy / "frames" / "notes.txt", "mine");
  CHECK_FALSE(io::remove_listed(copy));
  CHECK(fs::is_directory(copy / "metrics.json"));
  CHECK(fs::exists(copy / "frames" / "notes.txt"));
  CHECK_FALSE(fs::exists(copy / "frames" / "frame_000001.png"));
  CHECK(fs::exists(copy / io::manifest_name));  // kept with what is left: no later cleanup takes it for vipro's
  fs::remove_all(copy);
}

TEST_CASE("an empty folder is proof enough, a folder without a manifest holding anything is not", "[io][manifest]") {
  const fs::path dir = fresh("vipro_test_manifest_none");
  CHECK_FALSE(io::unproven_entry(dir));
  CHECK_FALSE(io::unproven_entry(dir / "absent"));
  put(dir / "metrics.json", "{}");
  CHECK(*io::unproven_entry(dir) == "holds 'metrics.json', which vipro did not write (the folder has no .vipro-manifest)");
  fs::remove_all(dir);
}

TEST_CASE("refuse_unless_regular: absent and regular pass, a FIFO, a folder, a link and a device do not", "[io]") {
  const fs::path dir = fresh("vipro_test_regular");
  CHECK_NOTHROW(io::refuse_unless_regular(dir / "absent"));
  put(dir / "file", "x");
  CHECK_NOTHROW(io::refuse_unless_regular(dir / "file"));
  REQUIRE(::mkfifo((dir / "fifo").c_str(), 0644) == 0);
  fs::create_symlink("file", dir / "link");
  CHECK_THROWS_AS(io::refuse_unless_regular(dir / "fifo"), io::OutputRefused);
  CHECK_THROWS_AS(io::refuse_unless_regular(dir / "link"), io::OutputRefused);
  CHECK_THROWS_AS(io::refuse_unless_regular(dir), io::OutputRefused);
  CHECK_THROWS_WITH(io::refuse_unless_regular("/dev/null"), Catch::Contains("/dev/null: exists and is a device"));
  fs::remove_all(dir);
}
