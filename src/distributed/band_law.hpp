#pragma once
// Internal to distributed: the update of a block that is a band, the ring's (or a path's) kernel
// for one rank. A block of a ring or a path is a run of consecutive agents, each hearing the one
// before and the one after it; the block's first agent hears a halo agent on its left (none at a
// path's start), its last one a halo agent on its right. The generic CSR kernel reads each
// neighbour through an index and cannot write over the row it reads; this one streams the rows as
// the single process's ring kernel does, writes x(k+1) over x(k - d) (so the history needs no
// spare row), and makes the same bits as the CSR kernel: every sum has at most two terms, whose
// order does not change an IEEE sum, and the unit weights multiply exactly.

#include <cstdint>
#include <optional>

#include "vipro/core/consensus.hpp"

namespace vipro::distributed::detail {

// The block's own agents 0 .. own - 1 and where their ends' outer neighbours are: a local halo id,
// or -1 where the agent has none (a path's end)
struct Band {
  std::int32_t own = 0;
  std::int32_t left = -1, right = -1;
};

// The band of a local graph (partition.hpp's local_graph: the own agents first, then the halo), or
// nullopt when its own rows are not one: read from the rows themselves, so any graph numbered as
// a path or a ring qualifies (unit weights, agent i hearing i - 1 and i + 1 and nobody else)
std::optional<Band> band_of(const core::Graph& local, std::int32_t own);

// The law for a block's model: the band kernel where it applies (the uniform delay, one gain, no
// own broadcast), the engine's make_protocol otherwise. Null when `band` is empty.
core::LawFactory band_law(core::UpdateRule rule, std::optional<Band> band);

// x(k+1) of the band's own agents from x(k) (cur) and x(k - d) (del), into out (which may be del,
// and cur when d = 0), and the halo's slots copied from cur, as the CSR kernel writes them. The
// range is of the own agents alone. Exposed for the test that holds it against the CSR kernel.
core::RowRange band_step(core::UpdateRule rule, const Band& band, const double* cur, const double* del, double* out,
                         std::int32_t local_agents, double gain);

}  // namespace vipro::distributed::detail
