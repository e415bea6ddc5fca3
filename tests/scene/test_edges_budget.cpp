// network.edges_file and memory_limit_gib: what reading the file holds beside the graph counts, a
// CSV's links and the map of their (from, to) pairs, a GraphML file's edges as read, so that a
// limit the run alone fits refuses the load of a file that holds more.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene_error.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

constexpr int agents = 20000;  // a ring: 40000 links

fs::path written(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("vipro_test_edges_budget_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

std::string scene_of(const fs::path& file) {
  return "steps = 1\n[network]\ntopology = \"custom\"\nedges_file = \"" + file.string() + "\"\ndelay = 0\n";
}

}  // namespace

TEST_CASE("a CSV edges file's links and their pair map count toward memory_limit_gib", "[scene][budget]") {
  std::string csv = "from,to\n";
  for (int i = 0; i < agents; ++i) {
    const std::string a = std::to_string(i), b = std::to_string((i + 1) % agents);
    csv += a + "," + b + "\n" + b + "," + a + "\n";
  }
  const std::string scene = scene_of(written("ring.csv", csv));
  // the run alone: history (2 rows), three copies of x(0) and 40 B a link, 2.5 MB; the links as
  // read (32 B each, in arrays of 65536 places) 2.1 MB and their pair map (64 B each) 2.6 MB more
  const std::string error = test::error_of(scene, {"memory_limit_gib=0.005"});
  INFO(error);
  CHECK(error.find("network: this run needs about 0.00672 GiB") != std::string::npos);
  CHECK(error.find("their pairs, node ids), above memory_limit_gib = 0.005") != std::string::npos);
  CHECK(test::error_of(scene, {"memory_limit_gib=0.007"}) == "no error");
  fs::remove_all(written("ring.csv", "").parent_path());
}

TEST_CASE("a GraphML file's edges as read count toward memory_limit_gib", "[scene][graphml][budget]") {
  std::string text = "<?xml version=\"1.0\"?>\n<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n"
                     "<graph edgedefault=\"undirected\">\n";
  for (int i = 0; i < agents; ++i) text += "<node id=\"" + std::to_string(i) + "\"/>\n";
  for (int i = 0; i < agents; ++i)
    text += "<edge source=\"" + std::to_string(i) + "\" target=\"" + std::to_string((i + 1) % agents) + "\"/>\n";
  text += "</graph></graphml>\n";
  const std::string scene = scene_of(written("ring.graphml", text));
  // short ids hold no heap: the nodes 2.2 MB and the edges as read (152 B each, in a list of 32768
  // places) 5 MB, with the links made from them 8.5 MB, refused before the links are made; then
  // the run's 2.5 MB beside the links and the larger of that or the pair map, 11.9 MB
  const std::string error = test::error_of(scene, {"memory_limit_gib=0.006"});
  INFO(error);
  CHECK(error.find("network: this run needs about 0.00792 GiB") != std::string::npos);
  CHECK(test::error_of(scene, {"memory_limit_gib=0.0105"}).find("needs about 0.0111 GiB") != std::string::npos);
  CHECK(test::error_of(scene, {"memory_limit_gib=0.012"}) == "no error");
  fs::remove_all(written("ring.graphml", "").parent_path());
}
