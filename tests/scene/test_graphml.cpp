// network.edges_file with a .graphml file: what GraphML writers put in a file is read (keys and
// their defaults, entities, CDATA, comments, prefixes, either quote, ids that are not indices), and
// what is wrong is refused at the GraphML file's line and column.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene_error.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

// the GraphML text as a file, and the scene line that reads it
std::string scene_of(const std::string& graphml, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() / ("vipro_test_graphml_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "g.graphml";
  std::ofstream(file, std::ios::binary) << graphml;
  return "[network]\ntopology = \"custom\"\nedges_file = \"" + file.string() + "\"\n" + extra;
}

// "from>to:weight:delay" for each link, receiver by receiver, in the graph's order
std::string links_of(const scene::Model& m) {
  const core::Graph& g = m.consensus.graph();
  const auto& delays = m.consensus.def().network.link_delay;
  std::string out;
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (std::size_t k = 0; k < g.neighbours(i).size(); ++k) {
      const auto e = static_cast<std::size_t>(g.offsets()[static_cast<std::size_t>(i)]) + k;
      char w[32];
      std::snprintf(w, sizeof w, "%g", g.weights(i)[k]);
      out += std::to_string(g.neighbours(i)[k]) + ">" + std::to_string(i) + ":" + w + ":" +
             std::to_string(delays.empty() ? m.consensus.delay() : delays[e]) + " ";
    }
  return out;
}

const std::string head = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n";

}  // namespace

TEST_CASE("a GraphML file's nodes, edges, weights and delays", "[scene][graphml]") {
  // what networkx, igraph and yEd write: comments, a prefixed element, single quotes, entities,
  // CDATA, a key's default, node data and ids that are names, numbered in the file's order
  const std::string text = head +
                           "  <!-- written by hand -->\n"
                           "  <key id='w' for='edge' attr.name='weight' attr.type='double'/>\n"
                           "  <key id=\"d\" for=\"edge\" attr.name=\"delay\" attr.type=\"long\"><default>4</default></key>\n"
                           "  <key id=\"label\" for=\"node\" attr.name=\"label\" attr.type=\"string\"/>\n"
                           "  <graph id=\"G\" edgedefault=\"directed\">\n"
                           "    <node id=\"b&amp;c\"><data key=\"label\">x &lt; y</data></node>\n"
                           "    <node id=\"a\"/><y:node id=\"prefixed\"/>\n"
                           "    <edge source=\"a\" target=\"b&amp;c\"><data key=\"w\"><![CDATA[2.5]]></data></edge>\n"
                           "    <edge source=\"b&#38;c\" target=\"a\"><data key=\"d\"> 7 </data></edge>\n"
                           "    <edge source=\"a\" target=\"prefixed\"/>\n"
                           "    <edge source=\"prefixed\" target=\"a\"/>\n"
                           "  </graph>\n</graphml>\n";
  const scene::Model m = scene::load_string(scene_of(text), "s.toml");
  CHECK(m.consensus.agents() == 3);  // b&c = 0, a = 1, prefixed = 2
  CHECK(m.consensus.graph().directed());
  CHECK(m.topology_label == "custom (directed)");
  CHECK(links_of(m) == "1>0:2.5:4 0>1:1:7 2>1:1:4 1>2:1:4 ");
}

TEST_CASE("an undirected GraphML edge is both links, and network.directed decides over edgedefault", "[scene][graphml]") {
  const std::string text = head +
                           "  <key id=\"d0\" for=\"edge\" attr.name=\"delay\" attr.type=\"int\"/>\n"
                           "  <graph edgedefault=\"undirected\">\n"
                           "    <node id=\"0\"/><node id=\"2\"/><node id=\"1\"/>\n"
                           "    <edge source=\"0\" target=\"2\"><data key=\"d0\">3</data></edge>\n"
                           "    <edge source=\"1\" target=\"2\"><data key=\"d0\">5</data></edge>\n"
                           "  </graph>\n</graphml>\n";
  const scene::Model m = scene::load_string(scene_of(text), "s.toml");
  CHECK(!m.consensus.graph().directed());
  CHECK(links_of(m) == "2>0:1:3 2>1:1:5 0>2:1:3 1>2:1:5 ");  // plain-index ids are the agents
  const scene::Model d = scene::load_string(scene_of(text, "directed = true\n"), "s.toml");
  CHECK(d.consensus.graph().directed());
  CHECK(links_of(d) == links_of(m));
  // one delay on every edge is the uniform delay, as a CSV's delay column
  const std::string uniform = head + "<key id=\"d0\" for=\"all\" attr.name=\"delay\" attr.type=\"int\"><default>6</default></key>"
                              "<graph edgedefault=\"undirected\"><node id=\"0\"/><node id=\"1\"/>"
                              "<edge source=\"0\" target=\"1\"/></graph></graphml>";
  const scene::Model u = scene::load_string(scene_of(uniform), "s.toml");
  CHECK(u.consensus.delay() == 6);
  CHECK(!u.consensus.def().network.active());
}

TEST_CASE("a bad GraphML file is refused at its line and column", "[scene][graphml]") {
  const auto error = [](const std::string& body, const std::string& extra = "") {
    return test::error_of(scene_of(head + body, extra));
  };
  const std::string nodes = "<graph edgedefault=\"directed\"><node id=\"0\"/><node id=\"1\"/>";
  CHECK(error(nodes + "<edge source=\"0\" target=\"1\"/></graph>") == "2:1: network.edges_file: <graphml> is never closed");
  CHECK(error(nodes + "<edge source=\"0\" target=\"1\"/></graph><graph edgedefault=\"directed\"></graph></graphml>") ==
        "3:96: network.edges_file: a second <graph>: the file must hold one graph");
  CHECK(error(nodes + "<edge source=\"0\" target=\"1\" directed=\"false\"/></graph></graphml>").find(
            "3:59: network.edges_file: an edge with directed=\"false\" in a graph whose edgedefault is directed") == 0);
  CHECK(error(nodes + "<hyperedge/></graph></graphml>").find("3:59: network.edges_file: a <hyperedge>") == 0);
  CHECK(error(nodes + "<edge source=\"0\" target=\"0\"/></graph></graphml>") ==
        "3:59: network.edges_file: the node '0' cannot be its own neighbour");
  CHECK(error(nodes + "<edge source=\"0\" target=\"1\"/><edge source=\"0\" target=\"1\"/></graph></graphml>") ==
        "3:88: network.edges_file: the link 0 -> 1 is given twice");
  CHECK(error("<graph edgedefault=\"sideways\"></graph></graphml>").find("3:1: network.edges_file: edgedefault: expected") == 0);
  CHECK(error("<graph edgedefault=\"directed\"><node id=\"a&bogus;\"/></graph></graphml>") ==
        "3:42: network.edges_file: unknown entity &bogus;");
  CHECK(error("<graph>") == "3:1: network.edges_file: <graph> needs the attribute edgedefault");
  CHECK(error("<graph edgedefault=\"directed\"><node id=\"0\"") == "3:31: network.edges_file: a tag that never ends");
  CHECK(error("<graph edgedefault=\"directed\"><!-- open").find("3:35: network.edges_file: a comment that never ends") == 0);
  // an undirected scene over a directed file needs every reverse, as for a CSV
  CHECK(error(nodes + "<edge source=\"0\" target=\"1\"/></graph></graphml>", "directed = false\n") ==
        "3:59: network.edges_file: the link 0 -> 1 has no reverse of the same weight (set network.directed = true for a "
        "directed graph)");
  CHECK(error(nodes + "</graph></graphml>") == "3:1: network.edges_file: the graph has no edges");
  fs::remove_all(fs::temp_directory_path() / ("vipro_test_graphml_" + std::to_string(::getpid())));
}

TEST_CASE("a GraphML file's node ids and edges count toward memory_limit_gib", "[scene][graphml][budget]") {
  // 20000 agents in a ring: the run itself needs about 3.5 MB, the ids (200 characters each, held
  // twice while the graph is built) about 11 MB more, the edges as read (two such ids each, in a
  // list of 32768 places) 14 MB more, about 0.027 GiB with the links; 5.4 MB passes the run alone
  const int n = 20000;
  const auto id = [](int i) { return std::string(190, 'n') + std::to_string(1000000000 + i); };
  std::string text = head + "<graph edgedefault=\"undirected\">\n";
  for (int i = 0; i < n; ++i) text += "<node id=\"" + id(i) + "\"/>\n";
  for (int i = 0; i < n; ++i) text += "<edge source=\"" + id(i) + "\" target=\"" + id((i + 1) % n) + "\"/>\n";
  text += "</graph></graphml>\n";
  const std::string scene = scene_of(text, "delay = 0\n");
  const std::string error = test::error_of(scene, {"memory_limit_gib=0.005"});
  INFO(error);
  CHECK(error.find("network: this run needs about 0.024") != std::string::npos);
  CHECK(error.find("their pairs, node ids), above memory_limit_gib = 0.005") != std::string::npos);
  CHECK(test::error_of(scene, {"memory_limit_gib=0.03"}) == "no error");
  fs::remove_all(fs::temp_directory_path() / ("vipro_test_graphml_" + std::to_string(::getpid())));
}
