#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vipro/navigation/turn_guard.hpp"

using namespace vipro::navigation;
using vipro::physics::Pose;

namespace {

constexpr double pi = 3.141592653589793;
const BoxShape chassis{0.10, 0.075};  // the default 0.20 m x 0.15 m box

// the corners of a box at pose p, counter-clockwise
std::vector<std::pair<double, double>> corners(const Pose& p) {
  std::vector<std::pair<double, double>> out;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  for (auto [u, v] : {std::pair{1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {1.0, -1.0}}) {
    const double lx = u * chassis.half_length, ly = v * chassis.half_width;
    out.emplace_back(p.x + c * lx - s * ly, p.y + s * lx + c * ly);
  }
  return out;
}

// independently of the separating axes: whether a point lies inside the box at p
bool inside(const Pose& p, double x, double y) {
  const double c = std::cos(p.theta), s = std::sin(p.theta), dx = x - p.x, dy = y - p.y;
  return std::fabs(c * dx + s * dy) < chassis.half_length && std::fabs(-s * dx + c * dy) < chassis.half_width;
}

// points spaced 1 mm along the outline of the box at p
std::vector<std::pair<double, double>> outline(const Pose& p) {
  std::vector<std::pair<double, double>> pts;
  const auto k = corners(p);
  for (int e = 0; e < 4; ++e) {
    const auto [x0, y0] = k[e];
    const auto [x1, y1] = k[(e + 1) % 4];
    const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 1e-3);
    for (int t = 0; t <= n; ++t) pts.emplace_back(x0 + (x1 - x0) * t / n, y0 + (y1 - y0) * t / n);
    }
    return pts;
}

// the boxes' true distance, brute force: the nearest two of their outlines' points
double outline_distance(const Pose& a, const Pose& b) {
  const auto pa = outline(a), pb = outline(b);
  double best = 1e9;
  for (const auto& [x, y] : pa)
    for (const auto& [u, v] : pb) best = std::min(best, std::hypot(x - u, y - v));
  return best;
}

}  // namespace

TEST_CASE("turn guard: the separating-axis gap of two boxes", "[navigation][turn]") {
  CHECK(box_gap({0, 0, 0}, {0.0, 0.2, 0}, chassis) == Approx(0.05));         // side by side: 0.2 - 0.15
  CHECK(box_gap({0, 0, 0}, {0.3, 0.0, 0}, chassis) == Approx(0.1));          // nose to tail: 0.3 - 0.2
  CHECK(box_gap({0, 0, 0}, {0.0, 0.2, pi / 2}, chassis) == Approx(0.025));   // one turned across: 0.2 - 0.075 - 0.1
  // deterministic poses round a box at the origin: the gap is negative exactly when the boxes
  // overlap (a point of one's outline inside the other), and never more than their true distance
  for (int k = 0; k < 60; ++k) {
    const double angle = 0.37 * k + 0.1, r = 0.121 + 0.004 * k;
    const Pose a{0.0, 0.0, 0.11 * k + 0.05}, b{r * std::cos(angle), r * std::sin(angle), -0.23 * k};
    const double gap = box_gap(a, b, chassis);
    bool overlap = false;
    for (const auto& [x, y] : outline(b)) overlap = overlap || inside(a, x, y);
    for (const auto& [x, y] : outline(a)) overlap = overlap || inside(b, x, y);
    INFO("pose " << k << ": gap " << gap);
    CHECK((gap < 0.0) == overlap);
    if (!overlap) CHECK(gap <= outline_distance(a, b) + 1e-9);
  }
}

TEST_CASE("turn guard: a turn that would touch a close neighbour is blocked, one that opens the gap is not", "[navigation][turn]") {
  const Pose me{0.0, 0.0, 0.0};
  const std::vector<Pose> beside = {{0.05, 0.17, 0.0}};  // 0.02 m gap: no contact yet
  // a quarter turn swings the nose (0.1 m) towards it: blocked; away from it lies backwards (-x)
  const TurnVerdict v = judge_turn(me, pi / 2, beside, chassis, 0.035);
  CHECK(v.blocked);
  CHECK(v.away == -1.0);
  CHECK(judge_turn(me, -pi / 2, beside, chassis, 0.035).blocked);  // the tail swings too
  CHECK_FALSE(judge_turn(me, 0.0, beside, chassis, 0.035).blocked);  // keeping the heading: free
  // far enough apart, even a quarter turn leaves the gap
  CHECK_FALSE(judge_turn(me, pi / 2, std::vector<Pose>{{0.0, 0.3, 0.0}}, chassis, 0.035).blocked);
  // turned 30 degrees, close to a neighbour: turning back towards the neighbour's heading opens the gap
  const Pose skew{0.0, 0.0, pi / 6};
  const std::vector<Pose> ahead = {{0.0, 0.19, 0.0}};
  REQUIRE(box_gap(skew, ahead[0], chassis) < 0.035);
  CHECK_FALSE(judge_turn(skew, -pi / 12, ahead, chassis, 0.035).blocked);
  CHECK(judge_turn(skew, pi / 12, ahead, chassis, 0.035).blocked);
}
