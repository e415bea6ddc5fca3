#pragma once
// One run split over R processes (docs/distributed.md): rank r owns the contiguous block of agents
// [N r / R, N (r + 1) / R) and holds, beside it, a halo: the other blocks' agents its own agents
// hear. This is the pure part (no MPI): who owns whom, which values go to which rank, and the
// rank's local graph. Ring, path and custom graphs split by index; a grid is numbered row by row,
// so its blocks are bands of rows.

#include <cstdint>
#include <vector>

#include "vipro/core/graph.hpp"

namespace vipro::distributed {

struct Block {
  std::int32_t begin = 0, end = 0;  // agents [begin, end)
  std::int32_t size() const { return end - begin; }
};

// rank r's block of n agents over `ranks` ranks; blocks differ in size by one agent at most
Block block_of(std::int32_t agents, int rank, int ranks);
// the rank whose block holds agent i
int owner_of(std::int32_t agent, std::int32_t agents, int ranks);

// What one rank exchanges with one other rank, in local agent ids (the block's agents are
// 0 .. size-1 in index order, the halo's size .. size+halo-1 in index order). Both lists are in
// ascending global order, so the sender's `send` and the receiver's `receive` name the same agents
// in the same order without any message to agree on it.
struct Peer {
  int rank = 0;
  std::vector<std::int32_t> send;     // own agents the peer's agents hear
  std::vector<std::int32_t> receive;  // halo agents the peer owns
};

struct HaloPlan {
  Block block;
  std::vector<std::int32_t> halo;  // global ids, ascending: local id block.size() + h
  std::vector<Peer> peers;         // ascending rank; only ranks with something either way
  std::int32_t local_agents() const { return block.size() + static_cast<std::int32_t>(halo.size()); }
};

HaloPlan plan_halo(const core::Graph& graph, int rank, int ranks);

// The rank's graph over its local agents: each own agent's row with its neighbours in the whole
// graph's order (which fixes the order of the floating-point sum, so the bits are the single
// process's), mapped to local ids; the halo agents hear nobody (their values come from their owners).
core::Graph local_graph(const core::Graph& graph, const HaloPlan& plan);

}  // namespace vipro::distributed
