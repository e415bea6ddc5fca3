// A split disk run's rows each step: the boxes, δ(k), and the ghosts' rows (ghost_share.hpp).
#include "ghost_share.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vipro::distributed::detail {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

GhostShare::GhostShare(const scene::Model& whole, int rank, const std::vector<std::vector<std::int32_t>>& owners,
                       const sim::Radio& radio)
    : owners_(owners), radio_(radio), rank_(rank), ranks_(static_cast<int>(owners.size())),
      dims_(whole.consensus.dimensions()), range_(whole.consensus.def().network.radio.range),
      mine_(static_cast<std::size_t>(5 + 2 * dims_)), all_(mine_.size() * owners.size()), out_(owners.size()),
      in_(owners.size()),
      present_(static_cast<std::size_t>(whole.consensus.agents()), 0) {
  for (std::int32_t i : owners_[static_cast<std::size_t>(rank_)]) present_[static_cast<std::size_t>(i)] = 1;
}

// this rank's record: its box (lo x, hi x, lo y, hi y), then per coordinate the extremes of its
// rows (as core::step: lo and hi from the first own agent on), then 1 if a value is not finite
void GhostShare::gather_boxes(const core::ConsensusState& state, std::int64_t k, double& mpi_seconds) {
  const std::vector<std::int32_t>& own = owners_[static_cast<std::size_t>(rank_)];
  bool bad = false;
  for (std::int32_t c = 0; c < dims_; ++c) {
    const double* x = state.x(c).data();
    double lo = x[own.front()], hi = lo;
    for (std::int32_t i : own) {
      bad = bad || !std::isfinite(x[i]);
      lo = x[i] < lo ? x[i] : lo;
      hi = x[i] > hi ? x[i] : hi;
    }
    mine_[static_cast<std::size_t>(4 + 2 * c)] = lo, mine_[static_cast<std::size_t>(5 + 2 * c)] = hi;
  }
  where_.resize(own.size());
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = hi_x;
  for (std::size_t l = 0; l < own.size(); ++l) {
    const physics::Vec2 p = radio_.position(own[l], state.history(), k);
    where_[l] = p;
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  mine_[0] = lo_x, mine_[1] = hi_x, mine_[2] = lo_y, mine_[3] = hi_y;
  mine_.back() = bad ? 1.0 : 0.0;
  const auto start = Clock::now();
  MPI_Allgather(mine_.data(), static_cast<int>(mine_.size()), MPI_DOUBLE, all_.data(), static_cast<int>(mine_.size()),
                MPI_DOUBLE, MPI_COMM_WORLD);
  mpi_seconds += seconds_since(start);
}

GhostShare::Row GhostShare::share(core::ConsensusState& state, std::int64_t k, double& mpi_seconds) {
  gather_boxes(state, k, mpi_seconds);
  // δ(k) as core::step makes it: the largest spread, finite only if every value and every spread is
  Row row;
  double worst = 0.0;
  const std::size_t record = mine_.size();
  for (std::size_t r = 0; r < owners_.size(); ++r) row.finite = row.finite && all_[r * record + record - 1] == 0.0;
  for (std::int32_t c = 0; c < dims_; ++c) {
    double lo = all_[static_cast<std::size_t>(4 + 2 * c)], hi = all_[static_cast<std::size_t>(5 + 2 * c)];
    for (std::size_t r = 1; r < owners_.size(); ++r) {
      const double l = all_[r * record + static_cast<std::size_t>(4 + 2 * c)], h = all_[r * record + static_cast<std::size_t>(5 + 2 * c)];
      lo = l < lo ? l : lo;
      hi = h > hi ? h : hi;
    }
    const double spread = hi - lo;
    row.finite = row.finite && std::isfinite(spread);
    worst = spread > worst ? spread : worst;
  }
  row.disagreement = row.finite ? worst : std::numeric_limits<double>::quiet_NaN();
  if (row.finite) exchange_rows(state, k, mpi_seconds);  // no messages of a row that diverged
  return row;
}

// each other rank's ghosts among this rank's agents, and this rank's among theirs: one message
// each way between every two ranks whose boxes are within range (Box::near: both sides know it
// from the boxes gathered, so no counts travel first), (id, values) per agent, empty if none are
void GhostShare::exchange_rows(core::ConsensusState& state, std::int64_t k, double& mpi_seconds) {
  const std::vector<std::int32_t>& own = owners_[static_cast<std::size_t>(rank_)];
  const std::int64_t stride = state.history().stride();
  const double* row = state.history().row(k);
  const auto per_agent = static_cast<std::size_t>(1 + dims_);
  const auto box = [&](int r) {
    const double* b = all_.data() + static_cast<std::size_t>(r) * mine_.size();
    return Box{b[0], b[1], b[2], b[3]};
  };
  const Box mine = box(rank_);
  std::vector<MPI_Request>& requests = requests_;
  requests.clear();  // its room kept from step to step
  const auto start = Clock::now();
  for (int q = 0; q < ranks_; ++q) {
    std::vector<double>& out = out_[static_cast<std::size_t>(q)];
    out.clear();
    if (q == rank_ || !mine.near(box(q), range_)) continue;
    const Box theirs = box(q);
    for (std::size_t l = 0; l < own.size(); ++l) {
      if (!theirs.within(where_[l].x, where_[l].y, range_)) continue;
      out.push_back(static_cast<double>(own[l]));  // ids below 2^31: exact in a double
      for (std::int32_t c = 0; c < dims_; ++c) out.push_back(row[c * stride + own[l]]);
    }
    MPI_Isend(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, q, 0, MPI_COMM_WORLD, &requests.emplace_back());
    ++messages_, bytes_ += static_cast<std::int64_t>(out.size() * sizeof(double));
  }
  for (int q = 0; q < ranks_; ++q) {
    auto& in = in_[static_cast<std::size_t>(q)];
    in.clear();
    if (q == rank_ || !mine.near(box(q), range_)) continue;
    MPI_Status status;
    MPI_Probe(q, 0, MPI_COMM_WORLD, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &count);
    in.resize(static_cast<std::size_t>(count));
    MPI_Recv(in.data(), count, MPI_DOUBLE, q, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  mpi_seconds += seconds_since(start);
  for (std::int32_t g : ghosts_) present_[static_cast<std::size_t>(g)] = 0;
  ghosts_.clear();
  double* current = state.halo_row(k);
  for (const auto& in : in_)
    for (std::size_t at = 0; at < in.size(); at += per_agent) {
      const auto id = static_cast<std::int32_t>(in[at]);
      for (std::int32_t c = 0; c < dims_; ++c) current[c * stride + id] = in[at + 1 + static_cast<std::size_t>(c)];
      present_[static_cast<std::size_t>(id)] = 1;
      ghosts_.push_back(id);
    }
  ghosts_total_ += static_cast<std::int64_t>(ghosts_.size());
}

}  // namespace vipro::distributed::detail
