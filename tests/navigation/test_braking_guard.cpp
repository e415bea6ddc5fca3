#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vipro/navigation/braking_guard.hpp"

using namespace vipro::navigation;
using vipro::physics::Vec2;

TEST_CASE("braking guard: two robots closing at the bound stop before the gap closes", "[navigation][guard]") {
  // both approach at the bound of their distance, reacting `lag` late, then braking at `decel`:
  // integrated finely, the centres never come within `keep`
  const double keep = 0.28, decel = 1.0, lag = 0.1, dt = 1e-4;
  for (double start : {0.3, 0.4, 0.6, 1.0, 2.0}) {
    const double c0 = std::min(0.5, approach_limit(start, keep, decel, lag));
    double d = start, c = c0, t = 0.0;
    while (c > 0.0) {
      d -= 2.0 * c * dt;  // the pair closes at twice each one's speed
      t += dt;
      if (t > lag) c -= decel * dt;  // after the reaction time, both brake
    }
    INFO("from " << start << " m at " << c0 << " m/s");
    CHECK(d >= keep - 1e-3);
    CHECK(d <= keep + 0.5 * (start - keep) + 1e-3 + (start > 0.9 ? 1.0 : 0.0));  // and the bound is not idle
  }
  CHECK(approach_limit(0.2, keep, decel, lag) == 0.0);  // already too close: only away
  CHECK(approach_limit(keep, keep, decel, lag) == 0.0);
}

TEST_CASE("braking guard: the speed is cut only towards a neighbour, and 0 always passes", "[navigation][guard]") {
  const std::vector<Approach> ahead = {{{1.0, 0.0}, 0.1}};
  CHECK(guarded_speed(0.5, {1.0, 0.0}, ahead) == Approx(0.1));     // straight at it: its bound
  CHECK(guarded_speed(-0.5, {1.0, 0.0}, ahead) == -0.5);           // backing away: free
  CHECK(guarded_speed(0.5, {0.0, 1.0}, ahead) == 0.5);             // sideways: free
  const double s45 = std::sqrt(0.5);
  CHECK(guarded_speed(0.5, {s45, s45}, ahead) == Approx(0.1 / s45));  // its component is bounded
  CHECK(guarded_speed(-0.5, {-1.0, 0.0}, ahead) == Approx(-0.1));  // reversing into it: bounded too
  // boxed in, front and back, at bound 0: standing still
  const std::vector<Approach> boxed = {{{1.0, 0.0}, 0.0}, {{-1.0, 0.0}, 0.0}};
  CHECK(guarded_speed(0.3, {1.0, 0.0}, boxed) == 0.0);
  CHECK(guarded_speed(-0.3, {1.0, 0.0}, boxed) == 0.0);
  CHECK(guarded_speed(0.0, {1.0, 0.0}, boxed) == 0.0);
  CHECK(guarded_speed(0.3, {1.0, 0.0}, {}) == 0.3);
}
