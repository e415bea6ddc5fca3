#include "vipro/core/large_pages.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vipro::core {

void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < large_pages_from) return;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (at + huge - 1) / huge * huge, end = (at + bytes) / huge * huge;
  // a large buffer is mostly a mapping of its own (glibc's mmap threshold); where it lies in the
  // heap, the advice changes only how the pages are backed, never what they hold
  if (end > first) ::madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

}  // namespace vipro::core
