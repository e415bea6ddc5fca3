#pragma once
// Asking a long piece of library work whether to stop. SIGINT and SIGTERM are the application's
// (src/app/signals.hpp): it installs one check here, and the work that can run for minutes inside
// a library asks it at its natural boundaries (a random graph between rows and draws, a scene after
// its parse, the ffmpeg pipe while it waits, the figures between figures) and unwinds with Stopped.
// Header-only, so that every layer may ask without linking another; no check installed (a library
// user, a test) means never stop.

#include <atomic>
#include <stdexcept>

namespace vipro {

// the work was asked to stop; nothing it was writing is kept
struct Stopped : std::runtime_error {
  Stopped() : std::runtime_error("interrupted") {}
};

namespace stop {

using Check = bool (*)();
// one check for the process (a signal is process-wide by nature); read from any thread
inline std::atomic<Check> installed{nullptr};

inline void install(Check check) { installed.store(check, std::memory_order_relaxed); }
inline bool requested() {
  const Check check = installed.load(std::memory_order_relaxed);
  return check != nullptr && check();
}
inline void throw_if_requested() {
  if (requested()) throw Stopped();
}

}  // namespace stop
}  // namespace vipro
