// A large network.edges_file is read with the stop check asked as it goes (every 65536 lines or
// tags): Ctrl-C during vipro.load of a 58 MiB file stops it there, not at the file's end. Each
// file below is bad on its last line, so a reader that did not ask would throw InputError there.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "vipro/core/stop.hpp"
#include "vipro/scene/error.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

// a check that asks to stop, installed for one scope
struct StopAsked {
  StopAsked() { stop::install([] { return true; }); }
  ~StopAsked() { stop::install(nullptr); }
};

constexpr int links = 100000;  // lines of the CSV; the GraphML has a node and an edge tag for each

fs::path written(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("vipro_test_edges_stop_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

std::string scene_of(const fs::path& file) {
  return "[network]\ntopology = \"custom\"\ndirected = true\nedges_file = \"" + file.string() + "\"\n";
}

}  // namespace

TEST_CASE("a stop asked while a large edges file is read ends the load there", "[scene][stop]") {
  std::string csv = "from,to\n";
  for (int i = 0; i < links; ++i) csv += std::to_string(i) + "," + std::to_string(i + 1) + "\n";
  csv += "0,x\n";  // bad, at the end
  const fs::path csv_file = written("big.csv", csv);

  std::string graphml = "<?xml version=\"1.0\"?>\n<graphml>\n<graph edgedefault=\"directed\">\n";
  for (int i = 0; i <= links; ++i) graphml += "<node id=\"" + std::to_string(i) + "\"/>\n";
  for (int i = 0; i < links; ++i)
    graphml += "<edge source=\"" + std::to_string(i) + "\" target=\"" + std::to_string(i + 1) + "\"/>\n";
  graphml += "<edge source=\"0\" target=\"nowhere\"/>\n</graph>\n</graphml>\n";  // bad, at the end
  const fs::path graphml_file = written("big.graphml", graphml);

  for (const fs::path& file : {csv_file, graphml_file}) {
    INFO(file);
    {
      const StopAsked asked;
      CHECK_THROWS_AS(scene::load_string(scene_of(file), "big.toml"), Stopped);
    }
    // without the stop, the same load reads to the end and refuses the last line
    CHECK_THROWS_AS(scene::load_string(scene_of(file), "big.toml"), InputError);
  }
  fs::remove_all(csv_file.parent_path());
}
