#pragma once
// Internal: a call whose work has phases no stop check can enter: `vipro.analyze`'s dense
// eigen-solves, seconds each for a few thousand agents, inside Eigen. Run in the calling thread,
// Ctrl-C would wait for the solve to end (7-17 s measured for 3000 agents). So the work runs in a
// thread of its own, and the calling thread waits for it with the GIL released, looking at
// Python's signals every 20 ms: on Ctrl-C it stops the work's token and raises KeyboardInterrupt
// at once. The work then ends at its next stop check (it writes nothing, so nothing is left
// half-done); it holds an EngineCall, so the interpreter's exit waits for it (engine_calls.hpp).

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "bindings.hpp"
#include "call_stop.hpp"
#include "engine_calls.hpp"
#include "interrupt.hpp"

namespace vipro::python {

// work() -> Result, run as above; its exception, if it threw one, is raised in the caller
template <class Result, class Work>
Result abandonable(Work work) {
  struct Shared {
    StopToken token;
    std::mutex mutex;
    std::condition_variable ended;
    bool done = false;  // under mutex
    std::optional<Result> result;
    std::exception_ptr error;
  };
  auto shared = std::make_shared<Shared>();
  auto call = std::make_shared<EngineCall>();  // with the GIL held: refused once the interpreter exits
  std::thread([shared, call, work = std::move(work)]() mutable {
    {
      WorkingFor working(shared->token);  // the libraries' stop check in this thread sees the token
      try {
        shared->result.emplace(work());
      } catch (...) {
        shared->error = std::current_exception();
      }
    }
    {
      std::lock_guard lock(shared->mutex);
      shared->done = true;
    }
    shared->ended.notify_all();
  }).detach();
  {
    py::gil_scoped_release unlocked;
    std::unique_lock lock(shared->mutex);
    while (!shared->ended.wait_for(lock, std::chrono::milliseconds(20), [&] { return shared->done; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          shared->token.stop();
          throw py::error_already_set();  // KeyboardInterrupt; the work stops at its next check
        }
      }
      lock.lock();
    }
  }
  if (shared->error) std::rethrow_exception(shared->error);
  return std::move(*shared->result);
}

}  // namespace vipro::python
