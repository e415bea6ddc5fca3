#include "pool.hpp"

#include <chrono>

#include "vipro/core/stop.hpp"

namespace vipro::app::sweep {

OrderedPool::OrderedPool(int threads, const Dealing& dealing, std::int64_t runs, Job job, std::function<bool()> stop)
    : dealing_(dealing), runs_(runs), job_(std::move(job)), stop_(std::move(stop)) {
  for (int t = 0; t < threads && dealing_.start < runs_; ++t) threads_.emplace_back([this] { work(); });
}

OrderedPool::~OrderedPool() {
  halt_ = true;
  for (auto& t : threads_) t.join();
}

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

std::optional<Record> OrderedPool::take(std::int64_t run) {
  std::unique_lock lock(m_);
  while (!cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return done_.count(run) || !failure_.empty(); }))
    if (stop_()) return std::nullopt;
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
