// network.edges_file: the links of a custom topology from a CSV file, the `from,to[,weight][,delay]`
// that a run's graph.csv is, so one run's graph (with its weights and per-link delays) feeds
// another. Every error names the CSV file's line and column, as a scene's errors do.
#include "edges_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cctype>
#include <cstring>
#include <fstream>
#include <string_view>
#include <map>
#include <system_error>
#include <utility>

#include "vipro/core/stop.hpp"
#include "vipro/scene/error.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

namespace {

namespace fs = std::filesystem;
constexpr std::uintmax_t max_edges_file_bytes = 1u << 30;  // 1 GiB: ~40 million links, beyond any graph
constexpr std::streamsize read_chunk = 8 << 20;  // bytes read between two asks

std::string read_whole(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(name, 0, 0, fs::exists(file, ec) ? "network.edges_file: not a regular file"
                                                      : "network.edges_file: no such file");
  if (fs::file_size(file, ec) > max_edges_file_bytes)
    throw InputError(name, 0, 0, "network.edges_file: larger than 1 GiB");
  std::ifstream in(file, std::ios::binary);
  std::string text;
  while (in) {
    stop::throw_if_requested();
    const std::size_t had = text.size();
    text.resize(had + static_cast<std::size_t>(read_chunk));
    in.read(text.data() + had, read_chunk);
    text.resize(had + static_cast<std::size_t>(in.gcount()));
  }
  if (!in.eof()) throw InputError(name, 0, 0, std::string("network.edges_file: cannot read it: ") + std::strerror(errno));
  return text;
}

// one line's fields and the 1-based column each starts at
struct Fields {
  std::vector<std::string_view> text;
  std::vector<std::int64_t> column;
};

// At most five fields: a line has four at most (from,to,weight,delay), and the fifth, holding the
// rest of the line, is enough to refuse it; splitting a line of millions of commas would not be.
constexpr std::size_t max_fields = 5;

Fields split(std::string_view line) {
  Fields f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = f.text.size() + 1 == max_fields ? std::string_view::npos : line.find(',', start);
    f.text.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    f.column.push_back(static_cast<std::int64_t>(start) + 1);
    if (comma == std::string_view::npos) return f;
    start = comma + 1;
  }
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(std::int64_t line, std::int64_t column, const std::string& message) const {
    throw InputError(file_, line, column, "network.edges_file: " + message);
  }
  std::int64_t integer(std::string_view s, std::int64_t line, std::int64_t column, std::int64_t hi,
                       const char* what) const {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0 || v > hi)
      fail(line, column, std::string(what) + ": expected an integer in 0.." + std::to_string(hi) + ", found '" +
                             std::string(s.substr(0, 40)) + "'");
    return v;
  }
  double weight(std::string_view s, std::int64_t line, std::int64_t column) const {
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || v <= 0.0)
      fail(line, column, "weight: expected a finite number > 0, found '" + std::string(s.substr(0, 40)) + "'");
    return v;
  }

 private:
  std::string file_;
};

}  // namespace

EdgesFile read_edges_file(const fs::path& file, const ReaderBudget& budget) {
  const std::string text = read_whole(file);
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension == ".graphml") return read_graphml_file(file, text, budget);
  const Reader r(file.string());
  EdgesFile out;
  bool has_weight = false, has_delay = false;
  std::size_t columns = 0;
  std::int64_t line_no = 0;
  // a spreadsheet's "CSV UTF-8" starts with a byte-order mark; it is no part of the header
  const std::size_t bom = std::string_view(text).starts_with("\xEF\xBB\xBF") ? 3 : 0;
  for (std::size_t pos = bom; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (++line_no % stop_check_every == 0) stop::throw_if_requested();
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // a CSV saved with CRLF
    if (line.empty()) continue;
    const Fields f = split(line);
    if (columns == 0) {  // the header: from,to, then weight and delay when present, in that order
      const auto at = [&](std::size_t i, std::string_view name) { return f.text.size() > i && f.text[i] == name; };
      if (!at(0, "from") || !at(1, "to"))
        r.fail(line_no, 1, "the first line must be the header from,to[,weight][,delay] (a run's graph.csv)");
      std::size_t i = 2;
      if ((has_weight = at(i, "weight"))) ++i;
      if ((has_delay = at(i, "delay"))) ++i;
      if (f.text.size() != i)
        r.fail(line_no, f.column[i], "unknown column '" + std::string(f.text[i].substr(0, 40)) +
                                         "' (the columns are from,to[,weight][,delay])");
      columns = i;
      continue;
    }
    if (f.text.size() != columns)
      r.fail(line_no, f.text.size() > columns ? f.column[columns] : static_cast<std::int64_t>(line.size()) + 1,
             "expected " + std::to_string(columns) + " values, found " +
                 (f.text.size() == max_fields ? "more than 4" : std::to_string(f.text.size())));
    const auto from = static_cast<std::int32_t>(r.integer(f.text[0], line_no, f.column[0], max_agents - 1, "from"));
    const auto to = static_cast<std::int32_t>(r.integer(f.text[1], line_no, f.column[1], max_agents - 1, "to"));
    if (from == to) r.fail(line_no, f.column[0], "agent " + std::to_string(from) + " cannot be its own neighbour");
    const double w = has_weight ? r.weight(f.text[2], line_no, f.column[2]) : 1.0;
    if (has_delay) {
      const std::size_t d = has_weight ? 3 : 2;
      out.delays.push_back(static_cast<std::int32_t>(r.integer(f.text[d], line_no, f.column[d], max_delay, "delay")));
    }
    out.edges.push_back({to, from, w});
    out.lines.push_back(line_no);
    out.columns.push_back(1);
    out.top_index = std::max({out.top_index, from, to});
  }
  if (columns == 0) r.fail(0, 0, "empty (expected the header from,to[,weight][,delay] and a line per link)");
  if (out.edges.empty()) r.fail(line_no, 1, "no links after the header");
  return out;
}

void read_custom_file(Section& net, NetworkParse& out, std::optional<std::int64_t> agents,
                      std::optional<bool> directed_given,
                      const std::function<void(double, double, std::int32_t, double)>& guard) {
  // relative to the scene file, as physics.map.image is
  fs::path file(net.text("edges_file", ""));
  if (file.is_relative() && net.origin_file() != "<default>" && !net.origin_file().starts_with("<"))
    file = fs::path(net.origin_file()).parent_path() / file;
  std::error_code ec;
  if (!fs::exists(file, ec))  // said at the scene's key: the path is the scene's mistake
    net.fail("edges_file", "network.edges_file: no such file: " + file.string());
  const EdgesFile ef = read_edges_file(file, [&](double bytes) { guard(0.0, 0.0, 0, bytes); });
  const bool directed = directed_given.value_or(ef.directed.value_or(false));
  const Reader r(file.string());
  out.agents = static_cast<std::int32_t>(agents.value_or(ef.top_index + 1));
  // beside the graph: the file's links, with the map of their pairs made here or, earlier, what the
  // reader held while it made them (a GraphML file's nodes and edges as read), whichever is larger;
  // asked before the map is made
  const double links = static_cast<double>(ef.edges.size());
  const double held = ef.bytes() + std::max(ef.reader_bytes, pair_map_bytes_per_link * links);
  guard(out.agents, links, out.delay, held);
  std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> seen;  // (from, to) -> its edge
  for (std::size_t e = 0; e < ef.edges.size(); ++e) {
    if (static_cast<std::int64_t>(e) % stop_check_every == stop_check_every - 1) stop::throw_if_requested();
    const core::Edge& l = ef.edges[e];
    if (std::max(l.from, l.to) >= out.agents)
      r.fail(ef.lines[e], ef.columns[e], "agent " + std::to_string(std::max(l.from, l.to)) + " is not among the " +
                                 std::to_string(out.agents) + " agents (network.agents)");
    if (!seen.emplace(std::pair{l.from, l.to}, e).second)
      r.fail(ef.lines[e], ef.columns[e], "the link " + std::to_string(l.from) + " -> " + std::to_string(l.to) + " is given twice");
  }
  if (!directed)
    for (std::size_t e = 0; e < ef.edges.size(); ++e) {
      if (static_cast<std::int64_t>(e) % stop_check_every == stop_check_every - 1) stop::throw_if_requested();
      const core::Edge& l = ef.edges[e];
      const auto back = seen.find({l.to, l.from});
      if (back == seen.end() || ef.edges[back->second].weight != l.weight)  // delays may differ by direction
        r.fail(ef.lines[e], ef.columns[e], "the link " + std::to_string(l.from) + " -> " + std::to_string(l.to) +
                                   " has no reverse of the same weight (set network.directed = true for a "
                                   "directed graph)");
    }
  try {
    // the file's order, not sorted: a run's graph.csv gives back the rows (and so the draws) of its run
    out.graph = core::Graph::from_links(out.agents, ef.edges, directed, core::Topology::custom);
  } catch (const core::GraphError& e) {
    net.fail("edges_file", std::string("network: ") + e.what());
  }
  if (ef.delays.empty()) return;
  if (net.has("delay"))
    net.fail("delay", "network.delay and the delay column of network.edges_file exclude each other");
  // each link's delay in the graph's CSR order (receiver, then its senders in the file's order)
  std::vector<std::int32_t> delays(static_cast<std::size_t>(out.graph.edge_count()));
  for (std::int32_t i = 0; i < out.graph.agents(); ++i) {
    const auto nb = out.graph.neighbours(i);
    for (std::size_t k = 0; k < nb.size(); ++k)
      delays[static_cast<std::size_t>(out.graph.offsets()[static_cast<std::size_t>(i)]) + k] =
          ef.delays[seen.at({nb[k], i})];
  }
  if (std::all_of(delays.begin(), delays.end(), [&](std::int32_t d) { return d == delays.front(); })) {
    out.delay = delays.front();  // the uniform delay a run of one delay writes: the same run again
    guard(out.agents, links, out.delay, held);
  } else {
    out.file_link_delays = std::move(delays);
  }
}

}  // namespace vipro::scene::detail
