// docs/scenes.md documents every key the loader reads, and no key it does not: the loader's own
// list (Model::keys_read, over every scene in the repository) against the reference's table.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "vipro/scene/scene.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The keys of docs/scenes.md's table. A row `| **[network]** |` opens a section; a row whose
// first cell is `[network.radio]` or `[[network.link]]` names a table (itself a key) and, for a
// plain table, prefixes the rows after it up to the next section; every other back-quoted name in
// a first cell is a key of the current prefix.
std::set<std::string> documented_keys(const std::string& markdown) {
  std::set<std::string> keys;
  std::string section, prefix;
  std::istringstream lines(markdown);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| ", 0) != 0 || line.rfind("| key ", 0) == 0 || line.rfind("| ---", 0) == 0) continue;
    const std::string first = line.substr(2, line.find(" |", 2) - 2);
    if (first.rfind("**[", 0) == 0) {
      section = first.substr(3, first.find("]**") - 3);
      prefix = section;
      keys.insert(section);  // a section is a key too ([network] = ... in a file must be a table)
      continue;
    }
    for (std::size_t open = first.find('`'); open != std::string::npos; open = first.find('`', open)) {
      const std::size_t close = first.find('`', open + 1);
      if (close == std::string::npos) break;
      const std::string name = first.substr(open + 1, close - open - 1);
      open = close + 1;
      if (name.rfind("[[", 0) == 0) {
        keys.insert(name.substr(2, name.size() - 4));
      } else if (name.rfind("[", 0) == 0) {
        prefix = name.substr(1, name.size() - 2);
        keys.insert(prefix);
      } else {
        keys.insert(prefix.empty() ? name : prefix + "." + name);
      }
    }
  }
  return keys;
}

// every key the loader asked for, over every scene file in the repository
std::set<std::string> keys_the_loader_reads() {
  std::set<std::string> keys;
  for (const char* folder : {"scenes", "tests/cli/good"}) {
    const fs::path root = fs::path(VIPRO_SOURCE_DIR) / folder;
    if (!fs::exists(root)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (!e.is_regular_file() || e.path().extension() != ".toml") continue;
      try {
        const scene::Model m = scene::load_file(e.path());
        keys.insert(m.keys_read.begin(), m.keys_read.end());
      } catch (const InputError&) {
        // a scene meant to fail (tests/cli/good holds some that fail their expectations only)
      }
    }
  }
  const scene::Model d = scene::load_default();
  keys.insert(d.keys_read.begin(), d.keys_read.end());
  return keys;
}

}  // namespace

TEST_CASE("docs/scenes.md documents every key the loader reads, and only those", "[scene][docs]") {
  const std::set<std::string> documented = documented_keys(read_all(fs::path(VIPRO_SOURCE_DIR) / "docs/scenes.md"));
  const std::set<std::string> read = keys_the_loader_reads();
  REQUIRE(documented.size() > 100);  // the table was found and parsed
  for (const std::string& k : read) {
    INFO("the loader reads '" << k << "': add it to docs/scenes.md");
    CHECK(documented.count(k) == 1);
  }
  for (const std::string& k : documented) {
    INFO("docs/scenes.md documents '" << k << "', which no scene in scenes/ or tests/cli/good makes the loader "
         "read: a key that does not exist, or one that needs a scene using it");
    CHECK(read.count(k) == 1);
  }
}

TEST_CASE("the key list of a scene names the keys of its sections", "[scene][docs]") {
  const scene::Model m = scene::load_string("[network]\ndelay = 3\n", "s.toml");
  const std::set<std::string> keys(m.keys_read.begin(), m.keys_read.end());
  CHECK(keys.count("network.delay") == 1);
  CHECK(keys.count("gain.mode") == 1);  // asked for whether or not the file has it
  CHECK(keys.count("network.dealy") == 0);
}
