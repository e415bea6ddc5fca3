// The per-link network's summary over the ranks (link_counts.hpp).
#include "link_counts.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "vipro/sim/simulation.hpp"

namespace vipro::distributed::detail {

namespace {

constexpr int age_tag = 36;

// Σ over the block's links of their ages' sums, continued from rank r - 1's partial sum: rank 0
// ends with the single process's sum, term for term in CSR order
double age_total_along_ranks(const core::LinkState& links, std::int32_t own_links, int rank, int ranks) {
  double sum = 0.0;
  if (rank > 0) MPI_Recv(&sum, 1, MPI_DOUBLE, rank - 1, age_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  for (std::int32_t e = 0; e < own_links; ++e) sum += static_cast<double>(links.age_sum[static_cast<std::size_t>(e)]);
  if (rank + 1 < ranks) MPI_Send(&sum, 1, MPI_DOUBLE, rank + 1, age_tag, MPI_COMM_WORLD);
  else if (rank != 0) MPI_Send(&sum, 1, MPI_DOUBLE, 0, age_tag + 1, MPI_COMM_WORLD);
  if (rank == 0 && ranks > 1) MPI_Recv(&sum, 1, MPI_DOUBLE, ranks - 1, age_tag + 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return sum;
}

// one per-link counter of every block, in link order, on rank 0
std::vector<std::int64_t> gather_links(const std::vector<std::int64_t>& own, const std::vector<int>& counts,
                                       const std::vector<int>& displs, std::int64_t links, int rank) {
  std::vector<std::int64_t> all(rank == 0 ? static_cast<std::size_t>(links) : 0);
  MPI_Gatherv(own.data(), static_cast<int>(own.size()), MPI_INT64_T, all.data(), counts.data(), displs.data(),
              MPI_INT64_T, 0, MPI_COMM_WORLD);
  return all;
}

}  // namespace

LinkLayout link_layout(const core::Consensus& whole, const HaloPlan& plan, int ranks) {
  LinkLayout out;
  out.active = whole.def().network.active();
  if (!out.active) return out;
  const core::Graph& g = whole.graph();
  const auto offset = [&](std::int32_t i) { return g.offsets()[static_cast<std::size_t>(i)]; };
  out.links = g.edge_count();
  out.own_links = static_cast<std::int32_t>(offset(plan.block.end) - offset(plan.block.begin));
  if (out.links <= sim::listed_links_max)
    for (int r = 0; r < ranks; ++r) {
      const Block b = block_of(g.agents(), r, ranks);
      out.counts.push_back(static_cast<int>(offset(b.end) - offset(b.begin)));
      out.displs.push_back(static_cast<int>(offset(b.begin)));
    }
  return out;
}

std::optional<LinkCounts> gather_link_counts(const LinkLayout& layout, const core::ConsensusState& state,
                                             std::int64_t steps_run, double& mpi_seconds) {
  if (!layout.active) return std::nullopt;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const auto start = std::chrono::steady_clock::now();
  const core::LinkState& l = *state.links();
  const std::int32_t own_links = layout.own_links;

  LinkCounts c;
  c.links = layout.links;
  c.steps_run = steps_run;
  std::int64_t age_max = 0;
  for (std::int32_t e = 0; e < own_links; ++e) age_max = std::max(age_max, l.age_max[static_cast<std::size_t>(e)]);
  std::int64_t sums[2] = {l.messages_sent, l.messages_lost};
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : sums, sums, 2, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : &age_max, &age_max, 1, MPI_INT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
  c.messages = sums[0];
  c.lost = sums[1];
  c.max_age = age_max;
  c.age_total = age_total_along_ranks(l, own_links, rank, ranks);

  // the per-link figures of a small graph: every block's counters, in link order
  if (layout.links <= sim::listed_links_max) {
    auto own = [&](const std::vector<std::int64_t>& v) { return std::vector<std::int64_t>(v.begin(), v.begin() + own_links); };
    std::vector<std::int64_t> own_sent;
    for (std::int32_t e = 0; e < own_links; ++e) own_sent.push_back(l.link_sent(static_cast<std::size_t>(e)));
    c.age_sum = gather_links(own(l.age_sum), layout.counts, layout.displs, c.links, rank);
    c.age_max = gather_links(own(l.age_max), layout.counts, layout.displs, c.links, rank);
    c.lost_per_link = gather_links(own(l.lost), layout.counts, layout.displs, c.links, rank);
    c.sent_per_link = gather_links(own_sent, layout.counts, layout.displs, c.links, rank);
  }
  mpi_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (rank != 0) return std::nullopt;
  return c;
}

metrics::NetworkSummary network_summary(const LinkCounts& counts, const core::Graph& whole) {
  sim::FixedLinkCounts c{.links = counts.links,
                         .messages = counts.messages,
                         .lost = counts.lost,
                         .age_total = counts.age_total,
                         .max_age = counts.max_age};
  std::vector<std::int32_t> receivers;
  if (counts.links <= sim::listed_links_max) {
    for (std::int32_t i = 0; i < whole.agents(); ++i) receivers.insert(receivers.end(), whole.neighbours(i).size(), i);
    c.from = whole.neighbours();
    c.to = receivers;
    c.age_sum = counts.age_sum;
    c.age_max = counts.age_max;
    c.lost_per_link = counts.lost_per_link;
    c.sent_per_link = counts.sent_per_link;
  }
  return sim::fixed_link_summary(c, counts.steps_run);
}

}  // namespace vipro::distributed::detail
