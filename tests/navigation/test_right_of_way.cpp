#include <catch2/catch.hpp>
#include <cmath>

#include "vipro/navigation/right_of_way.hpp"

using vipro::navigation::gives_way;
using vipro::physics::Vec2;

TEST_CASE("right of way: of two robots head-on exactly one gives way, the same whoever asks", "[navigation][right_of_way]") {
  CHECK(gives_way({-0.5, 0.0}, {0.5, 0.0}));   // west gives way to east
  CHECK_FALSE(gives_way({0.5, 0.0}, {-0.5, 0.0}));
  CHECK(gives_way({0.0, -0.3}, {0.0, 0.4}));   // due north and south: south gives way
  CHECK_FALSE(gives_way({0.0, 0.4}, {0.0, -0.3}));
  CHECK_FALSE(gives_way({0.5, 0.0}, {0.3, 0.1}));   // not opposed: nobody
  CHECK_FALSE(gives_way({0.3, 0.1}, {0.5, 0.0}));
  CHECK_FALSE(gives_way({0.0, 0.0}, {0.5, 0.0}));   // no wish: nobody
  for (int k = 0; k < 360; ++k) {  // any opposed pair: exactly one of the two
    const double a = k * 3.141592653589793 / 180.0, b = a + 2.0 + 0.01 * k;
    const Vec2 p{std::cos(a), std::sin(a)}, q{0.4 * std::cos(b), 0.4 * std::sin(b)};
    if (p.x * q.x + p.y * q.y >= 0.0) continue;
    CHECK(gives_way(p, q) != gives_way(q, p));
  }
}
