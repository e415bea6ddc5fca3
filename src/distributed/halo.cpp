// The halo exchange (halo.hpp).
#include "halo.hpp"

#include <chrono>

namespace vipro::distributed::detail {

namespace {
constexpr int halo_tag = 33;  // one tag: messages between two ranks arrive in the order sent

// wall time of MPI calls, for the profile only: the simulation never reads it
struct MpiClock {
  double& total;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~MpiClock() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};
}  // namespace

HaloExchange::HaloExchange(const HaloPlan& plan, std::int32_t coordinates, std::int32_t lead, std::int32_t batch)
    : plan_(plan), coordinates_(coordinates), lead_(lead), batch_(batch) {}

HaloExchange::~HaloExchange() {
  // an exception unwinds past a run: cancel nothing half-written into freed buffers
  for (Pending& p : pending_)
    if (!p.requests.empty()) MPI_Waitall(static_cast<int>(p.requests.size()), p.requests.data(), MPI_STATUSES_IGNORE);
}

void HaloExchange::post(const core::ConsensusState& state, std::int64_t last) {
  Pending p;
  if (!spare_.empty()) {
    p = std::move(spare_.back());
    spare_.pop_back();
  }
  p.first = last - batch_ + 1;
  p.out.resize(plan_.peers.size());
  p.in.resize(plan_.peers.size());
  p.requests.clear();
  const core::History& h = state.history();
  const std::int64_t per_row = coordinates_;
  MpiClock clock{mpi_seconds_};
  for (std::size_t q = 0; q < plan_.peers.size(); ++q) {
    const Peer& peer = plan_.peers[q];
    if (!peer.receive.empty()) {
      p.in[q].resize(static_cast<std::size_t>(batch_ * per_row) * peer.receive.size());
      p.requests.emplace_back();
      MPI_Irecv(p.in[q].data(), static_cast<int>(p.in[q].size()), MPI_DOUBLE, peer.rank, halo_tag, MPI_COMM_WORLD,
                &p.requests.back());
    }
    if (peer.send.empty()) continue;
    std::vector<double>& out = p.out[q];
    out.clear();
    for (std::int64_t s = p.first; s <= last; ++s)
      for (std::int32_t c = 0; c < coordinates_; ++c) {
        const double* row = h.row(s) + c * h.stride();
        for (std::int32_t j : peer.send) out.push_back(row[j]);
      }
    p.requests.emplace_back();
    MPI_Isend(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, peer.rank, halo_tag, MPI_COMM_WORLD,
              &p.requests.back());
  }
  pending_.push_back(std::move(p));
  ++exchanges_;
}

void HaloExchange::finish(core::ConsensusState* state, Pending& p) {
  {
    MpiClock clock{mpi_seconds_};
    MPI_Waitall(static_cast<int>(p.requests.size()), p.requests.data(), MPI_STATUSES_IGNORE);
  }
  p.requests.clear();
  if (!state) return;
  const std::int64_t stride = state->history().stride();
  for (std::size_t q = 0; q < plan_.peers.size(); ++q) {
    const Peer& peer = plan_.peers[q];
    const double* in = p.in[q].data();
    for (std::int64_t s = p.first; s < p.first + batch_; ++s)
      for (std::int32_t c = 0; c < coordinates_; ++c) {
        double* row = state->halo_row(s) + c * stride;
        for (std::int32_t j : peer.receive) row[j] = *in++;
      }
  }
}

void HaloExchange::complete_due(core::ConsensusState& state, std::int64_t k) {
  // computing x(k) reads row k - 1 - lead: the oldest exchange is due when it holds that row
  while (!pending_.empty() && pending_.front().first <= k - 1 - lead_) {
    finish(&state, pending_.front());
    spare_.push_back(std::move(pending_.front()));
    pending_.pop_front();
  }
}

void HaloExchange::exchange_now(const core::Consensus& part, core::ConsensusState& state, std::int64_t k) {
  post(state, k);
  complete_due(state, k + 1 + lead_);
  // the row as it now is, halo included, written back over itself: overwrite_current refreshes
  // what the delay-0 links hold from it (and its δ and gain, which the caller replaces)
  row_.clear();
  for (std::int32_t c = 0; c < coordinates_; ++c) {
    const auto x = state.x(c);
    row_.insert(row_.end(), x.begin(), x.end());
  }
  core::overwrite_current(part, state, row_);
}

void HaloExchange::progress() {
  if (pending_.empty() || pending_.back().requests.empty()) return;
  MpiClock clock{mpi_seconds_};
  int done = 0;
  Pending& p = pending_.back();
  MPI_Testall(static_cast<int>(p.requests.size()), p.requests.data(), &done, MPI_STATUSES_IGNORE);
}

void HaloExchange::drain() {
  for (Pending& p : pending_) finish(nullptr, p);
  pending_.clear();
}

std::int64_t HaloExchange::messages_per_exchange() const {
  std::int64_t m = 0;
  for (const Peer& p : plan_.peers) m += p.send.empty() ? 0 : 1;
  return m;
}

std::int64_t HaloExchange::bytes_per_exchange() const {
  std::int64_t b = 0;
  for (const Peer& p : plan_.peers)
    b += static_cast<std::int64_t>(p.send.size()) * batch_ * coordinates_ * static_cast<std::int64_t>(sizeof(double));
  return b;
}

}  // namespace vipro::distributed::detail
