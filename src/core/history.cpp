#include "vipro/core/history.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vipro::core {

namespace {
constexpr std::int64_t line = 64 / sizeof(double);
}

void History::Free::operator()(double* p) const { std::free(p); }

std::int64_t History::stride_for(std::int32_t agents) { return (agents + line - 1) / line * line + padding; }

std::int64_t History::bytes(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row) {
  const std::int64_t rows = static_cast<std::int64_t>(depth) + 1 + (spare_row ? 1 : 0) + 1;  // + x(0)
  return rows * stride_for(agents) * dimensions * static_cast<std::int64_t>(sizeof(double));
}

History::History(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row,
                 std::span<const double> x0, bool huge_pages)
    : agents_(agents), dimensions_(dimensions), depth_(depth), stride_(stride_for(agents)) {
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
  storage_.reset(static_cast<double*>(std::aligned_alloc(align, size)));
  if (!storage_) throw std::bad_alloc();
#if !defined(__linux__) || !defined(MADV_HUGEPAGE)
  (void)huge_pages;
#else
  if (large) ::madvise(storage_.get(), size, MADV_HUGEPAGE);  // a hint: refused, it changes nothing
#endif
  double* base = storage_.get();
  const std::int64_t rows = bytes_needed / static_cast<std::int64_t>(sizeof(double)) / row_size();
  for (std::int64_t r = 0; r < rows; ++r)  // the padding only: the kernels may load it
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
