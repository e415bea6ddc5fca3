// The disk's strips (include/vipro/distributed/strips.hpp): who owns whom, and the box test that
// decides which agents another rank's radio may pair.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "vipro/core/rng.hpp"
#include "vipro/distributed/strips.hpp"

using namespace vipro;

namespace {

struct Points {
  std::vector<double> x, y;
};

Points scattered(std::int32_t n, double width, double height, std::uint32_t seed) {
  core::NumpyRandom rng(seed);
  Points p;
  for (std::int32_t i = 0; i < n; ++i) p.x.push_back(rng.uniform(0.0, width)), p.y.push_back(rng.uniform(0.0, height));
  return p;
}

}  // namespace

TEST_CASE("distributed: strips cover every agent once, in ascending ids, with counts that differ by one at most") {
  for (const int ranks : {1, 2, 3, 4, 7}) {
    const Points p = scattered(101, 10.0, 3.0, 5);
    const auto strips = distributed::cut_into_strips(p.x, p.y, ranks);
    REQUIRE(strips.size() == static_cast<std::size_t>(ranks));
    std::vector<int> seen(101, 0);
    std::size_t smallest = 101, largest = 0;
    for (const auto& s : strips) {
      CHECK(std::is_sorted(s.begin(), s.end()));
      for (std::int32_t i : s) ++seen[static_cast<std::size_t>(i)];
      smallest = std::min(smallest, s.size()), largest = std::max(largest, s.size());
    }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
    CHECK(largest - smallest <= 1);
  }
}

TEST_CASE("distributed: strips are cut across the longer side, each strip's agents before the next one's") {
  for (const bool wide : {true, false}) {
    const Points p = wide ? scattered(200, 50.0, 2.0, 9) : scattered(200, 2.0, 50.0, 9);
    const std::vector<double>& along = wide ? p.x : p.y;
    const auto strips = distributed::cut_into_strips(p.x, p.y, 4);
    for (std::size_t r = 0; r + 1 < strips.size(); ++r) {
      double last = -1e300, next = 1e300;
      for (std::int32_t i : strips[r]) last = std::max(last, along[static_cast<std::size_t>(i)]);
      for (std::int32_t i : strips[r + 1]) next = std::min(next, along[static_cast<std::size_t>(i)]);
      CHECK(last <= next);
    }
  }
}

TEST_CASE("distributed: agents standing on one point are cut by id") {
  const std::vector<double> x(10, 1.0), y(10, -2.0);
  const auto strips = distributed::cut_into_strips(x, y, 3);
  CHECK(strips[0] == std::vector<std::int32_t>{0, 1, 2});
  CHECK(strips[1] == std::vector<std::int32_t>{3, 4, 5});
  CHECK(strips[2] == std::vector<std::int32_t>{6, 7, 8, 9});
}

TEST_CASE("distributed: a box holds every point within range of it, and not one far beyond") {
  const distributed::Box b{0.0, 4.0, -1.0, 1.0};
  CHECK(b.within(2.0, 0.0, 0.5));   // inside
  CHECK(b.within(4.5, 0.0, 0.5));   // range from an edge
  CHECK(b.within(-0.5, 0.0, 0.5));
  CHECK(b.within(2.0, 1.5, 0.5));
  const double corner = 0.5 / std::sqrt(2.0);
  CHECK(b.within(4.0 + corner, 1.0 + corner, 0.5));  // range from a corner
  CHECK_FALSE(b.within(4.0 + 0.36, 1.0 + 0.36, 0.5));  // 0.509 from the corner
  CHECK_FALSE(b.within(4.51, 0.0, 0.5));
  CHECK_FALSE(b.within(2.0, -1.51, 0.5));
}

TEST_CASE("distributed: cut_into_strips refuses x and y of different sizes") {
  const std::vector<double> x(3, 0.0), y(2, 0.0);
  CHECK_THROWS_AS(distributed::cut_into_strips(x, y, 2), std::invalid_argument);
}

TEST_CASE("distributed: two boxes are near when a point of one may be within range of the other, both ways") {
  const distributed::Box a{0.0, 1.0, 0.0, 1.0};
  const distributed::Box right{1.5, 3.0, 0.0, 1.0}, diagonal{1.3, 2.0, 1.3, 2.0}, far{1.6, 2.0, 1.6, 2.0};
  CHECK(a.near(right, 0.5));
  CHECK(right.near(a, 0.5));
  CHECK(a.near(diagonal, 0.5));  // 0.42 corner to corner
  CHECK_FALSE(a.near(far, 0.5));  // 0.85
  CHECK_FALSE(far.near(a, 0.5));
  CHECK_FALSE(a.near(distributed::Box{1.51, 2.0, 0.0, 1.0}, 0.5));
  CHECK(a.near(distributed::Box{0.2, 0.4, 0.2, 0.4}, 0.0));  // one inside the other
}
