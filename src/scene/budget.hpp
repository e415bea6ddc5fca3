#pragma once
// Internal: what a run will take, estimated from the scene before anything is allocated or
// written, so that a run that would not fit is refused at its scene position instead of failing
// half-way. The delay history's size is the core's own formula (core::History::bytes).

#include <cstdint>
#include <string>

namespace vipro::scene::detail {

struct MemoryNeed {
  double agents = 0.0;
  std::int32_t dimensions = 1;
  std::int32_t history_depth = 0;  // H
  double links = 0.0;              // directed links of the graph, with its build lists
  double link_window = 0.0;        // per-link network: the exchange's window (H + 1), 0 without
  bool windowed = false;           // per-link network: the windowed exchange runs (core::exchange_kind)
  double reader_bytes = 0.0;       // what the edges file's reader holds while the graph is built
  // a split run keeps every agent's rows on every rank (the disk radio: src/distributed/disk_run)
  bool whole_rows_per_rank = false;
};
// bytes: the history, three more copies of x(0), the graph, and per link the network's state
double memory_bytes(const MemoryNeed& need);

// What one link costs, by the exchange that keeps it (link_bytes.cpp; docs/limits.md, "What a
// link costs", has each figure against the peak RSS it was measured by):
//   graph:    a fixed graph without a per-link network: its CSR and build lists;
//   windowed: a per-link network's windowed exchange (core::exchange_kind), whatever the window;
//   general:  the general exchange, whose calendar holds a send step per step of the window;
//   disk:     topology "disk": the exchange's arrays, the radio's pairs and candidates, and with
//             jitter the messages in flight, listed by arrival step.
enum class LinkKind { graph, windowed, general, disk };
struct LinkCost {
  LinkKind kind = LinkKind::graph;
  std::int32_t dimensions = 1;  // D: a link holds D values (and D of the receiver's own with keep_own)
  double window = 0.0;          // H + 1 (general, disk)
  bool keep_own = false;        // disk: network.model = "full" reads the receiver's own value at the send step
  bool lists = false;           // disk: messages in flight in lists (jitter, or H >= 64), not a word a link
};
double link_bytes(const LinkCost& cost);
double gib(double bytes);
// Over R > 1 MPI ranks (a split run, docs/distributed.md) each rank first loads the whole model,
// the graph and x(0) (`load`), and drops it before it allocates its block's history: then it holds
// the history of the largest block, ⌈N / R⌉ agents, x(0) of it and its share of the links (`run`;
// the few halo agents a block hears from the others are not counted). A rank needs the larger.
// A split disk run holds every agent's history and x(0) on every rank, and only its share of the
// links (whole_rows_per_rank): ranks then do not shrink its rows.
struct RankMemory {
  double load = 0.0, run = 0.0;
  double bytes() const { return load > run ? load : run; }
};
RankMemory rank_memory(const MemoryNeed& need, int ranks);  // ranks 1: the single process's, all `run`
// the fewest ranks (from `from` on) a rank of which needs at most limit_bytes, or 0 when no number
// of ranks does (the load alone is above it, or blocks would hold fewer than 2 agents)
int ranks_needed(const MemoryNeed& need, double limit_bytes, int from = 1);

struct OutputNeed {
  std::int64_t steps = 0, every = 1;      // output.every
  double agents = 0.0;
  std::int32_t dimensions = 1;
  bool states = false, robots = false;    // states.csv; robots.csv (physics on)
  bool network = false;                   // network.csv (a radio or link_timeout)
  bool messages = false;                  // messages.csv (output.messages on a per-link network)
  bool placed = false;                    // its rows carry the radio's positions
  double links = 0.0;                     // directed links: one message each per step, at most
  bool frames = false;                    // render.frames (render on)
  std::int64_t frame_every = 1;
  std::int32_t width = 0, height = 0;
  double graph_links = 0.0;               // graph.csv's rows (0: not written; io::graph_file_wanted)
  bool graphml = false;                   // written as graph.graphml instead
  bool unit_weights = true;               // every weight prints as 1 (else up to 17 digits)
};
struct OutputEstimate {
  double bytes = 0.0;
  std::string largest;  // the file or folder that takes most of it
};
OutputEstimate output_bytes(const OutputNeed& need);

}  // namespace vipro::scene::detail
