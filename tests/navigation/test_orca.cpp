#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vipro/navigation/neighbour_grid.hpp"
#include "vipro/navigation/orca.hpp"

using namespace vipro::navigation;

namespace {

// a fixed stream of numbers in [lo, hi): the tests' cases, the same on every machine
struct Draws {
  std::uint64_t state;
  double operator()(double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  }
};

// the closest two discs come within [0, horizon] at constant velocities
double closest_approach(Vec2 pa, Vec2 va, Vec2 pb, Vec2 vb, double horizon) {
  const Vec2 p{pb.x - pa.x, pb.y - pa.y}, v{vb.x - va.x, vb.y - va.y};
  const double vv = dot(v, v);
  const double t = vv > 0.0 ? std::clamp(-dot(p, v) / vv, 0.0, horizon) : 0.0;
  return std::hypot(p.x + t * v.x, p.y + t * v.y);
}

}  // namespace

TEST_CASE("ORCA: two discs that each keep to their half-plane do not touch within the horizon", "[navigation][orca]") {
  Draws draw{1};
  int avoided = 0, kept = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double ra = draw(0.1, 0.3), rb = draw(0.1, 0.3), horizon = draw(0.5, 4.0), vmax = 1.0;
    Disc a{{0.0, 0.0}, {draw(-0.7, 0.7), draw(-0.7, 0.7)}, ra};
    const double angle = draw(0.0, 6.283185307179586), dist = ra + rb + draw(0.01, 3.0);
    Disc b{{dist * std::cos(angle), dist * std::sin(angle)}, {draw(-0.7, 0.7), draw(-0.7, 0.7)}, rb};
    // both head straight for the other's position: a collision course for most draws
    const Vec2 pref_a{b.position.x * 0.3, b.position.y * 0.3}, pref_b{-b.position.x * 0.3, -b.position.y * 0.3};
    const HalfPlane ha = orca_half_plane(a, b, horizon, 0.05, 0.5), hb = orca_half_plane(b, a, horizon, 0.05, 0.5);
    const Vec2 va = best_velocity(std::span(&ha, 1), pref_a, vmax), vb = best_velocity(std::span(&hb, 1), pref_b, vmax);
    if (closest_approach(a.position, pref_a, b.position, pref_b, horizon) < ra + rb) ++avoided;
    // (a half-plane can miss the speed disc: then neither promise holds)
    if (!satisfies(std::span(&ha, 1), va, 1e-9) || !satisfies(std::span(&hb, 1), vb, 1e-9)) continue;
    ++kept;
    CHECK(closest_approach(a.position, va, b.position, vb, horizon) >= ra + rb - 1e-7);
  }
  CHECK(avoided > 200);  // the preferred velocities did collide, often
  CHECK(kept > 1900);
}

TEST_CASE("ORCA's program: the closest feasible velocity, or the least worst violation", "[navigation][orca]") {
  Draws draw{2};
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<HalfPlane> planes;
    const int count = 1 + static_cast<int>(draw(0.0, 6.0));
    for (int k = 0; k < count; ++k) {
      const double a = draw(0.0, 6.283185307179586), off = draw(-0.8, 0.5);
      planes.push_back({{off * std::cos(a), off * std::sin(a)}, {std::cos(a), std::sin(a)}});
    }
    const Vec2 pref{draw(-1.5, 1.5), draw(-1.5, 1.5)};
    const Vec2 v = best_velocity(planes, pref, 1.0);
    CHECK(std::hypot(v.x, v.y) <= 1.0 + 1e-9);
    // brute force over a polar grid of the speed disc
    double best_gap = 1e9, best_worst = 1e9;
    for (int ri = 0; ri <= 200; ++ri)
      for (int ai = 0; ai < 720; ++ai) {
        const double r = ri / 200.0, a = ai * 6.283185307179586 / 720.0;
        const Vec2 q{r * std::cos(a), r * std::sin(a)};
        double worst = -1e9;
        for (const HalfPlane& h : planes) worst = std::max(worst, -dot({q.x - h.point.x, q.y - h.point.y}, h.normal));
        best_worst = std::min(best_worst, std::max(0.0, worst));
        if (worst <= 0.0) best_gap = std::min(best_gap, std::hypot(q.x - pref.x, q.y - pref.y));
      }
    if (satisfies(planes, v, 1e-9)) {
      ++feasible;
      CHECK(std::hypot(v.x - pref.x, v.y - pref.y) <= best_gap + 1e-9);
    } else {
      ++infeasible;
      CHECK(best_gap == 1e9);  // infeasible: the grid found no feasible point either
      double worst = -1e9;
      for (const HalfPlane& h : planes) worst = std::max(worst, -dot({v.x - h.point.x, v.y - h.point.y}, h.normal));
      CHECK(worst <= best_worst + 1e-9);
    }
  }
  CHECK(feasible > 50);  // both branches were tried
  CHECK(infeasible > 20);
}

TEST_CASE("a speed along the heading: the nearest feasible one, or the least worst violation", "[navigation][orca]") {
  Draws draw{3};
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<HalfPlane> planes;
    const int count = 1 + static_cast<int>(draw(0.0, 5.0));
    for (int k = 0; k < count; ++k) {
      const double a = draw(0.0, 6.283185307179586), off = draw(-0.6, 0.3);
      planes.push_back({{off * std::cos(a), off * std::sin(a)}, {std::cos(a), std::sin(a)}});
    }
    const double heading = draw(0.0, 6.283185307179586), wanted = draw(-1.0, 1.0), vmax = 0.5;
    const Vec2 axis{std::cos(heading), std::sin(heading)};
    const double s = best_speed_along(planes, axis, wanted, vmax);
    CHECK(std::fabs(s) <= vmax + 1e-12);
    auto worst = [&](double t) {
      double w = -1e9;
      for (const HalfPlane& h : planes) w = std::max(w, -dot({t * axis.x - h.point.x, t * axis.y - h.point.y}, h.normal));
      return w;
    };
    double best_gap = 1e9, least = 1e9;
    for (int k = -5000; k <= 5000; ++k) {
      const double t = vmax * k / 5000.0;
      least = std::min(least, worst(t));
      if (worst(t) <= 0.0) best_gap = std::min(best_gap, std::fabs(t - wanted));
    }
    if (worst(s) <= 1e-9) {
      ++feasible;
      CHECK(std::fabs(s - wanted) <= best_gap + 1e-9);
    } else {
      ++infeasible;
      CHECK(worst(s) <= least + 1e-9);
    }
  }
  CHECK(feasible > 50);
  CHECK(infeasible > 20);
}

TEST_CASE("the neighbour grid finds what all pairs find, nearest first", "[navigation]") {
  Draws draw{4};
  std::vector<Vec2> pts;
  for (int i = 0; i < 500; ++i) pts.push_back({draw(-10, 10), draw(-3, 3)});
  pts.push_back({400.0, 400.0});  // one far away: widens the cells, must not lose anyone
  NeighbourGrid grid;
  grid.rebuild(pts, 1.3);
  std::vector<std::size_t> got;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double d2 = (pts[j].x - pts[i].x) * (pts[j].x - pts[i].x) + (pts[j].y - pts[i].y) * (pts[j].y - pts[i].y);
      if (j != i && d2 <= 1.3 * 1.3) all.emplace_back(d2, j);
    }
    std::sort(all.begin(), all.end());
    grid.near(i, 8, got);
    REQUIRE(got.size() == std::min<std::size_t>(8, all.size()));
    for (std::size_t k = 0; k < got.size(); ++k) CHECK(got[k] == all[k].second);
  }
}
