#pragma once
// Internal to distributed: a split disk run's rows each step (disk_run.hpp). Each rank steps its
// own agents (a strip of where they started, cut_into_strips); what another rank's radio may pair
// with its own agents is their *ghosts*: the agents within range of the box its own agents stand
// in. After the law, every rank gathers every rank's box and extremes (one MPI_Allgather); δ(k),
// the gain and finiteness come from the extremes (max and min are exact in any order: the single
// process's bits), and each rank sends each rank whose box is within range of its own, in one
// non-blocking message, the rows of its agents within range of that rank's box. Any agent within range of one of a rank's agents is
// within range of its box, so the rank's radio has the row of every sender it can pair; the other
// rows it holds are stale and the radio hears none of them (Radio::hear_only, the mask here).

#include <cstdint>
#include <vector>

#include <mpi.h>

#include "../sim/radio.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/distributed/strips.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::distributed::detail {

class GhostShare {
 public:
  // owners: every rank's agents, ascending; radio: this rank's (its positions' map and range)
  GhostShare(const scene::Model& whole, int rank, const std::vector<std::vector<std::int32_t>>& owners, const sim::Radio& radio);

  // every rank, once its own rows of row k are stepped (collective): the whole run's δ(k) and
  // finiteness; when finite, the ghosts' rows of row k are written into `state` and present() marks them
  struct Row {
    bool finite = true;
    double disagreement = 0.0;
  };
  Row share(core::ConsensusState& state, std::int64_t k, double& mpi_seconds);

  // per agent: 1 where this rank has the row of the last share (own agents and ghosts)   (N)
  const std::uint8_t* present() const { return present_.data(); }

  // what the shares sent, summed over the run, this rank's part
  std::int64_t messages() const { return messages_; }
  std::int64_t bytes() const { return bytes_; }
  std::int64_t ghosts() const { return ghosts_total_; }

 private:
  void gather_boxes(const core::ConsensusState& state, std::int64_t k, double& mpi_seconds);
  void exchange_rows(core::ConsensusState& state, std::int64_t k, double& mpi_seconds);

  const std::vector<std::vector<std::int32_t>>& owners_;
  const sim::Radio& radio_;
  int rank_, ranks_;
  std::int32_t dims_;
  double range_;
  std::vector<double> mine_, all_;  // each rank's box, extremes per coordinate and a bad flag
  std::vector<physics::Vec2> where_;  // own agents' positions at the row shared
  std::vector<std::vector<double>> out_, in_;  // per rank: (id, values) of the agents sent / received
  std::vector<MPI_Request> requests_;            // the share's sends
  std::vector<std::int32_t> ghosts_;  // the last share's
  std::vector<std::uint8_t> present_;
  std::int64_t messages_ = 0, bytes_ = 0, ghosts_total_ = 0;
};

}  // namespace vipro::distributed::detail
