#pragma once
// A buffer for arrays that a pass writes before anything reads them (the disk radio's Verlet
// candidates and each step's chosen pairs). std::vector::resize zeroes every element it adds, and
// the pass then overwrites them: at 4·10⁵ agents that was a second pass over ~50 MB at every
// growth, and the zeroing is what first touched (faulted in) the fresh pages. Here growing keeps
// what the buffer held, adds elements that hold nothing yet, and keeps its capacity, so a run
// whose arrays grow a little each time faults memory in once, when a pass first writes it; large
// buffers are advised onto huge pages before that.
#include <algorithm>
#include <cstddef>
#include <memory>
#include <type_traits>

#include "vipro/core/large_pages.hpp"

namespace vipro::core {

template <class T>
class OverwriteBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "elements that hold nothing until written must need no construction");

 public:
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

  // n elements: the first min(n, size()) as they were, the rest unwritten (write before reading)
  void resize(std::size_t n) {
    reserve(n);
    size_ = n;
  }
  // n elements, none written yet: what the buffer held is dropped, not copied to a fresh buffer
  void assign_unwritten(std::size_t n) {
    size_ = 0;
    resize(n);
  }
  // room for n without moving again; beyond the capacity, a quarter more (the arrays of a moving
  // swarm grow by a few per cent at a time)
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t room = n + n / 4;
    std::unique_ptr<T[]> fresh = std::make_unique_for_overwrite<T[]>(room);
    advise_huge_pages(fresh.get(), room * sizeof(T));
    std::copy_n(data_.get(), size_, fresh.get());
    data_ = std::move(fresh);
    capacity_ = room;
  }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace vipro::core
