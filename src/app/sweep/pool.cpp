#include "pool.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>

#include "vipro/core/stop.hpp"

namespace vipro::app::sweep {

OrderedPool::OrderedPool(int threads, const Dealing& dealing, std::int64_t runs, Job job, std::function<bool()> stop)
    : dealing_(dealing), runs_(runs), job_(std::move(job)), stop_(std::move(stop)) {
  if (threads < 1) throw std::invalid_argument("sweep: " + std::to_string(threads) + " threads: expected at least 1");
  start(static_cast<int>(std::min<std::int64_t>(threads, dealing_.owned_count(runs_))));
}

// a thread that fails to start leaves the ones started running: they are stopped and joined here,
// since the destructor does not run for a constructor that throws (and a joinable std::thread
// destroyed is std::terminate)
void OrderedPool::start(int threads) {
  threads_.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    try {
      threads_.emplace_back([this] { work(); });
    } catch (const std::exception& e) {  // system_error (EAGAIN), or bad_alloc for its state
      halt_and_join();
      throw std::runtime_error("sweep: could not start thread " + std::to_string(t + 1) + " of " +
                               std::to_string(threads) + " (" + e.what() + "); use fewer jobs");
    }
  }
}

void OrderedPool::halt_and_join() {
  halt_ = true;
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

OrderedPool::~OrderedPool() { halt_and_join(); }

void OrderedPool::work() {
  for (;;) {
    const std::int64_t run = dealing_.owned(next_.fetch_add(1));
    if (run >= runs_ || halt_ || stop_()) return;
    try {
      Record r = job_(run);
      std::lock_guard lock(m_);
      done_.emplace(run, std::move(r));
    } catch (const Stopped&) {  // a run's scene stopped loading: the sweep is interrupted, not failed
      halt_ = true;
      return;
    } catch (const std::exception& e) {
      std::lock_guard lock(m_);
      if (failure_.empty()) failure_ = "run " + std::to_string(run) + ": " + e.what();
      halt_ = true;
    }
    cv_.notify_all();
  }
}

std::optional<Record> OrderedPool::take(std::int64_t run, const std::function<void()>& while_waiting) {
  std::unique_lock lock(m_);
  while (!cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return done_.count(run) || !failure_.empty(); })) {
    if (while_waiting) {
      lock.unlock();  // it may take a while (the GIL): the workers keep handing in rows meanwhile
      while_waiting();
      lock.lock();
    }
    if (stop_()) return std::nullopt;
  }
  auto it = done_.find(run);
  if (it == done_.end()) return std::nullopt;
  Record r = std::move(it->second);
  done_.erase(it);
  return r;
}

std::string OrderedPool::failure() const {
  std::lock_guard lock(m_);
  return failure_;
}

}  // namespace vipro::app::sweep
