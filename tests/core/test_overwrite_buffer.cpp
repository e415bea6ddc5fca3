// OverwriteBuffer (the disk radio's candidates and chosen pairs): one buffer reused over sizes that
// grow and shrink must hold what a fresh std::vector filled the same way holds, keep what it held
// when it grows, and move only when its capacity is exceeded.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "vipro/core/large_pages.hpp"
#include "vipro/core/overwrite_buffer.hpp"

using vipro::core::OverwriteBuffer;

namespace {

// the values a pass of round r writes at size n
std::vector<std::uint64_t> pattern(std::size_t n, std::uint64_t r) {
  std::vector<std::uint64_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = (r << 40) ^ (i * 0x9E3779B97F4A7C15ull);
  return v;
}

}  // namespace

TEST_CASE("an overwrite buffer reused over changing sizes holds what fresh vectors hold", "[overwrite_buffer]") {
  OverwriteBuffer<std::uint64_t> buffer;
  const std::vector<std::size_t> sizes{0, 3, 1000, 17, 1000, 1001, 250000, 5, 600000, 600000, 12};
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    const std::size_t n = sizes[r];
    buffer.assign_unwritten(n);
    REQUIRE(buffer.size() == n);
    REQUIRE(buffer.capacity() >= n);
    const std::vector<std::uint64_t> fresh = pattern(n, r);
    for (std::size_t i = 0; i < n; ++i) buffer[i] = fresh[i];
    REQUIRE(std::vector<std::uint64_t>(buffer.data(), buffer.data() + n) == fresh);
  }
}

TEST_CASE("an overwrite buffer keeps its elements when it grows and its place while it has room", "[overwrite_buffer]") {
  OverwriteBuffer<std::int32_t> buffer;
  buffer.resize(100);
  for (std::int32_t i = 0; i < 100; ++i) buffer[static_cast<std::size_t>(i)] = 7 * i - 3;
  const std::size_t room = buffer.capacity();
  REQUIRE(room >= 125);  // a quarter to spare
  const std::int32_t* at = buffer.data();
  buffer.resize(room);  // within capacity: same place, same elements
  REQUIRE(buffer.data() == at);
  buffer.resize(10 * room);  // beyond: moved, the first 'room' elements kept (100 of them written)
  REQUIRE(buffer.size() == 10 * room);
  for (std::int32_t i = 0; i < 100; ++i) REQUIRE(buffer[static_cast<std::size_t>(i)] == 7 * i - 3);
  buffer.resize(4);  // shrinking keeps the first elements and the capacity
  REQUIRE(buffer.capacity() >= 10 * room);
  REQUIRE(buffer[3] == 18);
}

// resize_on_huge_pages (a graph's weights, grown with a swarm's links): what a plain resize gives,
// the old elements kept and the new ones the value, moving only beyond the capacity, with a quarter
// to spare
TEST_CASE("a vector resized on huge pages holds what a plain resize gives and grows with room", "[overwrite_buffer]") {
  std::vector<double> grown, plain;
  const std::vector<std::size_t> sizes{0, 5, 3, 600000, 600001, 700000, 10, 1000000};  // past 4 MiB: advised
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    const double value = 1.0 + static_cast<double>(r);
    const std::size_t before = grown.capacity();
    const double* at = grown.data();
    vipro::core::resize_on_huge_pages(grown, sizes[r], value);
    plain.resize(sizes[r], value);
    REQUIRE(grown == plain);
    if (sizes[r] <= before) REQUIRE(grown.data() == at);           // room enough: not moved
    else REQUIRE(grown.capacity() >= sizes[r] + sizes[r] / 4);  // moved, with a quarter to spare
    for (std::size_t i = 0; i < grown.size(); i += 99991) grown[i] = plain[i] = -static_cast<double>(i);  // kept next time
  }
}
