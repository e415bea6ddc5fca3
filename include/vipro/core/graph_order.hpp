#pragma once
// A bandwidth-reducing order of a graph's agents: reverse Cuthill–McKee (Cuthill and McKee 1969,
// reversed as George 1971 found better; the start node as George and Liu 1979). A run split over
// MPI ranks cuts the agents into blocks along an order (docs/distributed.md): one whose links join
// agents close in it gives each block a small halo.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/core/graph.hpp"

namespace vipro::core {

// The reverse Cuthill–McKee order of the undirected graph under g (a link either way joins two
// agents; self-links and weights do not count): element p is the agent at position p. Each
// component is numbered by a breadth-first search from a pseudo-peripheral agent of least degree,
// each agent's unnumbered neighbours in increasing degree; ties go to the lower index, so the
// order is a function of the graph alone. Components come in the order of their lowest agent; the
// whole list is then reversed.
std::vector<std::int32_t> reverse_cuthill_mckee(const Graph& g);

// The bandwidth of an order (element p: the agent at position p; empty: index order): the largest
// distance in it between two agents a link joins, 0 without links
std::int64_t bandwidth(const Graph& g, std::span<const std::int32_t> order = {});

}  // namespace vipro::core
