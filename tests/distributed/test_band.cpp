// The band kernel of a ring's or a path's block (src/distributed/band_law.cpp): which blocks are
// bands, that their model writes x(k+1) in place (no spare history row, as one process's ring
// kernel), and that it gives the CSR kernel's bits, stored over the row it reads.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "../../src/distributed/band_law.hpp"
#include "../../src/distributed/block_state.hpp"
#include "vipro/core/rng.hpp"
#include "vipro/distributed/partition.hpp"

using namespace vipro;
using distributed::detail::Band;

namespace {

core::Consensus model_of(core::Graph g, core::UpdateRule rule = core::UpdateRule::neighbor) {
  core::ConsensusDef def;
  const auto n = static_cast<std::size_t>(g.agents());
  def.graph = std::move(g);
  def.delay = 4;
  def.rule = rule;
  def.initial.resize(n);
  core::NumpyRandom(5).uniform(-1.0, 1.0, def.initial);
  return core::Consensus(std::move(def));
}

std::optional<Band> band_at(const core::Graph& g, int rank, int ranks) {
  const auto plan = distributed::plan_halo(g, rank, ranks);
  return distributed::detail::band_of(distributed::local_graph(g, plan), plan.block.size());
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("band: a ring's and a path's blocks are bands, a grid's and a custom graph's are not", "[distributed]") {
  const core::Graph ring = core::Graph::ring(40), path = core::Graph::path(40);
  for (int ranks : {2, 3, 4}) {
    for (int r = 0; r < ranks; ++r) {
      const auto b = band_at(ring, r, ranks);
      REQUIRE(b);
      CHECK(b->left >= b->own);
      CHECK(b->right >= b->own);
      const auto p = band_at(path, r, ranks);
      REQUIRE(p);
      CHECK((p->left < 0) == (r == 0));  // the path's first agent hears nobody on its left
      CHECK((p->right < 0) == (r == ranks - 1));
    }
  }
  CHECK_FALSE(band_at(core::Graph::grid(6, 6), 0, 2));
  CHECK_FALSE(band_at(core::Graph::complete(8), 1, 2));
}

TEST_CASE("band: a ring's block model writes in place, as one process's ring kernel", "[distributed]") {
  // before the band kernel a block ran the CSR kernel, which needs a spare history row
  for (auto rule : {core::UpdateRule::neighbor, core::UpdateRule::full}) {
    const core::Consensus whole = model_of(core::Graph::ring(30), rule);
    const auto plan = distributed::plan_halo(whole.graph(), 1, 3);
    const core::Consensus part =
        distributed::detail::block_model(whole, plan, distributed::local_graph(whole.graph(), plan));
    CHECK_FALSE(part.spare_row());
    CHECK(part.history_bytes() < whole.history_bytes());
  }
  const core::Consensus grid = model_of(core::Graph::grid(5, 6));
  const auto plan = distributed::plan_halo(grid.graph(), 0, 2);
  CHECK(distributed::detail::block_model(grid, plan, distributed::local_graph(grid.graph(), plan)).spare_row());
}

TEST_CASE("band: the band kernel gives the CSR kernel's bits, in place", "[distributed]") {
  // sizes around the vector width and the kernel's chunk of 1024; rank 0, a middle and the last
  for (std::int32_t n : {7, 13, 40, 2100, 4103}) {
    for (const core::Graph& g : {core::Graph::ring(n), core::Graph::path(n)}) {
      for (auto [rank, ranks] : {std::pair{0, 2}, std::pair{1, 3}, std::pair{1, 2}, std::pair{2, 3}}) {
        const auto plan = distributed::plan_halo(g, rank, ranks);
        const core::Graph local = distributed::local_graph(g, plan);
        const auto band = distributed::detail::band_of(local, plan.block.size());
        REQUIRE(band);
        const auto m = static_cast<std::size_t>(local.agents());
        std::vector<double> cur(m), del(m);
        core::NumpyRandom(static_cast<std::uint64_t>(n + rank)).uniform(-3.0, 3.0, cur);
        core::NumpyRandom(static_cast<std::uint64_t>(7 * n + rank)).uniform(-3.0, 3.0, del);
        for (auto rule : {core::UpdateRule::neighbor, core::UpdateRule::full}) {
          const auto csr = core::make_protocol(rule, local, {});
          std::vector<double> want(m);
          core::Delivered in;
          in.current = cur.data();
          in.delayed = del.data();
          in.gain = 0.3;
          const core::RowRange r_csr = csr->advance(local, in, want.data());
          // d > 0: x(k+1) over x(k - d); d = 0: over x(k), which is also x(k - d)
          for (bool d0 : {false, true}) {
            std::vector<double> row = d0 ? cur : del;
            std::vector<double> expect = want;
            if (d0) {
              in.delayed = cur.data();
              csr->advance(local, in, expect.data());
              in.delayed = del.data();
            }
            const core::RowRange r = distributed::detail::band_step(rule, *band, d0 ? row.data() : cur.data(), row.data(),
                                                                    row.data(), local.agents(), 0.3);
            for (std::size_t i = 0; i < m; ++i) REQUIRE(same_bits(row[i], expect[i]));
            double lo = row[0], hi = row[0];
            for (std::int32_t i = 0; i < band->own; ++i) {
              lo = std::min(lo, row[static_cast<std::size_t>(i)]);
              hi = std::max(hi, row[static_cast<std::size_t>(i)]);
            }
            CHECK(r.lo == lo);
            CHECK(r.hi == hi);
            CHECK(r.finite);
            (void)r_csr;
          }
        }
      }
    }
  }
}
