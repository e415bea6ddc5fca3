#pragma once
// Internal to distributed: the per-link network's part of metrics.json ("network") over the
// ranks. Each rank counts the messages of its own agents' links (its rows of the whole graph's
// CSR); rank 0 gathers the counters and makes the summary with sim's own function, so the file
// is the single process's: integer counts summed (exact), the ages' double sum taken along the
// ranks in link order, as one process's loop adds them.

#include <optional>

#include "vipro/core/consensus.hpp"
#include "vipro/distributed/partition.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::distributed::detail {

// every rank (collective); the summary on rank 0, nullopt on the others and without a network.
// steps_run: the summary's (rank 0's value is the one used)
std::optional<metrics::NetworkSummary> network_summary(const core::Consensus& whole, const HaloPlan& plan,
                                                       const core::ConsensusState& state, std::int64_t steps_run,
                                                       double& mpi_seconds);

}  // namespace vipro::distributed::detail
