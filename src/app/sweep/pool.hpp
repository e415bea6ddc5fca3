#pragma once
// vipro sweep's ordered pool: threads compute this rank's runs, taking run indices in order, and
// take() hands the results back in run order whatever the thread count, so the CSV is the same on
// 1 or 64 threads.
//
// The caller is woken in batches: a worker wakes it when the run it waits for is done and `batch`
// results are waiting, or when the workers have run out of runs; otherwise take() looks again
// every 50 ms. Woken once a run, the caller of the paper's 10 000 runs of 0.1 ms each cost a
// futex wake and an interrupt to the other core per run (docs/speed.md).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ranks.hpp"
#include "record.hpp"

namespace vipro::app::sweep {

class OrderedPool {
 public:
  using Job = std::function<Record(std::int64_t run)>;
  // stop: polled by the workers and by take() (an interrupt). Starts min(threads, this rank's
  // runs) threads; threads < 1 is an invalid_argument, and a thread that cannot be started a
  // runtime_error (the ones started are joined first).
  OrderedPool(int threads, const Dealing& dealing, std::int64_t runs, Job job, std::function<bool()> stop);
  ~OrderedPool();  // stops taking runs and joins
  OrderedPool(const OrderedPool&) = delete;
  OrderedPool& operator=(const OrderedPool&) = delete;

  // the result of `run` (one of this rank's); nullopt when a run failed or `stop` said so
  // while_waiting, if given, is called in the caller's thread every 50 ms until the run is done
  std::optional<Record> take(std::int64_t run, const std::function<void()>& while_waiting = {});
  std::string failure() const;  // "run N: what went wrong", empty if none
  // whether take(run) would return at once (run done): the caller may write on before it flushes
  bool ready(std::int64_t run) const;

  static constexpr std::size_t batch = 64;  // results that make a worker wake take()'s caller

 private:
  void work();
  void start(int threads);
  void halt_and_join();
  void hand_in(std::int64_t run, Record r);
  bool wake_caller() const;  // with m_ held
  Dealing dealing_;
  std::int64_t runs_;
  Job job_;
  std::function<bool()> stop_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::map<std::int64_t, Record> done_;
  std::atomic<std::int64_t> next_{0};  // this rank's next run, counted in owned() positions
  std::atomic<bool> halt_{false};
  std::string failure_;
  std::int64_t awaited_ = -1;  // the run take() waits for (-1: none)
  int working_ = 0;            // threads still taking runs
  std::vector<std::thread> threads_;
};

}  // namespace vipro::app::sweep
