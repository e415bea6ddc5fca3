// The split run's loop (run.hpp): every rank steps its block; once a row, one small reduction
// gives every rank δ(k) (the adaptive gain needs it at once) and any stop request; every `batch`
// steps the halo moves (halo.hpp); rank 0 gathers the rows states.csv keeps and builds the summary.
#include "vipro/distributed/run.hpp"

#include <mpi.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "block_state.hpp"
#include "disk_run.hpp"
#include "halo.hpp"
#include "link_counts.hpp"
#include "vipro/core/graph_order.hpp"
#include "vipro/metrics/verdict.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::distributed {

namespace {

using Clock = std::chrono::steady_clock;

// δ(k) of the whole run from every block's extremes: max and min are exact in any order, so this
// is the single process's δ(k) to the bit (spread per coordinate, the largest, NaN once not finite)
class RowReduction {
 public:
  explicit RowReduction(std::int32_t dimensions) : dims_(dimensions), buf_(static_cast<std::size_t>(2 * dimensions + 2)) {}

  // this block's own agents in row k of `state`; stop: this rank was asked to stop
  void reduce(const core::ConsensusState& state, std::int32_t own, bool stop, double& mpi_seconds) {
    bool bad = false;
    for (std::int32_t c = 0; c < dims_; ++c) {
      const double* x = state.x(c).data();
      double lo = x[0], hi = x[0];
      for (std::int32_t i = 0; i < own; ++i) {
        bad = bad || !std::isfinite(x[i]);
        lo = x[i] < lo ? x[i] : lo;
        hi = x[i] > hi ? x[i] : hi;
      }
      buf_[static_cast<std::size_t>(2 * c)] = bad ? 0.0 : -lo;  // MPI_MAX of -lo: the smallest lo
      buf_[static_cast<std::size_t>(2 * c + 1)] = bad ? 0.0 : hi;
    }
    buf_[static_cast<std::size_t>(2 * dims_)] = bad ? 1.0 : 0.0;
    buf_[static_cast<std::size_t>(2 * dims_ + 1)] = stop ? 1.0 : 0.0;
    const auto start = Clock::now();
    MPI_Allreduce(MPI_IN_PLACE, buf_.data(), static_cast<int>(buf_.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    mpi_seconds += std::chrono::duration<double>(Clock::now() - start).count();
    // as core::step: the largest spread, finite only if every value and every spread is
    double worst = 0.0;
    finite_ = buf_[static_cast<std::size_t>(2 * dims_)] == 0.0;
    for (std::int32_t c = 0; c < dims_; ++c) {
      const double spread = buf_[static_cast<std::size_t>(2 * c + 1)] - -buf_[static_cast<std::size_t>(2 * c)];
      finite_ = finite_ && std::isfinite(spread);
      worst = spread > worst ? spread : worst;
    }
    disagreement_ = finite_ ? worst : std::numeric_limits<double>::quiet_NaN();
    stop_ = buf_[static_cast<std::size_t>(2 * dims_ + 1)] != 0.0;
  }
  bool finite() const { return finite_; }
  bool stop() const { return stop_; }
  double disagreement() const { return disagreement_; }

 private:
  std::int32_t dims_;
  std::vector<double> buf_;
  bool finite_ = true, stop_ = false;
  double disagreement_ = 0.0;
};

// rank 0's rows of states.csv: each kept row gathered from the blocks in rank order, which is the
// order's (index order, or another: then put back in index order)
class RowGather {
 public:
  RowGather(std::int32_t agents, std::int32_t dimensions, int ranks, int rank, bool gathering, const AgentOrder& order)
      : dims_(dimensions), rank_(rank), order_(order) {
    for (int r = 0; r < ranks; ++r) {
      const Block b = block_of(agents, r, ranks);
      counts_.push_back(b.size());
      displs_.push_back(b.begin);
    }
    // a whole row only where it is used: the other ranks, and rank 0 without states.csv, hold
    // their block alone
    const auto n = static_cast<std::size_t>(agents) * static_cast<std::size_t>(dimensions);
    if (rank == 0 && gathering) whole_.resize(n);
    if (rank == 0 && gathering && !order.by_index()) by_position_.resize(n);
  }
  // every rank: the row of `state` (its own agents), whole on rank 0 in index order
  std::span<const double> gather(const core::ConsensusState& state, std::int32_t own, double& mpi_seconds) {
    const auto n = whole_.size() / static_cast<std::size_t>(dims_);
    double* into = by_position_.empty() ? whole_.data() : by_position_.data();
    const auto start = Clock::now();
    for (std::int32_t c = 0; c < dims_; ++c)
      MPI_Gatherv(state.x(c).data(), own, MPI_DOUBLE, rank_ == 0 ? into + static_cast<std::size_t>(c) * n : nullptr,
                  counts_.data(), displs_.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    mpi_seconds += std::chrono::duration<double>(Clock::now() - start).count();
    if (!by_position_.empty())
      for (std::size_t c = 0; c < static_cast<std::size_t>(dims_); ++c)
        for (std::size_t p = 0; p < n; ++p)
          whole_[c * n + static_cast<std::size_t>(order_.agent_at(static_cast<std::int32_t>(p)))] = by_position_[c * n + p];
    return whole_;
  }

 private:
  std::int32_t dims_;
  int rank_;
  const AgentOrder& order_;
  std::vector<int> counts_, displs_;
  std::vector<double> whole_, by_position_;
};

// rank 0's states.csv: the rows it keeps
class StatesRows {
 public:
  StatesRows(std::int32_t agents, std::int32_t dimensions, int ranks, int rank, io::StatesWriter* states,
             const AgentOrder& order)
      : gather_(agents, dimensions, ranks, rank, rank == 0 && states, order), dims_(dimensions), rank_(rank),
        states_(states) {}
  // every rank, for a row states.csv keeps
  void gather(const core::ConsensusState& state, std::int32_t own, double& mpi_seconds) {
    const std::span<const double> all = gather_.gather(state, own, mpi_seconds);
    if (rank_ != 0 || !states_) return;
    const auto n = all.size() / static_cast<std::size_t>(dims_);
    states_->write_row(state.step(), state.gain(), state.disagreement(), all.first(n),
                       dims_ == 2 ? all.subspan(n, n) : std::span<const double>{});
  }

 private:
  RowGather gather_;
  std::int32_t dims_;
  int rank_;
  io::StatesWriter* states_;
};

// the mean of each coordinate of the final row, summed in index order as the single process's
// loop: along the ranks (rank r adds its block to rank r - 1's partial sum) in index order; in
// another order the blocks are not runs of the index, and rank 0 gathers the row to add it up
std::vector<double> final_means(const core::ConsensusState& state, std::int32_t own, std::int32_t agents, int rank,
                                int ranks, const AgentOrder& order, bool reordered, double& mpi_seconds) {
  std::vector<double> means;
  const std::int32_t dims = state.history().dimensions();
  if (reordered) {  // (only rank 0 holds the order)
    RowGather whole(agents, dims, ranks, rank, true, order);
    const std::span<const double> row = whole.gather(state, own, mpi_seconds);
    if (rank != 0) return means;
    const auto n = static_cast<std::size_t>(agents);
    for (std::size_t c = 0; c < static_cast<std::size_t>(dims); ++c) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) sum += row[c * n + i];
      means.push_back(sum / static_cast<double>(agents));
    }
    return means;
  }
  const auto start = Clock::now();
  for (std::int32_t c = 0; c < dims; ++c) {
    double sum = 0.0;
    if (rank > 0) MPI_Recv(&sum, 1, MPI_DOUBLE, rank - 1, 34, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const double* x = state.x(c).data();
    for (std::int32_t i = 0; i < own; ++i) sum += x[i];
    if (rank + 1 < ranks) MPI_Send(&sum, 1, MPI_DOUBLE, rank + 1, 34, MPI_COMM_WORLD);
    else if (rank != 0) MPI_Send(&sum, 1, MPI_DOUBLE, 0, 35, MPI_COMM_WORLD);
    if (rank == 0 && ranks > 1) MPI_Recv(&sum, 1, MPI_DOUBLE, ranks - 1, 35, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    means.push_back(sum / static_cast<double>(agents));
  }
  mpi_seconds += std::chrono::duration<double>(Clock::now() - start).count();
  return means;
}

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// this process's user and system CPU seconds so far (the profile's: a loaded machine's wall time
// says little of what a rank computes)
std::pair<double, double> cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return {s(u.ru_utime), s(u.ru_stime)};
}

bool announced = false;

}  // namespace

LoadAgreement agree_loaded(int code, std::uint64_t fingerprint) {
  // one reduction: max(code), max(f) and max(~f) = ~min(f); a failed load adds 0, 0 (no scene)
  const bool loaded = code == 0;
  std::uint64_t v[3] = {static_cast<std::uint64_t>(code), loaded ? fingerprint : 0, loaded ? ~fingerprint : 0};
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  return {.code = static_cast<int>(v[0]), .same = v[1] == ~v[2]};
}

int agree_outputs(const std::function<int()>& code) {
  // rank 0's word that it is ready, waited for by polling (a rank blocked in MPI would read its
  // stop flag too early); a millisecond between polls keeps the waiting ranks off the CPU
  int ready = 0;
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Ibcast(&ready, 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int all = code();
  MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return all;
}

void start_all(int code) {
  announced = true;
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
}
bool start_announced() { return announced; }
void finish_together() { MPI_Barrier(MPI_COMM_WORLD); }
int wait_for_start() {
  int code = 0;
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

// the block's model and the whole run's numbers the loop needs, taken from the whole model
struct RankRun::Impl {
  int rank = 0, ranks = 1;
  // the order the blocks are cut along: rank 0 keeps it (4 B per agent twice) to put rows back in
  // index order; the other ranks drop it once planned
  AgentOrder order;
  std::int64_t bandwidth = 0;  // of that order
  bool reordered = false;      // not index order
  std::string partition;       // metrics.json's distributed.partition: the order, and why (choose_order)
  HaloPlan plan;
  core::Consensus part;
  detail::Cadence cadence;    // when the halo moves (per-link delays: the shortest cross-rank link's)
  detail::LinkLayout links;   // where the block's links lie in the whole graph (a per-link network)
  std::int32_t agents = 0, dimensions = 1, history_depth = 0;
  double initial_disagreement = 0.0, threshold = 0.0;
  std::int64_t steps = 0, every = 1;
  bool states = false;
  Impl(const scene::Model& m, int r, int rs)
      : Impl(m, r, rs, choose_order(m.consensus.graph(), m.partition == scene::Partition::rcm, rs)) {}
  Impl(const scene::Model& m, int r, int rs, ChosenOrder chosen)
      : rank(r), ranks(rs), order(std::move(chosen.order)), bandwidth(chosen.bandwidth),
        partition(std::move(chosen.partition)), plan(plan_halo(m.consensus.graph(), r, rs, order)),
        part(detail::block_model(m.consensus, plan, local_graph(m.consensus.graph(), plan))),
        cadence(detail::exchange_cadence(m.consensus, order, rs)),
        links(detail::link_layout(m.consensus, part, plan, rs, !order.by_index())), agents(m.consensus.agents()),
        dimensions(m.consensus.dimensions()),
        history_depth(m.consensus.def().network.history_depth(m.consensus.delay())),
        initial_disagreement(m.consensus.initial_disagreement()), threshold(sim::threshold(m)), steps(m.steps),
        every(m.output.every), states(m.output.states) {
    reordered = !order.by_index();
    if (rank != 0) order = AgentOrder();
  }
};

RankRun::RankRun(const scene::Model& whole, int rank, int ranks) {
  if (detail::is_disk(whole)) disk_ = std::make_unique<detail::DiskPart>(whole, rank, ranks);
  else impl_ = std::make_unique<Impl>(whole, rank, ranks);
}
RankRun::~RankRun() = default;

metrics::Summary summarise(const scene::Model& model, const Measured& m) {
  const core::Consensus& cons = model.consensus;
  std::vector<double> initial_mean;
  for (std::int32_t c = 0; c < cons.dimensions(); ++c) {  // sim's means of x(0): in index order
    double sum = 0.0;
    for (double v : cons.initial(c)) sum += v;
    initial_mean.push_back(sum / static_cast<double>(cons.agents()));
  }
  // what the step loop measured, summarised as sim's Stepper does (the distributed subset: no
  // robots, no leader, no events, first order; a per-link network's part is link_counts.hpp's)
  metrics::Summary s = sim::consensus_summary(model, {.tracker = m.tracker,
                                                      .envelope = m.envelope,
                                                      .threshold = m.tracker.threshold(),
                                                      .last_step = m.last_step,
                                                      .divergence_step = m.divergence,
                                                      .initial_mean = std::move(initial_mean),
                                                      .final_mean = m.final_means,
                                                      .final_disagreement = m.final_disagreement,
                                                      .leader_initial_error = std::nullopt,
                                                      .leader_last_error = std::nullopt});
  const Traffic& t = m.traffic;
  s.split = metrics::SplitSummary{.ranks = t.ranks,
                                  .batch = t.batch,
                                  .exchanges = t.exchanges,
                                  .messages = t.messages,
                                  .bytes = t.bytes,
                                  .partition = t.partition,
                                  .bandwidth = t.bandwidth,
                                  .halo_agents = t.halo_agents};
  if (m.links) s.network = detail::network_summary(*m.links, cons.graph());
  if (m.disk_network) s.network = *m.disk_network;
  return s;
}

Measured Measured::before_first_row(metrics::Tracker tracker, metrics::Envelope envelope) {
  return {.tracker = std::move(tracker),
          .envelope = std::move(envelope),
          .last_step = 0,
          .divergence = std::nullopt,
          .final_means = {},
          .final_disagreement = 0.0,
          .traffic = {},
          .links = std::nullopt,
          .disk_network = std::nullopt};
}

Measured run(RankRun& whole_part, io::StatesWriter* states, const std::function<bool()>& stop_requested,
             sim::StepObserver* network) {
  // a fixed graph measures no connectivity here: a radio on it and link timeouts are refused
  if (const detail::DiskPart* disk = whole_part.disk()) return detail::run_disk(*disk, states, network, stop_requested);
  RankRun::Impl& r = whole_part.impl();
  const int rank = r.rank, ranks = r.ranks;
  const HaloPlan& plan = r.plan;
  const core::Consensus& part = r.part;
  const std::int32_t n = r.agents, dims = r.dimensions;
  core::ConsensusState state(part);
  const double initial = r.initial_disagreement;
  state.adopt_disagreement(part, initial, initial);  // a(0) from the whole run's δ(0)
  const std::int32_t own = plan.block.size();
  const detail::Cadence& cadence = r.cadence;
  const std::int32_t batch = cadence.batch;
  detail::HaloExchange halo(plan, dims, cadence.lead, batch);
  RowReduction reduction(dims);
  StatesRows rows(n, dims, ranks, rank, rank == 0 ? states : nullptr, r.order);
  double mpi_seconds = 0.0;
  const auto started = Clock::now();
  const auto cpu_started = cpu_seconds();

  Measured out = Measured::before_first_row(metrics::Tracker(r.threshold), metrics::Envelope(r.steps, r.history_depth));
  metrics::Tracker& tracker = out.tracker;
  metrics::Envelope& envelope = out.envelope;
  // every rank takes part in gathering the rows states.csv keeps; rank 0 writes them
  auto kept = [&](std::int64_t k) { return r.states && (k % r.every == 0 || k == r.steps); };
  auto observe_row = [&](std::int64_t k, double delta) {
    tracker.observe(k, delta);
    envelope.observe(k, delta);
    if (kept(k)) rows.gather(state, own, mpi_seconds);
  };

  std::optional<std::int64_t>& divergence = out.divergence;
  observe_row(0, initial);
  std::int64_t k = 0;
  while (k < r.steps) {
    halo.complete_due(state, k + 1);
    core::step_rows(part, state);
    reduction.reduce(state, own, stop_requested(), mpi_seconds);
    if (!reduction.finite()) {  // as the single process: no messages of the row that diverged
      divergence = k + 1;
      break;
    }
    state.prepare_next(part);
    if (cadence.same_step) halo.exchange_now(part, state, k + 1);
    ++k;
    state.adopt_disagreement(part, reduction.disagreement(), initial);
    if (reduction.stop()) {
      halo.drain();
      throw Interrupted{k};
    }
    observe_row(k, reduction.disagreement());
    if (cadence.same_step) continue;
    if (k % batch == 0) halo.post(state, k);
    else halo.progress();
  }
  halo.drain();
  if (!divergence) out.final_means = final_means(state, own, n, rank, ranks, r.order, r.reordered, mpi_seconds);
  out.links = detail::gather_link_counts(r.links, state, divergence ? *divergence - 1 : k, mpi_seconds);
  mpi_seconds += halo.mpi_seconds();

  std::int64_t traffic[3] = {halo.messages_per_exchange(), halo.bytes_per_exchange(),
                             static_cast<std::int64_t>(plan.halo.size())};
  MPI_Allreduce(MPI_IN_PLACE, traffic, 3, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  out.traffic = {.ranks = ranks,
                 .batch = batch,
                 .exchanges = halo.exchanges(),
                 .messages = traffic[0],
                 .bytes = traffic[1],
                 .partition = r.partition,
                 .bandwidth = r.bandwidth,
                 .halo_agents = traffic[2]};
  if (std::getenv("VIPRO_MPI_PROFILE")) {  // wall time and memory, for docs/distributed.md; never in the outputs
    const double total = std::chrono::duration<double>(Clock::now() - started).count();
    const auto cpu = cpu_seconds();
    std::fprintf(stderr,
                 "rank %d/%d: agents %d (halo %zu), %lld steps in %.3f s (CPU %.3f s user, %.3f s sys), MPI %.3f s "
                 "(%.1f %%), peak RSS %.1f MiB\n",
                 rank, ranks, own, plan.halo.size(), static_cast<long long>(k), total, cpu.first - cpu_started.first,
                 cpu.second - cpu_started.second, mpi_seconds, 100.0 * mpi_seconds / total,
                 static_cast<double>(peak_rss_kib()) / 1024.0);
  }
  out.last_step = k;
  out.final_disagreement = state.disagreement();
  return out;
}

}  // namespace vipro::distributed
