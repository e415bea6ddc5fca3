// Topology "disk" over R ranks (disk_run.hpp): strips of where the agents start, the radio's pairs
// cut to a rank's receivers, the ghosts' rows each step, and rank 0's connectivity watch.
#include "disk_run.hpp"

#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "../sim/radio.hpp"
#include "disk_watch.hpp"
#include "ghost_share.hpp"
#include "vipro/distributed/strips.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::distributed::detail {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The single process's radio, listing the pairs whose receiver is this rank's alone
// (Radio::only_receivers) and hearing only the senders whose row is here this step
// (Radio::hear_only): the same pairs, in the same order, as the single process's list has for
// those receivers, since every agent within range of one of them is here (ghost_share.hpp).
class BlockRadio final : public core::LinkGate {
 public:
  BlockRadio(const scene::Model& whole, const std::vector<std::int32_t>& own) : radio_(whole, nullptr) {
    radio_.only_receivers(own);
  }
  void carry(std::int64_t k, const core::History& history, std::span<std::uint8_t> carried) override {
    radio_.carry(k, history, carried);  // a fixed graph's: not a disk, never called here
  }
  void reach(std::int64_t k, const core::History& history, std::vector<core::Reach>& pairs) override {
    radio_.reach(k, history, pairs);
  }
  sim::Radio& radio() { return radio_; }

 private:
  sim::Radio radio_;
};

// rank 0's whole row (coordinate-major, index order) from every rank's own agents: for states.csv
// and the final means (collective)
class RowGather {
 public:
  RowGather(const DiskPart& part, std::int32_t dimensions)
      : part_(part), dims_(dimensions), own_values_(part.own().size()) {
    int displ = 0;
    for (const auto& own : part.owners) counts_.push_back(static_cast<int>(own.size())), displs_.push_back(displ), displ += counts_.back();
    if (part.rank == 0) gathered_.resize(static_cast<std::size_t>(displ)), whole_.resize(static_cast<std::size_t>(displ) * static_cast<std::size_t>(dims_));
  }
  std::span<const double> gather(const core::ConsensusState& state, double& mpi_seconds) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t n = gathered_.size();
    for (std::int32_t c = 0; c < dims_; ++c) {
      const double* x = state.x(c).data();
      for (std::size_t l = 0; l < own_values_.size(); ++l) own_values_[l] = x[part_.own()[l]];
      MPI_Gatherv(own_values_.data(), static_cast<int>(own_values_.size()), MPI_DOUBLE, gathered_.data(), counts_.data(),
                  displs_.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
      if (part_.rank != 0) continue;
      double* out = whole_.data() + static_cast<std::size_t>(c) * n;
      for (std::size_t r = 0; r < part_.owners.size(); ++r)
        for (std::size_t l = 0; l < part_.owners[r].size(); ++l)
          out[part_.owners[r][l]] = gathered_[static_cast<std::size_t>(displs_[r]) + l];
    }
    mpi_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return whole_;
  }

 private:
  const DiskPart& part_;
  std::int32_t dims_;
  std::vector<double> own_values_, gathered_, whole_;
  std::vector<int> counts_, displs_;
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

// the mean of each coordinate of the final row (rank 0's whole row), summed in index order
std::vector<double> means_of(std::span<const double> whole, std::int32_t agents, std::int32_t dimensions) {
  std::vector<double> means;
  for (std::int32_t c = 0; c < dimensions; ++c) {
    double sum = 0.0;
    for (double v : whole.subspan(static_cast<std::size_t>(c) * static_cast<std::size_t>(agents), static_cast<std::size_t>(agents))) sum += v;
    means.push_back(sum / static_cast<double>(agents));
  }
  return means;
}

// every rank's strip of where the agents stand at row 0 (the points their states stand for)
std::vector<std::vector<std::int32_t>> strips_of(const scene::Model& whole, int ranks) {
  const core::Consensus& cons = whole.consensus;
  const std::int32_t n = cons.agents();
  const physics::TargetMap map(whole.robots, n);
  const std::span<const double> x0 = cons.initial();
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const physics::Vec2 p = map.target(i, x0[u], cons.dimensions() == 2 ? x0[static_cast<std::size_t>(n) + u] : 0.0);
    x[u] = p.x, y[u] = p.y;
  }
  return cut_into_strips(x, y, ranks);
}

// metrics.json's distributed member: the ghosts' messages and bytes per exchange (one a step), the
// run's mean over all ranks rounded to the nearest, and the ghosts likewise (collective)
Traffic ghost_traffic(const GhostShare& ghosts, int ranks, std::int64_t exchanges) {
  std::int64_t sums[3] = {ghosts.messages(), ghosts.bytes(), ghosts.ghosts()};
  MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  const auto mean = [&](std::int64_t total) { return exchanges == 0 ? std::int64_t{0} : (total + exchanges / 2) / exchanges; };
  return {.ranks = ranks, .batch = 1, .exchanges = exchanges, .messages = mean(sums[0]), .bytes = mean(sums[1]),
          .partition = "strips", .bandwidth = std::nullopt, .halo_agents = mean(sums[2])};
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

}  // namespace

bool is_disk(const scene::Model& model) { return model.consensus.graph().topology() == core::Topology::disk; }

DiskPart::DiskPart(const scene::Model& whole, int r, int rs) : model(whole), rank(r), ranks(rs), owners(strips_of(whole, rs)) {}

Measured run_disk(const DiskPart& part, io::StatesWriter* states, sim::StepObserver* network,
                  const std::function<bool()>& stop_requested) {
  const scene::Model& m = part.model;
  const core::Consensus& cons = m.consensus;
  const std::int32_t n = cons.agents(), dims = cons.dimensions();
  const int rank = part.rank, ranks = part.ranks;
  double mpi_seconds = 0.0;
  const auto started = Clock::now();
  BlockRadio radio(m, part.own());
  std::optional<core::ConsensusState> made;
  std::optional<std::string> limit;
  try {
    made.emplace(cons, core::ConsensusState::Options{.gate = &radio});  // step 0: every row is here
  } catch (const core::LinkLimit& e) {
    limit = e.what();
  }
  agree_on_step(false, limit, rank, mpi_seconds);  // throws on every rank when the limit was hit
  core::ConsensusState& state = *made;
  GhostShare ghosts(m, rank, part.owners, radio.radio());
  radio.radio().hear_only(ghosts.present());
  RowGather rows(part, dims);
  DiskWatch watch(m, rank, part.owners, state);
  Measured out = Measured::before_first_row(metrics::Tracker(sim::threshold(m)),
                                            metrics::Envelope(m.steps, cons.def().network.history_depth(cons.delay())));
  auto observe_row = [&](std::int64_t k) {
    out.tracker.observe(k, state.disagreement());
    out.envelope.observe(k, state.disagreement());
    const core::Connectivity* measured = watch.observe(k, *state.links(), mpi_seconds);
    if (rank == 0 && network)
      network->on_step({.consensus = state, .robots = {}, .time = 0.0, .targets = nullptr, .world = nullptr,
                        .connectivity = measured, .live = {}});
    if (m.output.states && (k % m.output.every == 0 || k == m.steps)) {  // every rank: the gather is collective
      const std::span<const double> whole = rows.gather(state, mpi_seconds);
      if (rank == 0 && states)
        states->write_row(k, state.gain(), state.disagreement(), whole.first(static_cast<std::size_t>(n)),
                          dims == 2 ? whole.subspan(static_cast<std::size_t>(n)) : std::span<const double>{});
    }
  };
  observe_row(0);
  std::int64_t k = 0;
  while (k < m.steps) {
    core::step_rows(cons, state);  // this rank's rows (the others hear nobody here)
    // δ(k + 1) and the gain of the whole row, and the ghosts' rows from their owners
    const GhostShare::Row row = ghosts.share(state, k + 1, mpi_seconds);
    state.adopt_disagreement(cons, row.disagreement, cons.initial_disagreement());
    if (!row.finite) {  // as the single process: no messages of the row that diverged (every rank sees it)
      out.divergence = k + 1;
      break;
    }
    try {
      state.prepare_next(cons);  // the radio over this rank's agents and ghosts, its receivers' links
    } catch (const core::LinkLimit& e) {
      limit = e.what();
    }
    const bool stop = agree_on_step(stop_requested(), limit, rank, mpi_seconds);
    ++k;
    if (stop) throw Interrupted{k};
    observe_row(k);
  }
  if (!out.divergence) {
    const std::span<const double> whole = rows.gather(state, mpi_seconds);
    if (rank == 0) out.final_means = means_of(whole, n, dims);
  }
  out.disk_network = disk_summary(*state.links(), watch, rank);
  out.traffic = ghost_traffic(ghosts, ranks, k);
  if (std::getenv("VIPRO_MPI_PROFILE")) {  // wall time and memory, for docs/distributed.md; never in the outputs
    const double total = since(started);
    std::fprintf(stderr, "rank %d/%d: agents %zu (disk: a strip, its ghosts' rows each step), %lld steps in %.3f s, MPI %.3f s (%.1f %%), peak RSS %.1f MiB\n",
                 rank, ranks, part.own().size(), static_cast<long long>(k), total, mpi_seconds, 100.0 * mpi_seconds / total,
                 peak_rss_mib());
  }
  out.last_step = k;
  out.final_disagreement = state.disagreement();
  return out;
}

}  // namespace vipro::distributed::detail
