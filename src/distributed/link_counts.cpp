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

// the whole graph's index of each of the block's links, from its key runs
std::vector<std::int64_t> whole_indices(const LinkLayout& layout) {
  std::vector<std::int64_t> at;
  at.reserve(static_cast<std::size_t>(layout.own_links));
  for (std::size_t r = 0; r < layout.runs.size(); ++r) {
    const std::uint64_t first = layout.runs[r].first;
    const std::uint64_t end = r + 1 < layout.runs.size() ? layout.runs[r + 1].first : static_cast<std::uint64_t>(layout.own_links);
    for (std::uint64_t e = first; e < end; ++e) at.push_back(static_cast<std::int64_t>(layout.runs[r].key + (e - first)));
  }
  return at;
}

// a reordered block's links are not a range of the whole CSR: every rank sends rank 0 its
// counters with their links' indices, and rank 0 puts each in its place
std::vector<std::int64_t> gather_by_index(const std::vector<std::int64_t>& own, const std::vector<std::int64_t>& index,
                                          std::int64_t links, int rank, int ranks) {
  int mine = static_cast<int>(own.size());
  std::vector<int> counts(rank == 0 ? static_cast<std::size_t>(ranks) : 0), displs(counts.size(), 0);
  MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::int64_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) displs[r] = static_cast<int>(total), total += counts[r];
  std::vector<std::int64_t> values(static_cast<std::size_t>(total)), where(static_cast<std::size_t>(total));
  MPI_Gatherv(own.data(), mine, MPI_INT64_T, values.data(), counts.data(), displs.data(), MPI_INT64_T, 0, MPI_COMM_WORLD);
  MPI_Gatherv(index.data(), mine, MPI_INT64_T, where.data(), counts.data(), displs.data(), MPI_INT64_T, 0, MPI_COMM_WORLD);
  std::vector<std::int64_t> all(rank == 0 ? static_cast<std::size_t>(links) : 0);
  for (std::size_t k = 0; k < values.size(); ++k) all[static_cast<std::size_t>(where[k])] = values[k];
  return all;
}

// Σ over every link of its ages' sum, as a double added link after link in CSR order, for a
// reordered graph. The terms are integers: while the exact total is at most 2^53 every partial sum
// of the single process's loop is an integer a double holds exactly, whatever the order, so the
// exact integer total is its sum to the bit; above that (never met in practice) rank 0 gathers the
// terms and adds them in CSR order.
double age_total_reordered(const LinkLayout& layout, const core::LinkState& links, const std::vector<std::int64_t>& index,
                           int rank, int ranks) {
  constexpr std::int64_t exact = std::int64_t{1} << 53;
  std::int64_t sums[2] = {0, 0};  // the total, and 1 where a rank's partial already passes 2^53
  for (std::int32_t e = 0; e < layout.own_links; ++e) sums[0] += links.age_sum[static_cast<std::size_t>(e)];
  if (sums[0] > exact) sums[0] = exact + 1, sums[1] = 1;
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);  // R (2^53 + 1) < 2^63
  if (sums[1] == 0 && sums[0] <= exact) return static_cast<double>(sums[0]);
  const std::vector<std::int64_t> own(links.age_sum.begin(), links.age_sum.begin() + layout.own_links);
  double total = 0.0;
  for (std::int64_t a : gather_by_index(own, index, layout.links, rank, ranks)) total += static_cast<double>(a);
  return total;
}

}  // namespace

LinkLayout link_layout(const core::Consensus& whole, const core::Consensus& part, const HaloPlan& plan, int ranks,
                       bool reordered) {
  LinkLayout out;
  out.active = whole.def().network.active();
  if (!out.active) return out;
  const core::Graph& g = whole.graph();
  const auto offset = [&](std::int32_t i) { return g.offsets()[static_cast<std::size_t>(i)]; };
  out.links = g.edge_count();
  out.own_links = static_cast<std::int32_t>(part.graph().offsets()[static_cast<std::size_t>(plan.block.size())]);
  out.reordered = reordered;
  if (reordered) {
    out.runs = part.def().network.link_keys;
    return out;
  }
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
  const std::vector<std::int64_t> index = layout.reordered ? whole_indices(layout) : std::vector<std::int64_t>{};
  c.age_total = layout.reordered ? age_total_reordered(layout, l, index, rank, ranks)
                                 : age_total_along_ranks(l, own_links, rank, ranks);

  // the per-link figures of a small graph: every block's counters, in link order
  if (layout.links <= sim::listed_links_max) {
    auto own = [&](const std::vector<std::int64_t>& v) { return std::vector<std::int64_t>(v.begin(), v.begin() + own_links); };
    auto gather = [&](const std::vector<std::int64_t>& mine) {
      return layout.reordered ? gather_by_index(mine, index, c.links, rank, ranks)
                              : gather_links(mine, layout.counts, layout.displs, c.links, rank);
    };
    std::vector<std::int64_t> own_sent;
    for (std::int32_t e = 0; e < own_links; ++e) own_sent.push_back(l.link_sent(static_cast<std::size_t>(e)));
    c.age_sum = gather(own(l.age_sum));
    c.age_max = gather(own(l.age_max));
    c.lost_per_link = gather(own(l.lost));
    c.sent_per_link = gather(own_sent);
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
