// Topology "disk" over R ranks (disk_run.hpp): the whole row on every rank, the radio's pairs cut to
// the block's receivers, and rank 0's connectivity watch over the links it gathers.
#include "disk_run.hpp"

#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <optional>
#include <span>
#include <vector>

#include "../sim/link_watch.hpp"
#include "../sim/radio.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::distributed::detail {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The single process's radio over every agent's position (the rows are whole on every rank),
// listing the pairs whose receiver is in this block alone (Radio::only_receivers): the same pairs,
// in the same order, as the single process's list has for those receivers.
class BlockRadio final : public core::LinkGate {
 public:
  BlockRadio(const scene::Model& whole, Block block) : radio_(whole, nullptr) { radio_.only_receivers(block.begin, block.end); }
  void carry(std::int64_t k, const core::History& history, std::span<std::uint8_t> carried) override {
    radio_.carry(k, history, carried);  // a fixed graph's: not a disk, never called here
  }
  void reach(std::int64_t k, const core::History& history, std::vector<core::Reach>& pairs) override {
    radio_.reach(k, history, pairs);
  }

 private:
  sim::Radio radio_;
};

// every rank's block of the new row to every rank: the whole row, coordinate-major
class RowShare {
 public:
  RowShare(std::int32_t agents, std::int32_t dimensions, int ranks)
      : agents_(agents), dims_(dimensions), whole_(static_cast<std::size_t>(agents) * static_cast<std::size_t>(dimensions)) {
    for (int r = 0; r < ranks; ++r) {
      const Block b = block_of(agents, r, ranks);
      counts_.push_back(b.size());
      displs_.push_back(b.begin);
    }
  }
  std::span<const double> share(const core::ConsensusState& state, const Block& block, double& mpi_seconds) {
    const auto start = Clock::now();
    for (std::int32_t c = 0; c < dims_; ++c)
      MPI_Allgatherv(state.x(c).data() + block.begin, block.size(), MPI_DOUBLE,
                     whole_.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(agents_), counts_.data(),
                     displs_.data(), MPI_DOUBLE, MPI_COMM_WORLD);
    mpi_seconds += since(start);
    return whole_;
  }

 private:
  std::int32_t agents_, dims_;
  std::vector<int> counts_, displs_;
  std::vector<double> whole_;
};

// The connectivity of the links the run used, measured on rank 0 by sim's own LinkWatch at the
// steps it measures: every rank's rows (its receivers' links, whether each works) gathered in rank
// order, which is the single process's receiver order, into one LinkState. The rows' version is
// the sum of the ranks' (each counts its own rewrites): it changes exactly when one process's would.
class DiskWatch {
 public:
  DiskWatch(const scene::Model& whole, const DiskPart& part, const core::ConsensusState& state)
      : block_(part.block), rank_(part.rank), ranks_(part.ranks), every_(whole.consensus.def().network.connectivity_every),
        last_step_(whole.steps) {
    if (rank_ != 0) return;
    watch_.emplace(whole);
    rows_.emplace(whole.consensus.graph(), state.history());
    link_counts_.resize(static_cast<std::size_t>(ranks_));
    link_displs_.resize(static_cast<std::size_t>(ranks_));
    for (int r = 0; r < ranks_; ++r) {
      const Block b = block_of(whole.consensus.agents(), r, ranks_);
      row_counts_.push_back(b.size());
      row_displs_.push_back(b.begin);
    }
  }

  // every rank, at row k once its exchange is done (collective at a measured step); rank 0: the
  // measurement, or null at a step not measured (as sim::LinkWatch::observe)
  const core::Connectivity* observe(std::int64_t k, const core::LinkState& links, double& mpi_seconds) {
    if (k % every_ != 0 && k != last_step_) return nullptr;
    const auto start = Clock::now();
    const core::Graph& g = links.graph();
    degrees_.resize(static_cast<std::size_t>(block_.size()));
    for (std::int32_t i = block_.begin; i < block_.end; ++i)
      degrees_[static_cast<std::size_t>(i - block_.begin)] = g.offsets()[static_cast<std::size_t>(i) + 1] - g.offsets()[static_cast<std::size_t>(i)];
    works_.resize(links.links());
    for (std::size_t e = 0; e < works_.size(); ++e) works_[e] = links.carried[e] && (links.up == nullptr || links.up[e]) ? 1 : 0;
    std::int64_t version = links.rows_version;
    MPI_Reduce(rank_ == 0 ? MPI_IN_PLACE : &version, &version, 1, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    int own = static_cast<int>(links.links());
    MPI_Gather(&own, 1, MPI_INT, link_counts_.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::size_t total = 0;
    if (rank_ == 0)
      for (int r = 0; r < ranks_; ++r) link_displs_[static_cast<std::size_t>(r)] = static_cast<int>(total), total += static_cast<std::size_t>(link_counts_[static_cast<std::size_t>(r)]);
    all_degrees_.resize(rank_ == 0 ? static_cast<std::size_t>(g.agents()) : 0);
    all_senders_.resize(total), all_works_.resize(total);
    MPI_Gatherv(degrees_.data(), block_.size(), MPI_INT64_T, all_degrees_.data(), row_counts_.data(), row_displs_.data(),
                MPI_INT64_T, 0, MPI_COMM_WORLD);
    MPI_Gatherv(g.neighbours().data(), own, MPI_INT32_T, all_senders_.data(), link_counts_.data(), link_displs_.data(),
                MPI_INT32_T, 0, MPI_COMM_WORLD);
    MPI_Gatherv(works_.data(), own, MPI_UINT8_T, all_works_.data(), link_counts_.data(), link_displs_.data(), MPI_UINT8_T,
                0, MPI_COMM_WORLD);
    mpi_seconds += since(start);
    return rank_ == 0 ? measure(k, version) : nullptr;
  }

  // rank 0: metrics.json's connectivity
  metrics::NetworkSummary::Connectivity summary() const { return watch_->summary(); }

 private:
  const core::Connectivity* measure(std::int64_t k, std::int64_t version) {
    core::LinkState& l = *rows_;
    offsets_.assign(all_degrees_.size() + 1, 0);
    for (std::size_t i = 0; i < all_degrees_.size(); ++i) offsets_[i + 1] = offsets_[i] + all_degrees_[i];
    l.receiver.resize(all_senders_.size());
    for (std::size_t i = 0; i < all_degrees_.size(); ++i)
      std::fill(l.receiver.begin() + offsets_[i], l.receiver.begin() + offsets_[i + 1], static_cast<std::int32_t>(i));
    l.dynamic_rows().swap_rows(offsets_, all_senders_);
    l.carried.swap(all_works_);
    l.up = nullptr;
    l.rows_version = version;
    return watch_->observe(k, l);
  }

  Block block_;
  int rank_, ranks_;
  std::int64_t every_, last_step_;
  std::optional<sim::LinkWatch> watch_;
  std::optional<core::LinkState> rows_;  // rank 0: the whole run's links at the step measured
  std::vector<std::int64_t> degrees_, all_degrees_, offsets_;
  std::vector<std::uint8_t> works_, all_works_;
  std::vector<std::int32_t> all_senders_;
  std::vector<int> row_counts_, row_displs_, link_counts_, link_displs_;
};

// metrics.json's network part: the block's counters summed over the ranks (integers: exact), the
// largest age the largest of the ranks'; rank 0's, as sim's summary makes it for a disk
std::optional<metrics::NetworkSummary> disk_summary(const core::LinkState& l, const DiskWatch& watch, int rank) {
  std::int64_t sums[5] = {l.messages_sent, l.messages_lost, l.messages_blocked, l.age_total, l.link_steps};
  std::int64_t peak = l.age_peak;
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : sums, sums, 5, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : &peak, &peak, 1, MPI_INT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
  if (rank != 0) return std::nullopt;
  metrics::NetworkSummary n;
  n.messages = sums[0];
  n.lost = sums[1];
  n.loss_rate = n.messages > 0 ? static_cast<double>(n.lost) / static_cast<double>(n.messages) : 0.0;
  n.max_age = peak;
  n.mean_age = sums[4] == 0 ? 0.0 : static_cast<double>(sums[3]) / static_cast<double>(sums[4]);
  n.radio_blocked = sums[2];
  n.connectivity = watch.summary();
  return n;
}

// Once a step, every rank: whether any rank was asked to stop, and a disk's link limit
// (core::LinkLimit, from a rank's exchange) hit on any rank, which every rank then throws with
// the message of the lowest rank that hit it, so that none waits for the others forever
bool agree_on_step(bool stop, const std::optional<std::string>& limit, int rank, double& mpi_seconds) {
  const auto start = Clock::now();
  int flags[2] = {stop ? 1 : 0, limit ? -rank : std::numeric_limits<int>::min()};  // MPI_MAX: the lowest rank
  MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  mpi_seconds += since(start);
  if (flags[1] == std::numeric_limits<int>::min()) return flags[0] != 0;
  const int lowest = -flags[1];
  std::string text = rank == lowest ? *limit : std::string();
  int size = static_cast<int>(text.size());
  MPI_Bcast(&size, 1, MPI_INT, lowest, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(size));
  MPI_Bcast(text.data(), size, MPI_CHAR, lowest, MPI_COMM_WORLD);
  throw core::LinkLimit(text);
}

// the mean of each coordinate of the final row: the whole row is here, summed in index order
std::vector<double> means_of(const core::ConsensusState& state) {
  std::vector<double> means;
  for (std::int32_t c = 0; c < state.history().dimensions(); ++c) {
    double sum = 0.0;
    for (double v : state.x(c)) sum += v;
    means.push_back(sum / static_cast<double>(state.x(c).size()));
  }
  return means;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

}  // namespace

bool is_disk(const scene::Model& model) { return model.consensus.graph().topology() == core::Topology::disk; }

DiskPart::DiskPart(const scene::Model& whole, int r, int rs)
    : model(whole), rank(r), ranks(rs), block(block_of(whole.consensus.agents(), r, rs)) {}

Measured run_disk(const DiskPart& part, io::StatesWriter* states, sim::StepObserver* network,
                  const std::function<bool()>& stop_requested) {
  const scene::Model& m = part.model;
  const core::Consensus& cons = m.consensus;
  const std::int32_t n = cons.agents(), dims = cons.dimensions();
  const int rank = part.rank, ranks = part.ranks;
  double mpi_seconds = 0.0;
  const auto started = Clock::now();
  BlockRadio radio(m, part.block);
  std::optional<core::ConsensusState> made;
  std::optional<std::string> limit;
  try {
    made.emplace(cons, core::ConsensusState::Options{.gate = &radio});  // the exchange of step 0: the block's pairs
  } catch (const core::LinkLimit& e) {
    limit = e.what();
  }
  agree_on_step(false, limit, rank, mpi_seconds);  // throws on every rank when the limit was hit
  core::ConsensusState& state = *made;
  RowShare share(n, dims, ranks);
  DiskWatch watch(m, part, state);
  Measured out = Measured::before_first_row(metrics::Tracker(sim::threshold(m)),
                                            metrics::Envelope(m.steps, cons.def().network.history_depth(cons.delay())));
  auto observe_row = [&](std::int64_t k) {
    out.tracker.observe(k, state.disagreement());
    out.envelope.observe(k, state.disagreement());
    const core::Connectivity* measured = watch.observe(k, *state.links(), mpi_seconds);
    if (rank == 0 && network)
      network->on_step({.consensus = state, .robots = {}, .time = 0.0, .targets = nullptr, .world = nullptr,
                        .connectivity = measured, .live = {}});
    if (rank == 0 && states && m.output.states && (k % m.output.every == 0 || k == m.steps))
      states->write_row(k, state.gain(), state.disagreement(), state.x(0), dims == 2 ? state.x(1) : std::span<const double>{});
  };
  observe_row(0);
  std::int64_t k = 0;
  while (k < m.steps) {
    core::step_rows(cons, state);  // the block's rows (the others hear nobody here)
    // every block's rows: δ(k + 1), the gain and finiteness are then the whole row's
    core::overwrite_current(cons, state, share.share(state, part.block, mpi_seconds));
    if (!state.finite()) {  // as the single process: no messages of the row that diverged (every rank sees it)
      out.divergence = k + 1;
      break;
    }
    try {
      state.prepare_next(cons);  // the radio over the whole row, the block's links
    } catch (const core::LinkLimit& e) {
      limit = e.what();
    }
    const bool stop = agree_on_step(stop_requested(), limit, rank, mpi_seconds);
    ++k;
    if (stop) throw Interrupted{k};
    observe_row(k);
  }
  if (!out.divergence && rank == 0) out.final_means = means_of(state);
  out.disk_network = disk_summary(*state.links(), watch, rank);
  // each step every block goes to every other rank
  const auto rows_bytes = static_cast<std::int64_t>(n) * dims * static_cast<std::int64_t>(sizeof(double));
  out.traffic = {.ranks = ranks, .batch = 1, .exchanges = k, .messages = static_cast<std::int64_t>(ranks) * (ranks - 1),
                 .bytes = rows_bytes * (ranks - 1), .partition = "index", .bandwidth = std::nullopt,
                 .halo_agents = std::nullopt};  // every rank holds every row: no halo, no order
  if (std::getenv("VIPRO_MPI_PROFILE")) {  // wall time and memory, for docs/distributed.md; never in the outputs
    const double total = since(started);
    std::fprintf(stderr, "rank %d/%d: agents %d (disk: every row whole), %lld steps in %.3f s, MPI %.3f s (%.1f %%), peak RSS %.1f MiB\n",
                 rank, ranks, part.block.size(), static_cast<long long>(k), total, mpi_seconds, 100.0 * mpi_seconds / total,
                 peak_rss_mib());
  }
  out.last_step = k;
  out.final_disagreement = state.disagreement();
  return out;
}

}  // namespace vipro::distributed::detail
