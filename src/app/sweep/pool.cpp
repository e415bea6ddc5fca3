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
      {
        std::lock_guard lock(m_);
        ++working_;  // before the thread exists: take() must not see every worker done before it starts
      }
      threads_.emplace_back([this] { work(); });
    } catch (const std::exception& e) {  // system_error (EAGAIN), or bad_alloc for its state
      {
        std::lock_guard lock(m_);
        --working_;
      }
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
    if (run >= runs_ || halt_ || stop_()) break;
    try {
      hand_in(run, job_(run));
      continue;
    } catch (const Stopped&) {  // a run's scene stopped loading: the sweep is interrupted, not failed
      halt_ = true;
    } catch (const std::exception& e) {
      std::lock_guard lock(m_);
      if (failure_.empty()) failure_ = "run " + std::to_string(run) + ": " + e.what();
      halt_ = true;
    }
    break;
  }
  {
    std::lock_guard lock(m_);
    --working_;
  }
  cv_.notify_all();  // the last runs, a failure or an interrupt: the caller need not wait for its 50 ms
}

void OrderedPool::hand_in(std::int64_t run, Record r) {
  bool wake = false;
  {
    std::lock_guard lock(m_);
    done_.emplace(run, std::move(r));
    wake = wake_caller();
  }
  if (wake) cv_.notify_all();
}

bool OrderedPool::wake_caller() const {
  return awaited_ >= 0 && done_.size() >= batch && done_.count(awaited_) > 0;
}

std::optional<Record> OrderedPool::take(std::int64_t run, const std::function<void()>& while_waiting) {
  std::unique_lock lock(m_);
  awaited_ = run;
  // a run already done is taken at once, so a caller woken for a batch takes it whole; one not
  // done yet is waited for until a batch is done with it (or nothing more is to come), or after a
  // 50 ms wait until it is done alone
  auto batch_ready = [&] { return done_.count(run) && (done_.size() >= batch || working_ == 0); };
  while (!done_.count(run) && !cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return batch_ready() || !failure_.empty(); })) {
    if (done_.count(run)) break;
    if (while_waiting) {
      lock.unlock();  // it may take a while (the GIL): the workers keep handing in rows meanwhile
      while_waiting();
      lock.lock();
    }
    if (done_.count(run)) break;
    if (stop_()) return std::nullopt;
  }
  awaited_ = -1;
  auto it = done_.find(run);
  if (it == done_.end()) return std::nullopt;
  Record r = std::move(it->second);
  done_.erase(it);
  return r;
}

bool OrderedPool::ready(std::int64_t run) const {
  std::lock_guard lock(m_);
  return done_.count(run) > 0;
}

std::string OrderedPool::failure() const {
  std::lock_guard lock(m_);
  return failure_;
}

}  // namespace vipro::app::sweep
