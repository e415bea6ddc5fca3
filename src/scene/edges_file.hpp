#pragma once
// Internal: network.edges_file's CSV (edges_file.cpp), read before the graph is built from it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "sections.hpp"
#include "vipro/core/graph.hpp"

namespace vipro::scene::detail {

// lines, tags or links between two asks of the stop check, for both readers: a file of 4 million
// lines (58 MiB) takes seconds to read and check, and Ctrl-C must stop it there, not at its end
// (vipro.load from Python)
inline constexpr std::int64_t stop_check_every = 65536;

struct EdgesFile {
  std::vector<core::Edge> edges;      // one per line: information flows from -> to
  std::vector<std::int64_t> lines;    // the line each edge is on, for later errors
  std::vector<std::int64_t> columns;  // and its column
  std::vector<std::int32_t> delays;   // one per edge when the file has a delay column, else empty
  std::int32_t top_index = 0;         // the largest agent index named
  std::optional<bool> directed;       // GraphML's edgedefault (a CSV does not say)
  // GraphML: its node-id map and its edges as read (their ids and data as text), which the reader
  // holds until these links are made from them
  double reader_bytes = 0.0;

  // what these links hold (their capacity), beside the graph built from them
  double bytes() const {
    return static_cast<double>(edges.capacity() * sizeof(core::Edge) + lines.capacity() * sizeof(std::int64_t) +
                               columns.capacity() * sizeof(std::int64_t) + delays.capacity() * sizeof(std::int32_t));
  }
  // the same for `links` links, before they are made (`delays`: with a delay each)
  static double bytes_for(double links, bool delays) {
    return links * static_cast<double>(sizeof(core::Edge) + 2 * sizeof(std::int64_t) + (delays ? sizeof(std::int32_t) : 0));
  }
};

// read_custom_file's map of the links' (from, to) pairs, while the graph is built: a std::map node a
// link, its three links and colour (32 bytes), the pair and the link's index (16), and malloc's
// header and rounding (16)
inline constexpr double pair_map_bytes_per_link = 64.0;

// asked as a reader's memory grows (bytes it holds): throws when that is past the memory budget
using ReaderBudget = std::function<void(double)>;

// the file's links in the file's order, a .graphml file's (graphml_file.cpp) or a CSV's; an
// InputError at its line and column (file, header, values) when it is bad
EdgesFile read_edges_file(const std::filesystem::path& file, const ReaderBudget& budget = {});
// a GraphML document's links: an undirected edge is its two links, one after the other
EdgesFile read_graphml_file(const std::filesystem::path& file, std::string_view text, const ReaderBudget& budget = {});

// topology = "custom" with network.edges_file (relative to the scene file): the graph into out, and
// the file's delays: one that every link shares becomes out.delay, different ones
// out.file_link_delays (CSR order, for read_links). guard(agents, links, delay, reader bytes) checks
// the memory, with what reading holds counted (the links as read and the map of their pairs; a
// GraphML file's node ids and edges); asked while it reads too, and before the map is made.
// directed_given: network.directed when the scene gives it, else the file's (GraphML) or false
void read_custom_file(Section& net, NetworkParse& out, std::optional<std::int64_t> agents,
                      std::optional<bool> directed_given,
                      const std::function<void(double, double, std::int32_t, double)>& guard);

}  // namespace vipro::scene::detail
