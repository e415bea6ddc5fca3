#pragma once
// Internal to the disk exchange (disk_exchange.cpp): a step whose rows changed lays each per-link
// array out again in place, moving the runs of old links between the edits whole (memmove speed).
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

#include "vipro/core/large_pages.hpp"

namespace vipro::core::detail {

// A run of old links between two edits: [from, from + count) of the old arrays is
// [to, to + count) of the new.
struct Run {
  std::size_t from, to, count;
};

// One per-link array laid out again in its own memory: `sections` blocks of old_count links become
// blocks of e_count (held: one per coordinate), each run moved whole. A link's new index grows with
// its old one, so a run moving left lands only on links already moved or dropped when those runs go
// first to last, and a run moving right only on links moved or free when they go last to first.
// The slots left over are the new pairs', written after. One array, not a second to copy into: half
// the memory a change of rows streams through, and no fresh pages but for growth.
template <typename T>
void shift_runs(std::vector<T>& v, const std::vector<Run>& runs, std::size_t sections, std::size_t old_count,
                std::size_t e_count) {
  resize_on_huge_pages(v, sections * std::max(old_count, e_count));
  T* p = v.data();
  const auto move = [&](std::size_t c, const Run& r, bool left) {
    const std::size_t src = c * old_count + r.from, dst = c * e_count + r.to;
    if (left ? dst < src : dst > src) std::memmove(p + dst, p + src, r.count * sizeof(T));
  };
  for (std::size_t c = 0; c < sections; ++c)
    for (const Run& r : runs) move(c, r, true);
  for (std::size_t c = sections; c-- > 0;)
    for (auto r = runs.rbegin(); r != runs.rend(); ++r) move(c, *r, false);
  v.resize(sections * e_count);
}

}  // namespace vipro::core::detail
