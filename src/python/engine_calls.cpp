#include "engine_calls.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace vipro::python {

namespace {

std::atomic<bool> stopping{false};
std::mutex calls_mutex;
std::condition_variable calls_ended;
int calls = 0;  // EngineCalls alive, under calls_mutex

// the atexit hook: with the GIL released, the runs in other threads can unwind (their law, their
// progress callback and their exceptions take the GIL) until the last EngineCall is gone
void stop_and_wait() {
  stopping.store(true, std::memory_order_relaxed);
  py::gil_scoped_release unlocked;
  std::unique_lock lock(calls_mutex);
  calls_ended.wait(lock, [] { return calls == 0; });
}

}  // namespace

EngineCall::EngineCall() {
  std::lock_guard lock(calls_mutex);
  if (stopping.load(std::memory_order_relaxed))
    throw std::runtime_error("vipro: the interpreter is exiting, the engine takes no new runs");
  ++calls;
}

EngineCall::~EngineCall() {
  std::lock_guard lock(calls_mutex);
  if (--calls == 0) calls_ended.notify_all();
}

bool engines_stopping() { return stopping.load(std::memory_order_relaxed); }

void stop_engines_at_exit() {
  py::module_::import("atexit").attr("register")(py::cpp_function(&stop_and_wait));
}

}  // namespace vipro::python
