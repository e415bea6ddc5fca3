#pragma once
// What a run records ([output]).

#include <cstdint>

namespace vipro::io {

// graph.csv: "auto" writes it where it says something a scene does not (custom graphs, and the
// generated graphs of up to graph_csv_auto_links links without a radio); true always, false never
enum class GraphOutput { automatic, always, never };
// the run's graph file: graph.csv, or graph.graphml (the same links, for Gephi, igraph, networkx)
enum class GraphFormat { csv, graphml };
inline constexpr std::int64_t graph_csv_auto_links = 100000;
// whether a run writes its graph file under `graph`: "auto" for a custom graph, or a generated one
// without a radio and with at most graph_csv_auto_links links (io::graph_csv_wanted; the output
// budget asks it too, before the run)
inline bool graph_file_wanted(GraphOutput graph, bool custom, bool radio, std::int64_t links) {
  if (graph != GraphOutput::automatic) return graph == GraphOutput::always;
  return custom || (!radio && links <= graph_csv_auto_links);
}

struct OutputDef {
  bool states = true;       // false: metrics only (large-N runs)
  bool robots = true;       // robots.csv when the physics runs
  bool messages = false;    // messages.csv: every message of a per-link network (trace)
  bool network = true;      // network.csv: the connectivity per step (with a radio or link_timeout)
  std::int64_t every = 1;   // keep every n-th row of states.csv; >= 1 (metrics use every step)
  GraphOutput graph = GraphOutput::automatic;
  GraphFormat graph_format = GraphFormat::csv;
};

}  // namespace vipro::io
