// network.edges_file with a .graphml file: the nodes and edges of its one <graph>, an edge's weight
// and delay from the <data> of the keys named (attr.name) "weight" and "delay", directed or not by
// the graph's edgedefault. GraphML is what Gephi, igraph and networkx exchange graphs in; it is
// small XML, read here by xml_scanner.cpp. Every error names the file's line and column.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "edges_file.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/scene/scene.hpp"
#include "xml_scanner.hpp"

namespace vipro::scene::detail {

namespace {

// GraphML nests five deep (graphml, graph, edge, data, yEd's drawing inside it): a file of a billion
// opening tags would otherwise keep a billion open elements
constexpr std::size_t max_depth = 256;
// tags (and edges) between two asks of the stop check (edges_file.hpp)
constexpr auto tag_stop_every = static_cast<std::size_t>(stop_check_every);

enum class Field { weight, delay, other };

struct Key {
  Field field = Field::other;
  std::optional<std::string> fallback;  // its <default>
};

struct RawEdge {
  std::string source, target;
  std::size_t at = 0;  // its '<'
  std::optional<std::string> weight, delay;
};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// a node id that is a plain index ("0", "17"; not "07" or "n3"), else nothing
std::optional<std::int64_t> index_of(std::string_view id) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), v);
  if (ec != std::errc() || end != id.data() + id.size() || v < 0 || v >= max_agents || (id.size() > 1 && id[0] == '0'))
    return std::nullopt;
  return v;
}

// the line and column of offsets that only grow: one pass over the text for all the edges
class LineCounter {
 public:
  explicit LineCounter(std::string_view text) : s_(text) {}
  std::pair<std::int64_t, std::int64_t> at(std::size_t offset) {
    for (; pos_ < offset; ++pos_)
      if (s_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
    return {line_, static_cast<std::int64_t>(offset - line_start_) + 1};
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0, line_start_ = 0;
  std::int64_t line_ = 1;
};

// the edges are checked once every node is known (links()): GraphML may name a node after its edge
class GraphmlReader {
 public:
  GraphmlReader(std::string_view text, const std::string& file, const ReaderBudget& budget)
      : text_(text), xml_(text, file, "network.edges_file"), budget_(budget) {}

  EdgesFile read() {
    XmlTag tag;
    std::string text;
    for (std::size_t tags = 1; xml_.next(tag, text); ++tags) {
      if (tags % tag_stop_every == 0) stop::throw_if_requested();
      if (tag.closing) close(tag, text);
      else open(tag);
    }
    if (!stack_.empty()) xml_.fail(open_at_.back(), "<" + std::string(stack_.back()) + "> is never closed");
    if (!seen_root_) xml_.fail(0, "no <graphml> element (is it a GraphML file?)");
    if (!graph_at_) xml_.fail(0, "no <graph> in the GraphML file");
    return links();
  }

 private:
  std::string_view parent() const { return stack_.empty() ? std::string_view() : stack_.back(); }

  const std::string& required(const XmlTag& tag, std::string_view name) {
    const std::string* v = tag.attribute(name);
    if (v == nullptr) xml_.fail(tag.at, "<" + std::string(tag.name) + "> needs the attribute " + std::string(name));
    return *v;
  }

  void open(const XmlTag& tag) {
    const std::string_view n = tag.name;
    if (stack_.empty() && seen_root_) xml_.fail(tag.at, "<" + std::string(n) + "> after the end of <graphml>");
    if (stack_.empty() && n != "graphml") xml_.fail(tag.at, "the root element is <" + std::string(n) + ">, not <graphml>");
    if (n == "graphml") {
      if (!stack_.empty()) xml_.fail(tag.at, "<graphml> inside another element");
      seen_root_ = true;
    } else if (n == "key" && parent() == "graphml") {
      open_key(tag);
    } else if (n == "graph") {
      if (parent() != "graphml") xml_.fail(tag.at, "a nested <graph> (inside a node or an edge) is not read");
      if (graph_at_) xml_.fail(tag.at, "a second <graph>: the file must hold one graph");
      graph_at_ = tag.at;
      const std::string& d = required(tag, "edgedefault");
      if (d != "directed" && d != "undirected")
        xml_.fail(tag.at, "edgedefault: expected \"directed\" or \"undirected\", found \"" + d.substr(0, 40) + "\"");
      directed_ = d == "directed";
    } else if (n == "node" && parent() == "graph") {
      const std::string& id = required(tag, "id");
      if (!node_.emplace(id, nodes_.size()).second) xml_.fail(tag.at, "the node '" + id.substr(0, 40) + "' is given twice");
      if (nodes_.size() >= static_cast<std::size_t>(max_agents))
        xml_.fail(tag.at, "more than " + std::to_string(max_agents) + " nodes");
      nodes_.push_back(id);
      node_bytes_ += id_bytes(id);
      if (budget_ && nodes_.size() % tag_stop_every == 0) budget_(node_bytes_);  // refused before it all is held
    } else if (n == "edge" && parent() == "graph") {
      open_edge(tag);
    } else if (n == "hyperedge") {
      xml_.fail(tag.at, "a <hyperedge> (a link of more than two agents) has no meaning here");
    } else if (n == "data" && parent() == "edge") {
      const std::string& k = required(tag, "key");
      const auto key = keys_.find(k);
      if (key == keys_.end()) xml_.fail(tag.at, "<data key=\"" + k.substr(0, 40) + "\">: no <key> of that id before it");
      data_field_ = key->second.field;
    }  // anything else (desc, port, a node's data, yEd's drawing) is kept out of the graph
    if (!tag.empty) {
      if (stack_.size() >= max_depth) xml_.fail(tag.at, "elements nested more than " + std::to_string(max_depth) + " deep");
      stack_.push_back(n);
      open_at_.push_back(tag.at);
    }
  }

  void close(const XmlTag& tag, const std::string& text) {
    if (stack_.empty() || stack_.back() != tag.name)
      xml_.fail(tag.at, "</" + std::string(tag.name) + "> closes " +
                            (stack_.empty() ? std::string("nothing") : "<" + std::string(stack_.back()) + ">"));
    stack_.pop_back();
    open_at_.pop_back();
    if (tag.name == "default" && parent() == "key" && current_key_) current_key_->fallback = text;
    if (tag.name == "key" && parent() == "graphml") current_key_ = nullptr;
    if (tag.name == "data" && parent() == "edge") {
      if (data_field_ == Field::weight) edges_.back().weight = text;
      if (data_field_ == Field::delay) edges_.back().delay = text;
      if (data_field_ != Field::other) edge_text_bytes_ += text_bytes(text);
      data_field_ = Field::other;
    }
  }

  void open_key(const XmlTag& tag) {
    const std::string& id = required(tag, "id");
    const std::string* for_what = tag.attribute("for");
    const std::string* name = tag.attribute("attr.name");
    Key k;
    if (name != nullptr && (for_what == nullptr || *for_what == "edge" || *for_what == "all")) {
      if (*name == "weight") k.field = Field::weight;
      if (*name == "delay") k.field = Field::delay;
    }
    if (k.field == Field::delay) has_delay_key_ = true;
    const auto [it, fresh] = keys_.emplace(id, k);
    if (!fresh) xml_.fail(tag.at, "the key '" + id.substr(0, 40) + "' is given twice");
    current_key_ = tag.empty ? nullptr : &it->second;
  }

  void open_edge(const XmlTag& tag) {
    RawEdge e{required(tag, "source"), required(tag, "target"), tag.at, {}, {}};
    if (const std::string* d = tag.attribute("directed"); d != nullptr && (*d == "true") != directed_)
      xml_.fail(tag.at, "an edge with directed=\"" + d->substr(0, 10) + "\" in a graph whose edgedefault is " +
                            (directed_ ? "directed" : "undirected") + ": mixed graphs are not read");
    edge_text_bytes_ += text_bytes(e.source) + text_bytes(e.target);
    edges_.push_back(std::move(e));
    if (budget_ && edges_.size() % tag_stop_every == 0) budget_(held_bytes());  // refused before it all is held
  }

  double weight_of(const RawEdge& e, const std::optional<std::string>& fallback) const {
    const std::optional<std::string>& given = e.weight ? e.weight : fallback;
    if (!given) return 1.0;
    const std::string_view s = trimmed(*given);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || v <= 0.0)
      xml_.fail(e.at, "weight: expected a finite number > 0, found '" + std::string(s.substr(0, 40)) + "'");
    return v;
  }

  std::int32_t delay_of(const RawEdge& e, const std::optional<std::string>& fallback) const {
    const std::optional<std::string>& given = e.delay ? e.delay : fallback;
    if (!given) xml_.fail(e.at, "this edge has no delay and the key delay no <default> (give every edge one)");
    const std::string_view s = trimmed(*given);
    double v = -1.0;  // networkx writes a whole delay as 3, or as 3.0 when it was a float
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !(v >= 0.0 && v <= static_cast<double>(max_delay)) ||
        v != std::floor(v))
      xml_.fail(e.at, "delay: expected a whole number of steps in 0.." + std::to_string(max_delay) + ", found '" +
                          std::string(s.substr(0, 40)) + "'");
    return static_cast<std::int32_t>(v);
  }

  std::optional<std::string> fallback(Field f) const {
    for (const auto& [id, k] : keys_)
      if (k.field == f && k.fallback) return k.fallback;
    return std::nullopt;
  }

  std::int32_t agent(const RawEdge& e, const std::string& id, bool all_indices) const {
    const auto it = node_.find(id);
    if (it == node_.end()) xml_.fail(e.at, "the edge names the node '" + id.substr(0, 40) + "', which is not in the graph");
    return static_cast<std::int32_t>(all_indices ? *index_of(id) : static_cast<std::int64_t>(it->second));
  }

  // nodes that are all plain indices keep them; others are numbered in the order of the file
  EdgesFile links() const {
    bool all_indices = true;
    for (const std::string& id : nodes_) all_indices = all_indices && index_of(id).has_value();
    EdgesFile out;
    out.directed = directed_;
    out.reader_bytes = held_bytes();
    // the links are made while the edges as read are still held: refused before they are
    const double links = static_cast<double>(edges_.size()) * (directed_ ? 1.0 : 2.0);
    if (budget_) budget_(out.reader_bytes + EdgesFile::bytes_for(links, has_delay_key_));
    for (const std::string& id : nodes_)
      out.top_index = std::max(out.top_index, static_cast<std::int32_t>(all_indices ? *index_of(id) : 0));
    if (!all_indices) out.top_index = static_cast<std::int32_t>(nodes_.size()) - 1;
    const std::optional<std::string> weight_default = fallback(Field::weight), delay_default = fallback(Field::delay);
    LineCounter where(text_);
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      if (k % tag_stop_every == tag_stop_every - 1) stop::throw_if_requested();
      const RawEdge& e = edges_[k];
      const std::int32_t from = agent(e, e.source, all_indices), to = agent(e, e.target, all_indices);
      if (from == to) xml_.fail(e.at, "the node '" + e.source.substr(0, 40) + "' cannot be its own neighbour");
      const double w = weight_of(e, weight_default);
      const auto [l, c] = where.at(e.at);
      // an undirected edge is both links, at the edge's place in the file
      for (const auto& [f, t] : {std::pair{from, to}, std::pair{to, from}}) {
        out.edges.push_back({t, f, w});
        out.lines.push_back(l);
        out.columns.push_back(c);
        if (has_delay_key_) out.delays.push_back(delay_of(e, delay_default));
        if (directed_) break;
      }
    }
    if (out.edges.empty()) xml_.fail(*graph_at_, "the graph has no edges");
    return out;
  }

  std::string_view text_;
  XmlScanner xml_;
  std::vector<std::string_view> stack_;  // the open elements
  std::vector<std::size_t> open_at_;
  bool seen_root_ = false;
  std::optional<std::size_t> graph_at_;
  bool directed_ = true;
  std::map<std::string, Key> keys_;
  Key* current_key_ = nullptr;
  Field data_field_ = Field::other;
  bool has_delay_key_ = false;
  // a node's id twice (the map's key, the list's entry), each a std::string and its heap beyond the
  // short-string buffer, and the map's node: its three links, colour and value, and malloc's header
  static double id_bytes(const std::string& id) {
    return 2.0 * (static_cast<double>(sizeof(std::string)) + text_bytes(id)) + 48.0;
  }
  // a string's heap beyond the short-string buffer, with malloc's header
  static double text_bytes(const std::string& s) { return s.size() > 15 ? static_cast<double>(s.size() + 1 + 16) : 0.0; }
  // the node ids, and the edges as read: each RawEdge (its capacity in the list) and its strings' heap
  double held_bytes() const {
    return node_bytes_ + static_cast<double>(edges_.capacity() * sizeof(RawEdge)) + edge_text_bytes_;
  }

  const ReaderBudget& budget_;
  std::map<std::string, std::size_t> node_;  // id -> its place in the file
  double node_bytes_ = 0.0;                  // what node_ and nodes_ hold (id_bytes each)
  std::vector<std::string> nodes_;
  std::vector<RawEdge> edges_;
  double edge_text_bytes_ = 0.0;  // the heap of edges_' strings (text_bytes each)
};

}  // namespace

EdgesFile read_graphml_file(const std::filesystem::path& file, std::string_view text, const ReaderBudget& budget) {
  return GraphmlReader(text, file.string(), budget).read();
}

}  // namespace vipro::scene::detail
