#pragma once
// Internal: the engine calls in progress, so that the interpreter never finalises under one.
// Every binding that runs the engine with the GIL released holds an EngineCall while it does. At
// exit, an atexit hook (it runs before Python finalises and kills the threads still running)
// raises the flag every run checks each step, and waits with the GIL released until no call is
// left: a daemon thread inside the engine would otherwise re-take the GIL during finalisation and
// be ended inside C++ frames (std::terminate, "terminate called without an active exception").

#include "bindings.hpp"

namespace vipro::python {

class EngineCall {
 public:
  EngineCall();  // with the GIL held; raises RuntimeError once the interpreter is exiting
  ~EngineCall();
  EngineCall(const EngineCall&) = delete;
  EngineCall& operator=(const EngineCall&) = delete;
};

// true once the interpreter exits: runs stop at their next step (lock-free, no GIL needed)
bool engines_stopping();

// registers the atexit hook that stops every run and waits for them (module.cpp)
void stop_engines_at_exit();

}  // namespace vipro::python
