#pragma once
// Internal to distributed: the connectivity of a split disk run (disk_run.hpp), measured on rank 0
// by sim's own LinkWatch at the steps it measures. Every rank's link rows (its receivers' links,
// whether each works) are gathered and put in receiver order, the single process's, in one
// LinkState. The rows' version is the sum of the ranks' (each counts its own rewrites): it changes
// exactly when one process's would.

#include <cstdint>
#include <optional>
#include <vector>

#include "../sim/link_watch.hpp"
#include "vipro/core/connectivity.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::distributed::detail {

class DiskWatch {
 public:
  // owners: every rank's agents, ascending (cut_into_strips)
  DiskWatch(const scene::Model& whole, int rank, const std::vector<std::vector<std::int32_t>>& owners,
            const core::ConsensusState& state);

  // every rank, at row k once its exchange is done (collective at a measured step); rank 0: the
  // measurement, or null at a step not measured (as sim::LinkWatch::observe)
  const core::Connectivity* observe(std::int64_t k, const core::LinkState& links, double& mpi_seconds);

  // rank 0: metrics.json's connectivity
  metrics::NetworkSummary::Connectivity summary() const { return watch_->summary(); }

 private:
  const core::Connectivity* measure(std::int64_t k, std::int64_t version);

  const std::vector<std::vector<std::int32_t>>& owners_;
  int rank_;
  std::int64_t every_, last_step_;
  std::optional<sim::LinkWatch> watch_;
  std::optional<core::LinkState> rows_;  // rank 0: the whole run's links at the step measured
  std::vector<std::int64_t> degrees_, gathered_degrees_, degree_of_, offsets_;
  std::vector<std::uint8_t> works_, gathered_works_;
  std::vector<std::int32_t> gathered_senders_, senders_;
  std::vector<std::uint8_t> works_in_order_;
  std::vector<int> row_counts_, row_displs_, link_counts_, link_displs_;
};

}  // namespace vipro::distributed::detail
