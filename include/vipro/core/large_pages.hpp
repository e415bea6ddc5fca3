#pragma once
// Large arrays on 2 MiB pages. At 10^6 agents a ring's CSR is 32 MB: in 4 KiB pages that is 8192
// page faults at its first touch, which perf measured at half of a one-step run (Graph::ring 51 %
// of `vipro run` with 10^6 agents, d = 70, 1 step, most of it in the kernel's fault path). On
// transparent huge pages (where the kernel allows them: its "madvise" mode is Debian's default)
// the whole 2 MiB pages inside the array fault once each.
#include <cstddef>
#include <vector>

namespace vipro::core {

// arrays of at least this many bytes are worth the hint
inline constexpr std::size_t large_pages_from = std::size_t{4} << 20;

// marks the whole 2 MiB pages inside [p, p + bytes) for transparent huge pages, before their first
// touch; a hint the kernel may refuse, which changes nothing. Below large_pages_from, does nothing.
void advise_huge_pages(const void* p, std::size_t bytes);

// v with room for n elements, its fresh buffer advised as above before anything is written to it
template <class T>
void reserve_on_huge_pages(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// v resized to n (value for what it gains), keeping what it holds; beyond its capacity, into a fresh
// buffer on huge pages with a quarter to spare: an array that grows a little at every step of a
// swarm moves every few steps, not at each, and faults its pages in 2 MiB at a time
template <class T>
void resize_on_huge_pages(std::vector<T>& v, std::size_t n, const T& value = T{}) {
  if (n > v.capacity()) {
    std::vector<T> room;
    reserve_on_huge_pages(room, n + n / 4);
    room.assign(v.begin(), v.end());
    v.swap(room);
  }
  v.resize(n, value);
}

}  // namespace vipro::core
