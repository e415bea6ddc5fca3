#pragma once
// One run split over R processes (docs/distributed.md): the agents are laid out along an order
// (index order, or a bandwidth-reducing order: scene key network.partition) and rank r owns the
// agents at positions [N r / R, N (r + 1) / R) of it. Beside its block a rank holds a halo: the
// other blocks' agents its own agents hear. This is the pure part (no MPI): who owns whom, which
// values go to which rank, and the rank's local graph. In index order a ring or a path is cut into
// arcs and a grid, numbered row by row, into bands of rows.

#include <cstdint>
#include <string>
#include <vector>

#include "vipro/core/graph.hpp"

namespace vipro::distributed {

// positions [begin, end) of the order
struct Block {
  std::int32_t begin = 0, end = 0;
  std::int32_t size() const { return end - begin; }
};

// rank r's block of n positions over `ranks` ranks; blocks differ in size by one agent at most
Block block_of(std::int32_t agents, int rank, int ranks);
// the rank whose block holds position p
int owner_of(std::int32_t position, std::int32_t agents, int ranks);

// The order the agents are cut into blocks along: index order (nothing stored), or a permutation
class AgentOrder {
 public:
  AgentOrder() = default;  // index order, whatever the number of agents
  // element p is the agent at position p (a permutation of 0 .. n-1; std::invalid_argument if not)
  explicit AgentOrder(std::vector<std::int32_t> order);
  bool by_index() const { return order_.empty(); }
  std::int32_t agent_at(std::int32_t position) const { return by_index() ? position : order_[static_cast<std::size_t>(position)]; }
  std::int32_t position_of(std::int32_t agent) const { return by_index() ? agent : position_[static_cast<std::size_t>(agent)]; }
  int owner(std::int32_t agent, std::int32_t agents, int ranks) const { return owner_of(position_of(agent), agents, ranks); }
  const std::vector<std::int32_t>& order() const { return order_; }  // empty in index order

 private:
  std::vector<std::int32_t> order_, position_;
};

// index order, or the reverse Cuthill–McKee order of g's undirected graph (core/graph_order.hpp)
AgentOrder agent_order(const core::Graph& g, bool reverse_cuthill_mckee);

// the halo agents of every rank's block along `order`, summed over the ranks (plan_halo's)
std::int64_t halo_agents(const core::Graph& g, const AgentOrder& order, int ranks);

// The order a split run cuts its blocks along, and why. network.partition = "rcm" takes the
// reverse Cuthill–McKee order only when it is better than index order: a smaller halo over the
// ranks (what each exchange carries), or the same halo and a smaller bandwidth; else index order,
// named "index (rcm not narrower)" (a star whose hub is in the middle: RCM puts it at one end).
struct ChosenOrder {
  AgentOrder order;
  std::string partition;       // "index", "rcm" or "index (rcm not narrower)": metrics.json's distributed.partition
  std::int64_t bandwidth = 0;  // of that order
};
ChosenOrder choose_order(const core::Graph& g, bool reverse_cuthill_mckee, int ranks);

// What one rank exchanges with one other rank, in local agent ids (the block's agents are
// 0 .. size-1 in the order's positions, the halo's size .. size+halo-1 in index order). Both lists
// are in ascending global order, so the sender's `send` and the receiver's `receive` name the same
// agents in the same order without any message to agree on it.
struct Peer {
  int rank = 0;
  std::vector<std::int32_t> send;     // own agents the peer's agents hear
  std::vector<std::int32_t> receive;  // halo agents the peer owns
};

struct HaloPlan {
  Block block;
  std::vector<std::int32_t> own;   // global id of own local id l (empty in index order: block.begin + l)
  std::vector<std::int32_t> halo;  // global ids, ascending: local id block.size() + h
  std::vector<Peer> peers;         // ascending rank; only ranks with something either way
  std::int32_t local_agents() const { return block.size() + static_cast<std::int32_t>(halo.size()); }
  std::int32_t agent(std::int32_t local) const {  // the global id of an own local id
    return own.empty() ? block.begin + local : own[static_cast<std::size_t>(local)];
  }
};

HaloPlan plan_halo(const core::Graph& graph, int rank, int ranks, const AgentOrder& order = {});

// The rank's graph over its local agents: each own agent's row with its neighbours in the whole
// graph's order (which fixes the order of the floating-point sum, so the bits are the single
// process's), mapped to local ids; the halo agents hear nobody (their values come from their owners).
core::Graph local_graph(const core::Graph& graph, const HaloPlan& plan);

}  // namespace vipro::distributed
