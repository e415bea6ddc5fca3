// graph.graphml ([output] graph_format = "graphml"): the links graph.csv holds, as GraphML, which
// Gephi, igraph and networkx read (networkx.read_graphml gives a Graph or a DiGraph with the
// weight and delay of every edge). network.edges_file reads it back (src/scene/graphml_file.cpp).
#include <algorithm>
#include <charconv>
#include <map>
#include <utility>

#include "vipro/io/writers.hpp"

namespace vipro::io {

namespace {

void append_integer(std::string& out, std::int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_edge(std::string& out, const GraphLink& l) {
  out += "    <edge source=\"";
  append_integer(out, l.from);
  out += "\" target=\"";
  append_integer(out, l.to);
  out += "\"><data key=\"weight\">";
  append_number(out, l.weight);
  out += "</data><data key=\"delay\">";
  append_integer(out, l.delay);
  out += "</data></edge>\n";
}

// an undirected graph's links once per pair (the lower index first, pairs in increasing order), when
// each pair's two directions share their delay; else nothing: drawn delays may differ by direction,
// and then the graph is written as the directed links it runs on
std::vector<GraphLink> undirected_pairs(const core::Graph& g, const std::vector<GraphLink>& links) {
  if (g.directed()) return {};
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> delay;
  for (const GraphLink& l : links) delay.emplace(std::pair{l.from, l.to}, l.delay);
  std::vector<GraphLink> pairs;
  for (const GraphLink& l : links) {
    const auto back = delay.find({l.to, l.from});
    if (back == delay.end() || back->second != l.delay) return {};
    if (l.from < l.to) pairs.push_back(l);
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const GraphLink& a, const GraphLink& b) { return std::pair{a.from, a.to} < std::pair{b.from, b.to}; });
  return pairs;
}

}  // namespace

std::string graph_graphml(const scene::Model& model) {
  const core::Graph& g = model.consensus.graph();
  const std::vector<GraphLink> links = graph_links(model);
  const std::vector<GraphLink> pairs = undirected_pairs(g, links);
  const bool undirected = !pairs.empty();
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\" "
      "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns "
      "http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">\n"
      "  <key id=\"weight\" for=\"edge\" attr.name=\"weight\" attr.type=\"double\"/>\n"
      "  <key id=\"delay\" for=\"edge\" attr.name=\"delay\" attr.type=\"int\"/>\n";
  out += undirected ? "  <graph id=\"G\" edgedefault=\"undirected\">\n" : "  <graph id=\"G\" edgedefault=\"directed\">\n";
  for (std::int32_t i = 0; i < g.agents(); ++i) {
    out += "    <node id=\"";
    append_integer(out, i);
    out += "\"/>\n";
  }
  for (const GraphLink& l : undirected ? pairs : links) append_edge(out, l);
  out += "  </graph>\n</graphml>\n";
  return out;
}

}  // namespace vipro::io
