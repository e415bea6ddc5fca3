// Output files: written under a temporary name of their own, committed or left as nothing (or as
// a partial file to resume), with the permissions the umask gives.
#include <sys/stat.h>

#include <array>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "vipro/io/files.hpp"

using namespace vipro;

TEST_CASE("a temporary name prepared by someone else is never followed", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_symlink";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "victim") << "keep"; }
  std::filesystem::create_symlink(dir / "victim", dir / ".out.txt.tmp");  // the old predictable name
  {
    io::AtomicFile f(dir / "out.txt");
    f.write("new");
    f.commit();
  }
  std::ifstream victim(dir / "victim");
  std::string kept;
  victim >> kept;
  CHECK(kept == "keep");
  CHECK_FALSE(std::filesystem::is_symlink(dir / "out.txt"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a resumable file keeps its partial file on failure and continues after its kept bytes", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto partial = dir / "out.csv.partial";
  {
    io::AtomicFile f(dir / "out.csv", {.partial = partial, .keep_bytes = 0});
    f.write("a\nb\nhalf");
    f.flush();
  }  // not committed: the partial file stays for a resume
  CHECK(std::filesystem::file_size(partial) == 8);
  CHECK_FALSE(std::filesystem::exists(dir / "out.csv"));
  {
    io::AtomicFile f(dir / "out.csv", {.partial = partial, .keep_bytes = 4});  // "a\nb\n"
    f.write("c\n");
    f.commit();
  }
  std::ifstream in(dir / "out.csv", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "a\nb\nc\n");
  CHECK_FALSE(std::filesystem::exists(partial));
  std::filesystem::remove_all(dir);
}

TEST_CASE("an output file that is not committed leaves nothing under its final name", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_atomic";
  std::filesystem::create_directories(dir);
  std::filesystem::path temp;
  {
    io::AtomicFile f(dir / "out.txt");
    f.write("half");
    temp = f.temp_path();
    CHECK(temp.parent_path() == dir);
    CHECK(temp.filename().string().rfind(".out.txt.", 0) == 0);
    CHECK(std::filesystem::exists(temp));
  }
  CHECK_FALSE(std::filesystem::exists(dir / "out.txt"));
  CHECK_FALSE(std::filesystem::exists(temp));
  CHECK_THROWS_AS(io::AtomicFile(dir / "no" / "such" / "dir.txt"), io::OutputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("outputs get the permissions the umask gives, not the private ones of their temporary names", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_modes";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const mode_t mask = ::umask(0);  // the process' own (vipro reads it once, at start-up)
  ::umask(mask);
  {
    io::OutputFolder folder(dir / "out", std::array<std::string_view, 1>{"a.txt"});
    io::AtomicFile f(folder.staging() / "a.txt");
    f.write("x");
    f.commit();
    folder.commit();
  }
  struct stat st {};
  REQUIRE(::stat((dir / "out" / "a.txt").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == (0666 & ~mask));
  REQUIRE(::stat((dir / "out").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == (0777 & ~mask));
  std::filesystem::remove_all(dir);
}
