#pragma once
// Internal to distributed: topology "disk" over R ranks (docs/distributed.md, "The disk radio").
// A disk's links come from where the agents are, so every rank holds every agent's row: each step
// the ranks share their blocks' new rows (MPI_Allgatherv), and each rank then runs the single
// process's radio over the whole row and keeps the pairs whose receiver is in its block. Its
// exchange (the single process's, over the whole run's agent ids, so every draw is keyed by the
// same pair_link) holds, sends and counts only the block's receivers' links, and its law writes
// only the block's rows right (the others hear nobody here and are overwritten by their owners'
// rows). Integer counters are summed over the ranks (exact in any order); rank 0 measures the
// connectivity of the links it gathers, in the single process's order, with sim's own watch.

#include <cstdint>
#include <functional>
#include <memory>

#include "vipro/distributed/partition.hpp"
#include "vipro/distributed/run.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::distributed::detail {

// whether the scene's links are a disk (the radio's pairs in range), which disk_run.cpp runs
bool is_disk(const scene::Model& model);

// a rank's part of a disk run: the whole model (its x(0) and the radio's settings: a disk has no
// fixed links, so this is small) and the rank's block
struct DiskPart {
  DiskPart(const scene::Model& whole, int rank, int ranks);
  scene::Model model;
  int rank = 0, ranks = 1;
  Block block;
};

// run.hpp's run() for a disk; Measured::disk_network is set on rank 0, and network (rank 0's
// network.csv, or null) sees every row with the connectivity measured at it
Measured run_disk(const DiskPart& part, io::StatesWriter* states, sim::StepObserver* network,
                  const std::function<bool()>& stop_requested);

}  // namespace vipro::distributed::detail
