// The connectivity of a split disk run, measured on rank 0 (disk_watch.hpp).
#include "disk_watch.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>

namespace vipro::distributed::detail {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

DiskWatch::DiskWatch(const scene::Model& whole, int rank, const std::vector<std::vector<std::int32_t>>& owners,
                     const core::ConsensusState& state)
    : owners_(owners), rank_(rank), every_(whole.consensus.def().network.connectivity_every), last_step_(whole.steps) {
  if (rank_ != 0) return;
  watch_.emplace(whole);
  rows_.emplace(whole.consensus.graph(), state.history());
  int displ = 0;
  for (const auto& own : owners_) {
    row_counts_.push_back(static_cast<int>(own.size()));
    row_displs_.push_back(displ);
    displ += static_cast<int>(own.size());
  }
  link_counts_.resize(owners_.size());
  link_displs_.resize(owners_.size());
}

const core::Connectivity* DiskWatch::observe(std::int64_t k, const core::LinkState& links, double& mpi_seconds) {
  if (k % every_ != 0 && k != last_step_) return nullptr;
  const auto start = Clock::now();
  const core::Graph& g = links.graph();
  const std::vector<std::int32_t>& own = owners_[static_cast<std::size_t>(rank_)];
  degrees_.resize(own.size());
  for (std::size_t l = 0; l < own.size(); ++l) {
    const auto i = static_cast<std::size_t>(own[l]);
    degrees_[l] = g.offsets()[i + 1] - g.offsets()[i];
  }
  works_.resize(links.links());
  for (std::size_t e = 0; e < works_.size(); ++e) works_[e] = links.carried[e] && (links.up == nullptr || links.up[e]) ? 1 : 0;
  std::int64_t version = links.rows_version;
  MPI_Reduce(rank_ == 0 ? MPI_IN_PLACE : &version, &version, 1, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  int count = static_cast<int>(links.links());
  MPI_Gather(&count, 1, MPI_INT, link_counts_.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::size_t total = 0;
  if (rank_ == 0)
    for (std::size_t r = 0; r < owners_.size(); ++r) link_displs_[r] = static_cast<int>(total), total += static_cast<std::size_t>(link_counts_[r]);
  gathered_degrees_.resize(rank_ == 0 ? static_cast<std::size_t>(g.agents()) : 0);
  gathered_senders_.resize(total), gathered_works_.resize(total);
  MPI_Gatherv(degrees_.data(), static_cast<int>(own.size()), MPI_INT64_T, gathered_degrees_.data(), row_counts_.data(),
              row_displs_.data(), MPI_INT64_T, 0, MPI_COMM_WORLD);
  // a rank's links are its receivers' rows, ascending receiver, as the whole graph's are
  MPI_Gatherv(g.neighbours().data(), count, MPI_INT32_T, gathered_senders_.data(), link_counts_.data(), link_displs_.data(),
              MPI_INT32_T, 0, MPI_COMM_WORLD);
  MPI_Gatherv(works_.data(), count, MPI_UINT8_T, gathered_works_.data(), link_counts_.data(), link_displs_.data(),
              MPI_UINT8_T, 0, MPI_COMM_WORLD);
  mpi_seconds += std::chrono::duration<double>(Clock::now() - start).count();
  return rank_ == 0 ? measure(k, version) : nullptr;
}

// rank 0: the ranks' rows, gathered rank after rank, put in receiver order
const core::Connectivity* DiskWatch::measure(std::int64_t k, std::int64_t version) {
  const std::size_t n = gathered_degrees_.size(), total = gathered_senders_.size();
  degree_of_.assign(n, 0);
  for (std::size_t r = 0; r < owners_.size(); ++r)
    for (std::size_t l = 0; l < owners_[r].size(); ++l)
      degree_of_[static_cast<std::size_t>(owners_[r][l])] = gathered_degrees_[static_cast<std::size_t>(row_displs_[r]) + l];
  offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + degree_of_[i];
  senders_.resize(total), works_in_order_.resize(total);
  for (std::size_t r = 0; r < owners_.size(); ++r) {
    auto from = static_cast<std::size_t>(link_displs_[r]);
    for (std::int32_t i : owners_[r]) {
      const auto at = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(i)]);
      const auto d = static_cast<std::size_t>(degree_of_[static_cast<std::size_t>(i)]);
      std::copy_n(gathered_senders_.begin() + static_cast<std::ptrdiff_t>(from), d, senders_.begin() + static_cast<std::ptrdiff_t>(at));
      std::copy_n(gathered_works_.begin() + static_cast<std::ptrdiff_t>(from), d, works_in_order_.begin() + static_cast<std::ptrdiff_t>(at));
      from += d;
    }
  }
  core::LinkState& l = *rows_;
  l.receiver.resize(total);
  for (std::size_t i = 0; i < n; ++i)
    std::fill(l.receiver.begin() + offsets_[i], l.receiver.begin() + offsets_[i + 1], static_cast<std::int32_t>(i));
  l.dynamic_rows().swap_rows(offsets_, senders_);
  l.carried.swap(works_in_order_);
  l.up = nullptr;
  l.rows_version = version;
  return watch_->observe(k, l);
}

}  // namespace vipro::distributed::detail
