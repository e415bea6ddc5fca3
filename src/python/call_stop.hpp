#pragma once
// Internal: Ctrl-C in the phases of a call from Python that are not steps. The libraries ask the
// process's stop check (vipro/core/stop.hpp) in their long work outside the steps: a scene's load
// and its random graph, a sweep's planning and the validation of its values, the ffmpeg pipe while
// it waits, the figures. The extension installs that check once (install_stop_check); in a thread
// that called from Python and holds a CallStop, the check takes the GIL at most every 20 ms to run
// Python's signal handlers, so a Ctrl-C there stops the work as it stops a run between steps, and
// the call raises KeyboardInterrupt once the work has unwound. A thread working for such a call
// (a sweep's pool) sees the call's StopToken (WorkingFor). Without either, the check only stops
// work when the interpreter exits.

#include <chrono>
#include <optional>
#include <type_traits>

#include "bindings.hpp"
#include "engine_calls.hpp"
#include "interrupt.hpp"

namespace vipro::python {

class CallStop {
 public:
  explicit CallStop(StopToken& token);  // in the calling thread; the GIL held or not
  ~CallStop();
  CallStop(const CallStop&) = delete;
  CallStop& operator=(const CallStop&) = delete;

  // runs Python's signal handlers now (takes the GIL): true once one has raised (KeyboardInterrupt
  // is kept, and the token stopped)
  bool check_signals();
  // check_signals at most every 20 ms (the libraries' stop check may be asked once a row)
  bool poll();
  // with the GIL held: the kept KeyboardInterrupt, raised
  void raise_if_interrupted();
  const StopToken& token() const { return token_; }

 private:
  StopToken& token_;
  std::optional<py::error_already_set> interrupt_;
  std::chrono::steady_clock::time_point last_check_{};
  CallStop* outer_;
  const StopToken* working_for_outer_;
};

// a pool thread's job for a call: the libraries' stop check in this thread sees `token`
class WorkingFor {
 public:
  explicit WorkingFor(const StopToken& token);
  ~WorkingFor();
  WorkingFor(const WorkingFor&) = delete;
  WorkingFor& operator=(const WorkingFor&) = delete;

 private:
  const StopToken* outer_;
};

// the extension's stop check for the libraries (module.cpp, once)
void install_stop_check();

// work(stop) run with the GIL released, inside an EngineCall, its long phases stopped by Ctrl-C:
// the call raises KeyboardInterrupt once work has returned or unwound, whatever else it threw
template <class Work>
auto interruptible(StopToken& token, Work&& work) {
  CallStop stop(token);
  using Result = decltype(work(stop));
  std::conditional_t<std::is_void_v<Result>, bool, std::optional<Result>> result{};
  try {
    EngineCall call;
    py::gil_scoped_release unlocked;
    if constexpr (std::is_void_v<Result>)
      work(stop);
    else
      result.emplace(work(stop));
  } catch (...) {
    stop.raise_if_interrupted();
    throw;
  }
  stop.raise_if_interrupted();  // a signal the work saw as it ended
  if constexpr (!std::is_void_v<Result>) return std::move(*result);
}

}  // namespace vipro::python
