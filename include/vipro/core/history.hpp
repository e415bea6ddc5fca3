#pragma once
// The delay history: x(0) and the last H + 1 rows x(k - H) .. x(k), where H is the history depth
// (the uniform delay d, or the longest link delay plus the jitter under a per-link network).
//
// Row k lives in slot k mod (H + 1). x(k+1) is written into the slot of x(k - H), the row nobody
// needs any more, or, when the update cannot write over what it reads, into a spare row that then
// takes that slot. A row is D coordinate blocks of `stride` doubles (N rounded up to a 64-byte line
// plus `padding`), each starting on a line: the kernels load whole aligned vectors and may read up
// to `padding` doubles past the last agent.
//
// Memory is taken but not cleared: a row that was never written is never read (the kernels read
// x(0), kept apart, while k - d < 0), so a run of 10^6 agents at d = 70 does not spend its start-up
// zeroing 570 MB. Only each block's padding is cleared.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vipro/core/assert.hpp"

namespace vipro::core {

class History {
 public:
  static constexpr std::int64_t padding = 8;  // doubles after each block's last agent

  // x0 is coordinate-major (D x N); huge_pages: back a large history with 2 MiB pages where the
  // kernel allows (fewer faults on first touch; history.cpp says where it was measured to help)
  History(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row, std::span<const double> x0,
          bool huge_pages = false);
  History(History&&) noexcept = default;
  History& operator=(History&&) noexcept = default;

  std::int32_t agents() const { return agents_; }
  std::int32_t dimensions() const { return dimensions_; }
  std::int32_t depth() const { return depth_; }            // H
  std::int64_t stride() const { return stride_; }          // doubles from one coordinate block to the next
  std::int64_t row_size() const { return stride_ * dimensions_; }
  std::int64_t slots() const { return static_cast<std::int64_t>(depth_) + 1; }

  // row k (k - H <= k <= the newest step); x(0) for k < 0
  const double* row(std::int64_t k) const {
    if (k < 0) return initial_;
    VIPRO_ASSERT(k <= newest_ + 1 && k >= newest_ - depth_, "a history row is one of the last H + 1 (or the next)");
    return ring_[static_cast<std::size_t>(k % slots())];
  }
  double* row(std::int64_t k) { return const_cast<double*>(static_cast<const History&>(*this).row(k)); }
  const double* initial() const { return initial_; }
  // the row in slot s (0 <= s <= H), for loops that track slots by subtraction instead of k mod (H + 1)
  const double* slot_row(std::int64_t s) const {
    VIPRO_ASSERT(s >= 0 && s < slots(), "a history slot is in 0..H");
    return ring_[static_cast<std::size_t>(s)];
  }
  // The step loop's accessors, which follow the newest row's slot instead of dividing by H + 1:
  // x(k), x(k - H) (x(0) while k < H), and where x(k+1) is written (the slot of x(k - H), or the
  // spare row); advance() then makes x(k+1) the newest row.
  const double* newest() const { return ring_[newest_slot_]; }
  const double* oldest() const { return newest_ >= depth_ ? ring_[oldest_slot()] : initial_; }
  double* next() { return spare_ ? spare_ : ring_[oldest_slot()]; }
  void advance() {
    const std::size_t slot = oldest_slot();
    if (spare_) std::swap(ring_[slot], spare_);
    newest_slot_ = slot;
    ++newest_;
  }
  // the slots' storage when there is no spare row (the rows then never move): slot s starts at
  // base() + s * row_size()
  const double* base() const { return ring_.empty() ? nullptr : ring_[0]; }

  // bytes a history of this shape takes
  static std::int64_t bytes(std::int32_t agents, std::int32_t dimensions, std::int32_t depth, bool spare_row);

 private:
  struct Free {
    std::size_t mapped;  // (set by the constructor) bytes of an anonymous mapping (munmap); 0: from aligned_alloc (free)
    void operator()(double* p) const;
  };
  static std::int64_t stride_for(std::int32_t agents);
  std::int32_t agents_ = 0, dimensions_ = 1, depth_ = 0;
  std::int64_t stride_ = 0;
  std::unique_ptr<double[], Free> storage_;  // 64-byte aligned; uncleared, or a fresh mapping (zero)
  std::vector<double*> ring_;                // slot s: row k with k mod (H + 1) = s           (H + 1)
  double* spare_ = nullptr;
  double* initial_ = nullptr;
  std::int64_t newest_ = 0;       // k, the newest row's step
  std::size_t newest_slot_ = 0;   // k mod (H + 1)
  std::size_t oldest_slot() const { return newest_slot_ + 1 == ring_.size() ? 0 : newest_slot_ + 1; }
};

}  // namespace vipro::core
