// vipro sweep's ordered pool and the dealing of runs to ranks (src/app/sweep/pool.cpp, ranks.hpp).
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <stdexcept>
#include <thread>

#include "sweep/pool.hpp"
#include "sweep/ranks.hpp"

using namespace vipro::app::sweep;

namespace {

Record numbered(std::int64_t run) {
  Record r;
  r.run = run;
  return r;
}

}  // namespace

TEST_CASE("dealing: owned_count counts the runs owned() gives each rank", "[sweep]") {
  for (int size : {1, 2, 3, 7})
    for (std::int64_t start : {0, 5, 16, 33})
      for (std::int64_t runs : {0, 1, 15, 16, 17, 31, 32, 33, 100, 161}) {
        std::int64_t total = 0;
        for (int rank = 0; rank < size; ++rank) {
          const Dealing d{.start = start, .ranks = {.rank = rank, .size = size}};
          std::int64_t owned = 0;  // counted the slow way: every position until past the end
          for (std::int64_t p = 0; d.owned(p) < runs; ++p) ++owned;
          CAPTURE(size, start, runs, rank);
          CHECK(d.owned_count(runs) == owned);
          total += owned;
        }
        CHECK(total == std::max<std::int64_t>(0, runs - start));  // each run once, on one rank
      }
}

TEST_CASE("pool: fewer than one thread is refused, not a pool that never hands back a run", "[sweep]") {
  auto job = [](std::int64_t run) { return numbered(run); };
  for (int threads : {0, -1})
    CHECK_THROWS_AS(OrderedPool(threads, Dealing{}, 4, job, [] { return false; }), std::invalid_argument);
}

TEST_CASE("pool: more threads than runs hands back every run in order", "[sweep]") {
  OrderedPool pool(64, Dealing{}, 3, [](std::int64_t run) { return numbered(run); }, [] { return false; });
  for (std::int64_t run = 0; run < 3; ++run) {
    const auto r = pool.take(run);
    REQUIRE(r);
    CHECK(r->run == run);
  }
}

TEST_CASE("pool: take's while_waiting runs in the caller's thread until the run is done", "[sweep]") {
  std::atomic<bool> release{false};
  int waits = 0;
  OrderedPool pool(1, Dealing{}, 1, [&](std::int64_t run) {
    while (!release) std::this_thread::yield();
    return numbered(run);
  }, [] { return false; });
  const auto r = pool.take(0, [&] {
    if (++waits == 3) release = true;  // the job ends only after three waits
  });
  REQUIRE(r);
  CHECK(waits >= 3);
}

TEST_CASE("pool: a run done while fewer than a batch are is handed back, the next still running", "[sweep]") {
  // run 2 ends only once the caller holds runs 0 and 1: were take() to wait for a batch (or for
  // every worker to end) before handing back a run that is done, it would never return run 1
  std::atomic<int> taken{0};
  OrderedPool pool(2, Dealing{}, 3, [&](std::int64_t run) {
    while (run == 2 && taken < 2) std::this_thread::yield();
    return numbered(run);
  }, [] { return false; });
  for (std::int64_t run = 0; run < 3; ++run) {
    const auto r = pool.take(run);
    REQUIRE(r);
    CHECK(r->run == run);
    ++taken;
  }
}

TEST_CASE("pool: many more runs than a batch come back in order, each once, on several threads", "[sweep]") {
  const std::int64_t runs = 5 * static_cast<std::int64_t>(OrderedPool::batch) + 3;
  for (int threads : {1, 3}) {
    OrderedPool pool(threads, Dealing{}, runs, [](std::int64_t run) { return numbered(run); }, [] { return false; });
    for (std::int64_t run = 0; run < runs; ++run) {
      const auto r = pool.take(run);
      REQUIRE(r);
      CHECK(r->run == run);
      if (run + 1 < runs) (void)pool.ready(run + 1);  // asks only; take() still returns it
    }
    CHECK(!pool.ready(runs));  // no such run
  }
}
