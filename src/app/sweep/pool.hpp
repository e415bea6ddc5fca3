#pragma once
// vipro sweep's ordered pool: threads compute this rank's runs, taking run indices in order, and
// take() hands the results back in run order whatever the thread count, so the CSV is the same on
// 1 or 64 threads.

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

 private:
  void work();
  void start(int threads);
  void halt_and_join();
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
  std::vector<std::thread> threads_;
};

}  // namespace vipro::app::sweep
