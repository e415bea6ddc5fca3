#pragma once
// Internal to distributed: topology "disk" over R ranks (docs/distributed.md, "The disk radio").
// The agents are cut into strips of where they stand at row 0 (cut_into_strips), one a rank: a
// rank steps its strip's agents, and its radio (the single process's, told to list only pairs
// whose receiver is its own, Radio::only_receivers) pairs them with its own agents and their
// ghosts, the other ranks' agents within range of its strip's box, whose rows come each step from
// their owners (ghost_share.hpp). Every rank keeps a row for every agent (the others' stale, never
// heard), so the history is one process's; what travels each step is the ghosts' values. Its
// exchange (the single process's, over the whole run's agent ids, so every draw is keyed by the
// same pair_link) holds, sends and counts only its receivers' links, and its law writes only its
// own rows right. Integer counters are summed over the ranks (exact in any order); rank 0
// measures the connectivity of the links it gathers, in receiver order (disk_watch.hpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "vipro/distributed/partition.hpp"
#include "vipro/distributed/run.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::distributed::detail {

// whether the scene's links are a disk (the radio's pairs in range), which disk_run.cpp runs
bool is_disk(const scene::Model& model);

// a rank's part of a disk run: the whole model (its x(0) and the radio's settings: a disk has no
// fixed links, so this is small) and every rank's strip (ascending ids)
struct DiskPart {
  DiskPart(const scene::Model& whole, int rank, int ranks);
  scene::Model model;
  int rank = 0, ranks = 1;
  std::vector<std::vector<std::int32_t>> owners;
  const std::vector<std::int32_t>& own() const { return owners[static_cast<std::size_t>(rank)]; }
};

// run.hpp's run() for a disk; Measured::disk_network is set on rank 0, and network (rank 0's
// network.csv, or null) sees every row with the connectivity measured at it
Measured run_disk(const DiskPart& part, io::StatesWriter* states, sim::StepObserver* network,
                  const std::function<bool()>& stop_requested);

}  // namespace vipro::distributed::detail
