#pragma once
// `mpirun -np R vipro run SCENE`: one run over R processes, each holding its block of agents and
// their delay history (docs/distributed.md). The outputs are the single process's, byte for byte:
// rank 0 gathers the rows states.csv keeps in index order, δ(k) comes from exact max/min
// reductions, and the final means are summed along the ranks in index order.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vipro/io/writers.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/metrics/verdict.hpp"
#include "vipro/distributed/refusal.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::distributed {

namespace detail {
struct DiskPart;  // topology "disk" (src/distributed/disk_run.hpp)
}

// Halo values travel every `batch` steps: min(d, batch_limit) for d >= 1, every step for d = 0.
// A value of step s is first read at step s + d, so a batch of rows sent at step k is waited for
// only d - batch + 1 steps later: the delay hides the network's latency. The limit bounds the
// buffers (and the messages) when d is long.
inline constexpr std::int32_t batch_limit = 64;
std::int32_t halo_batch(std::int32_t delay);

// the halo traffic of one full exchange, summed over the ranks (what metrics.json reports)
struct Traffic {
  int ranks = 1;
  std::int32_t batch = 1;           // steps per exchange
  std::int64_t exchanges = 0;       // per rank, over the run
  std::int64_t messages = 0;        // per exchange, all ranks: one per neighbour rank
  std::int64_t bytes = 0;           // per exchange, all ranks
  std::string partition = "index";  // the order the blocks are cut along (network.partition)
  std::optional<std::int64_t> bandwidth;  // of that order (a fixed graph)
  std::optional<std::int64_t> halo_agents;  // Σ over the ranks of their halos (a fixed graph)
};

// A stop request (SIGINT, SIGTERM) seen by any rank at row k: every rank stops at k.
struct Interrupted {
  std::int64_t step;
};

// Rank 0 tells the other ranks whether its setup (the output folder, the files) let the run start:
// 0, or the exit code it failed with. Every other rank waits for it before run().
// Every rank, once it has loaded the scene (or failed to): the largest of the ranks' codes (0, or
// the exit code its load failed with), so that no rank goes on to the run while another has
// ended (a SIGINT to one rank while it loads: every rank exits 130, none waits for it forever).
// fingerprint: a hash of what this rank loaded (ignored when its load failed); `same` is false
// when two ranks that loaded the scene hold different ones (another file, another --set: their
// halo plans differ and the run would hang or mix two runs' rows)
struct LoadAgreement {
  int code = 0;
  bool same = true;
};
LoadAgreement agree_loaded(int code, std::uint64_t fingerprint);
void start_all(int code);   // rank 0, once
bool start_announced();     // rank 0: start_all was called
int wait_for_start();       // the other ranks
// Every rank, after an interrupted run once rank 0 has removed its staging folder: no rank exits
// (and has mpirun end the job) before rank 0's outputs are as they were.
void finish_together();
// Every rank, once the run ended whole, before rank 0 swaps its outputs into place: the largest of
// the ranks' codes (0; interrupted_exit, a stop flag raised after the last row; rank 0's exit
// code when writing its outputs failed), so that a stop on any rank still counts until rank 0
// commits and no rank waits for a rank 0 that has failed. The other ranks wait for rank 0 to be
// ready (it writes its outputs meanwhile) and only then ask `code`: a signal that comes while they
// wait counts (a flag read when they began to wait would miss it).
int agree_outputs(const std::function<int()>& code);

// One rank's part of the run, built from the whole model (its block, its halo, their x(0), and the
// few numbers of the whole run the loop needs: δ(0), the threshold), so that the rank can drop the
// whole model before the run allocates its history: during the run a rank holds only its block.
class RankRun {
 public:
  RankRun(const scene::Model& whole, int rank, int ranks);
  RankRun(const RankRun&) = delete;
  RankRun& operator=(const RankRun&) = delete;
  ~RankRun();
  struct Impl;
  Impl& impl() { return *impl_; }
  const detail::DiskPart* disk() const { return disk_.get(); }

 private:
  std::unique_ptr<Impl> impl_;             // a fixed graph: the block and its halo
  std::unique_ptr<detail::DiskPart> disk_;  // a disk: every agent's row, the block's links
};

// a per-link network's message counters of the whole run, gathered on rank 0 in link order
struct LinkCounts {
  std::int64_t links = 0, messages = 0, lost = 0, max_age = 0;
  double age_total = 0.0;  // Σ of every link's Σ of ages, added in CSR order along the ranks
  std::vector<std::int64_t> age_sum, age_max, lost_per_link, sent_per_link;  // per link, <= 1000 links
  std::int64_t steps_run = 0;
};

// what the step loop measured; with the whole model, summarise() makes rank 0's summary of it
struct Measured {
  metrics::Tracker tracker;
  metrics::Envelope envelope;
  std::int64_t last_step = 0;
  std::optional<std::int64_t> divergence;
  std::vector<double> final_means;  // rank 0: summed along the ranks in index order
  double final_disagreement = 0.0;
  Traffic traffic;
  std::optional<LinkCounts> links;  // rank 0, a per-link network
  std::optional<metrics::NetworkSummary> disk_network;  // rank 0, topology "disk": the whole part

  // before the run's first row: nothing observed, nothing sent
  static Measured before_first_row(metrics::Tracker tracker, metrics::Envelope envelope);
};

// Runs this rank's part over MPI_COMM_WORLD (MPI initialised, more than one rank, refusal() empty).
// states: rank 0's states.csv (null: none, and on the other ranks). network: rank 0's network.csv
// (null: none), told of every row with its connectivity (a disk: the only split run that measures
// it). stop_requested is polled once a row on every rank; throws Interrupted on every rank when it
// was true on any.
Measured run(RankRun& part, io::StatesWriter* states, const std::function<bool()>& stop_requested,
             sim::StepObserver* network = nullptr);

// rank 0: the single process's summary of the run, from the whole model (loaded again after the run)
metrics::Summary summarise(const scene::Model& whole, const Measured& measured);

}  // namespace vipro::distributed
