#pragma once
// VIPRO_ASSERT(condition, what): an internal invariant (a history slot in range, a graph's offsets
// rising, a link index inside its arrays). Checked in debug builds (the debug and asan presets,
// where NDEBUG is unset), where a broken one stops the process with the file, line and what it
// means; compiled away in release builds, where the condition is not evaluated. Never for input:
// bad input is an InputError with its position, in every build.
#include <cstdio>
#include <cstdlib>

namespace vipro::detail {

[[noreturn]] inline void assertion_failed(const char* condition, const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: vipro internal error: %s (%s does not hold)\n", file, line, what, condition);
  std::abort();
}

}  // namespace vipro::detail

#ifdef NDEBUG
#define VIPRO_ASSERT(condition, what) static_cast<void>(sizeof(static_cast<bool>(condition)))
#else
#define VIPRO_ASSERT(condition, what) \
  ((condition) ? static_cast<void>(0) : ::vipro::detail::assertion_failed(#condition, what, __FILE__, __LINE__))
#endif
