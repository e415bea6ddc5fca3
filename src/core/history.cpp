#include "vipro/core/history.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vipro::core {

namespace {
constexpr std::int64_t line = 64 / sizeof(double);
}

void History::Free::operator()(double* p) const {
#if defined(__linux__)
  if (mapped) {
    ::munmap(p, mapped);
    return;
  }
#endif
  std::free(p);
}

namespace {

#if defined(__linux__)
// `size` bytes of fresh anonymous pages on a 2 MiB boundary (null when the kernel refuses): pages
// the kernel gives zeroed at their first touch, and only then, so rows a run never reaches are
// never faulted in. (aligned_alloc may hand back memory a sweep's earlier run freed, whose bytes
// are anything, so its rows' padding had to be cleared: a page fault per row, a 2 MiB page each.)
double* map_huge_aligned(std::size_t size, std::size_t huge) {
  void* p = ::mmap(nullptr, size + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t aligned = (at + huge - 1) / huge * huge;
  if (aligned > at) ::munmap(p, aligned - at);  // the head before the boundary and the tail after
  if (const std::size_t tail = at + size + huge - (aligned + size)) ::munmap(reinterpret_cast<void*>(aligned + size), tail);
  return reinterpret_cast<double*>(aligned);
}
#endif

}  // namespace

std::int64_t History::stride_for(std::int32_t agents) { return (agents + line - 1) / line * line + padding; }

std::int64_t History::bytes(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row) {
  const std::int64_t rows = static_cast<std::int64_t>(depth) + 1 + (spare_row ? 1 : 0) + 1;  // + x(0)
  return rows * stride_for(agents) * dimensions * static_cast<std::int64_t>(sizeof(double));
}

History::History(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row,
                 std::span<const double> x0, bool huge_pages)
    : agents_(agents), dimensions_(dimensions), depth_(depth), stride_(stride_for(agents)), storage_(nullptr, Free{0}) {
  const std::int64_t bytes_needed = bytes(agents, dimensions, depth, spare_row);
  // Large blocks come straight from the kernel as untouched pages. Each first touch of a 4 KiB page
  // is a fault, and at 10^6 agents and d = 70 the faults cost more than the steps; on 2 MiB pages
  // (transparent huge pages, where the kernel allows them) there are 512 times fewer. The caller
  // asks for them only where they were measured to help: under the windowed exchange, whose
  // gathers read scattered lines of many rows, they made BM_NetworkLossJitter/0/100000/0 slower
  // (65 against 108 M agent-updates/s in one run).
  constexpr std::size_t huge = std::size_t{2} << 20;
  const bool large = huge_pages && bytes_needed >= static_cast<std::int64_t>(2 * huge);
  const std::size_t align = large ? huge : 64;
  const std::size_t size = (static_cast<std::size_t>(bytes_needed) + align - 1) / align * align;
  bool zeroed = false;  // a fresh mapping: its padding already reads 0
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (large)
    if (double* p = map_huge_aligned(size, huge)) {
      storage_ = std::unique_ptr<double[], Free>(p, Free{size});
      ::madvise(p, size, MADV_HUGEPAGE);  // a hint: refused, it changes nothing
      zeroed = true;
    }
#else
  (void)huge_pages;
#endif
  if (!zeroed) storage_.reset(static_cast<double*>(std::aligned_alloc(align, size)));
  if (!storage_) throw std::bad_alloc();
  double* base = storage_.get();
  const std::int64_t rows = bytes_needed / static_cast<std::int64_t>(sizeof(double)) / row_size();
  for (std::int64_t r = 0; r < rows && !zeroed; ++r)  // the padding only: the kernels may load it
    for (std::int32_t c = 0; c < dimensions_; ++c) {
      double* block = base + r * row_size() + c * stride_;
      std::fill(block + agents_, block + stride_, 0.0);
    }
  for (std::int64_t s = 0; s < slots(); ++s) ring_.push_back(base + s * row_size());
  if (spare_row) spare_ = base + slots() * row_size();
  initial_ = base + (rows - 1) * row_size();
  const auto n = static_cast<std::size_t>(agents_);
  for (std::int32_t c = 0; c < dimensions_; ++c) {
    const auto from = x0.subspan(static_cast<std::size_t>(c) * n, n);
    std::copy(from.begin(), from.end(), initial_ + c * stride_);
    std::copy(from.begin(), from.end(), ring_[0] + c * stride_);
  }
}

}  // namespace vipro::core
