#pragma once
// Internal to distributed: the halo exchange over MPI. Every `batch` steps each rank posts, to
// each neighbour rank, one non-blocking message with its boundary agents' values of the last
// `batch` rows, and one receive for the peer's. A row s is first read by the step that computes
// x(s + d + 1), so an exchange is completed (and its values written into the halo's history rows)
// only then: the delay hides the latency.

#include <mpi.h>

#include <cstdint>
#include <deque>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/distributed/partition.hpp"

namespace vipro::distributed::detail {

// When the halo moves (block_network.cpp). lead: the halo's row s must be in place before the
// step computing x(s + lead + 1) (the uniform delay d: d; a per-link network whose shortest
// cross-rank link has delay d_x: d_x - 1); batch: rows per exchange, min(lead + 1, batch_limit)
// at most (halo_batch of d or d_x); same_step: d_x = 0, each row moves once computed, before the
// next step.
struct Cadence {
  std::int32_t lead = 0;
  std::int32_t batch = 1;
  bool same_step = false;
};
Cadence exchange_cadence(const core::Consensus& whole, const AgentOrder& order, int ranks);

class HaloExchange {
 public:
  // lead: Cadence::lead
  HaloExchange(const HaloPlan& plan, std::int32_t coordinates, std::int32_t lead, std::int32_t batch);
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;
  ~HaloExchange();

  // rows last - batch + 1 .. last of the own boundary agents, out to the peers
  void post(const core::ConsensusState& state, std::int64_t last);
  // before the step that computes x(k): completes every exchange holding a row k - lead - 1 or older
  // and writes its values into the halo
  void complete_due(core::ConsensusState& state, std::int64_t k);
  // cadence.same_step, after the step computing x(k): row k of the boundary goes out and the
  // peers' comes in at once, and the links that delivered row k at step k (delay 0, read from the
  // halo before it arrived) are given its values (core::overwrite_current)
  void exchange_now(const core::Consensus& part, core::ConsensusState& state, std::int64_t k);
  // lets the transfers in flight move on (MPI progresses inside MPI calls)
  void progress();
  // completes everything in flight (the run's end)
  void drain();

  std::int64_t exchanges() const { return exchanges_; }
  std::int64_t messages_per_exchange() const;  // this rank's sends
  std::int64_t bytes_per_exchange() const;
  double mpi_seconds() const { return mpi_seconds_; }  // wall time inside MPI calls (profiling only)

 private:
  struct Pending {
    std::int64_t first = 0;                     // the first row it carries
    std::vector<std::vector<double>> out, in;   // per peer: [row][coordinate][agent of the list]
    std::vector<MPI_Request> requests;
  };
  void finish(core::ConsensusState* state, Pending& p);

  const HaloPlan& plan_;
  std::int32_t coordinates_, lead_, batch_;
  std::deque<Pending> pending_;
  std::vector<Pending> spare_;  // buffers of completed exchanges, reused
  std::vector<double> row_;     // exchange_now's copy of the row
  std::int64_t exchanges_ = 0;
  double mpi_seconds_ = 0.0;
};

}  // namespace vipro::distributed::detail
