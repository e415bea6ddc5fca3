#include "vipro/navigation/orca.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vipro::navigation {

namespace {

constexpr double eps = 1e-12;

double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
Vec2 along(HalfPlane h) { return {-h.normal.y, h.normal.x}; }  // the boundary's direction

// The optimum on the boundary of plane i, inside the planes before it and the speed disc:
// closest to `target`, or furthest along `target` when `maximise` (then target is a direction).
// False when that part of the line is empty.
bool solve_on_line(std::span<const HalfPlane> planes, std::size_t i, Vec2 target, double max_speed, bool maximise,
                   Vec2& result) {
  const Vec2 p = planes[i].point, d = along(planes[i]);
  const double pd = dot(p, d);
  const double disc = pd * pd + max_speed * max_speed - dot(p, p);
  if (disc < 0.0) return false;  // the line misses the speed disc
  double lo = -pd - std::sqrt(disc), hi = -pd + std::sqrt(disc);
  for (std::size_t j = 0; j < i; ++j) {
    // (p + t d - p_j) · n_j >= 0  <=>  t (d · n_j) >= (p_j - p) · n_j
    const double rate = dot(d, planes[j].normal), need = dot(planes[j].point - p, planes[j].normal);
    if (std::fabs(rate) <= eps) {
      if (need > 0.0) return false;  // parallel and outside plane j
      continue;
    }
    if (rate > 0.0)
      lo = std::max(lo, need / rate);
    else
      hi = std::min(hi, need / rate);
    if (lo > hi) return false;
  }
  double t;
  if (maximise)
    t = dot(target, d) > 0.0 ? hi : lo;
  else
    t = std::clamp(dot(target - p, d), lo, hi);
  result = p + t * d;
  return true;
}

// Incremental 2-D program: returns the number of planes satisfied before the first that could
// not be (planes.size() on success); result holds the optimum of that prefix.
std::size_t solve(std::span<const HalfPlane> planes, Vec2 target, double max_speed, bool maximise, Vec2& result) {
  if (maximise)
    result = max_speed * target;
  else if (dot(target, target) > max_speed * max_speed)
    result = (max_speed / norm(target)) * target;
  else
    result = target;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (dot(result - planes[i].point, planes[i].normal) >= 0.0) continue;
    const Vec2 before = result;
    if (!solve_on_line(planes, i, target, max_speed, maximise, result)) {
      result = before;
      return i;
    }
  }
  return planes.size();
}

// No velocity satisfies every plane: minimise the worst violation s over (v, s). Each plane i
// whose violation exceeds the current worst moves the optimum onto its own boundary shifted by s,
// where plane j (j < i) reads (v - p_j)·n_j >= (v - p_i)·n_i: a half-plane with normal n_j - n_i.
Vec2 least_violation(std::span<const HalfPlane> planes, std::size_t first, Vec2 result, double max_speed) {
  double worst = 0.0;
  std::vector<HalfPlane> projected;
  for (std::size_t i = first; i < planes.size(); ++i) {
    const HalfPlane& hi = planes[i];
    if (dot(hi.point - result, hi.normal) <= worst) continue;
    projected.clear();
    for (std::size_t j = 0; j < i; ++j) {
      const HalfPlane& hj = planes[j];
      const Vec2 m = hj.normal - hi.normal;
      const double len = norm(m);
      if (len <= 1e-9) continue;  // the same direction: plane i is the binding one
      // x · m >= p_j · n_j - p_i · n_i
      const double c = dot(hj.point, hj.normal) - dot(hi.point, hi.normal);
      projected.push_back({(c / (len * len)) * m, (1.0 / len) * m});
    }
    Vec2 candidate;
    // maximise along n_i: the least violation of plane i on the projected planes
    if (solve(projected, hi.normal, max_speed, true, candidate) == projected.size()) result = candidate;
    worst = dot(hi.point - result, hi.normal);
  }
  return result;
}

}  // namespace

namespace {

// u, the shortest change of the relative velocity that leaves VO^τ_{A|B}, and n, the outward
// normal of the VO's boundary there
struct Escape {
  Vec2 u, n;
};

Escape escape(const Disc& a, const Disc& b, double horizon, double step, double parting_speed) {
  const Vec2 p = b.position - a.position;
  const Vec2 v = a.velocity - b.velocity;
  const double r = a.radius + b.radius;
  const double dist2 = dot(p, p);
  Vec2 u, n;
  if (dist2 > r * r) {
    const Vec2 w = v - (1.0 / horizon) * p;  // from the cut-off disc's centre
    const double wp = dot(w, p), w2 = dot(w, w);
    if (wp < 0.0 && wp * wp > r * r * w2) {
      // nearest the cut-off disc
      const double wl = std::sqrt(w2);
      n = (1.0 / wl) * w;
      u = (r / horizon - wl) * n;
    } else {
      // nearest a leg: the left one when v lies counter-clockwise of p
      const double leg = std::sqrt(dist2 - r * r);
      Vec2 d;
      if (cross(p, w) > 0.0) {
        d = (1.0 / dist2) * Vec2{p.x * leg - p.y * r, p.x * r + p.y * leg};
        n = {-d.y, d.x};
      } else {
        d = (1.0 / dist2) * Vec2{p.x * leg + p.y * r, -p.x * r + p.y * leg};
        n = {d.y, -d.x};
      }
      u = dot(v, d) * d - v;
    }
  } else {
    // overlapping: part within one step, or at parting_speed if that takes longer
    const double pl = std::sqrt(dist2);
    step = std::max(step, (r - pl) / parting_speed);
    const Vec2 w = v - (1.0 / step) * p;
    const double wl = norm(w);
    if (wl > eps)
      n = (1.0 / wl) * w;
    else  // the same place and speed: part along -p, or along +x when even p is zero
      n = pl > eps ? (-1.0 / pl) * p : Vec2{1.0, 0.0};
    u = (r / step - wl) * n;
  }
  return {u, n};
}

}  // namespace

HalfPlane orca_half_plane(const Disc& a, const Disc& b, double horizon, double step, double parting_speed,
                          double share) {
  const Escape e = escape(a, b, horizon, step, parting_speed);
  return {a.velocity + share * e.u, e.n};
}

HalfPlane avoid_static(const Disc& a, Vec2 point, double horizon, double step, double parting_speed) {
  const Escape e = escape(a, Disc{point, {0.0, 0.0}, 0.0}, horizon, step, parting_speed);
  return {a.velocity + e.u, e.n};
}

Vec2 best_velocity(std::span<const HalfPlane> planes, Vec2 preferred, double max_speed) {
  Vec2 result;
  const std::size_t done = solve(planes, preferred, max_speed, false, result);
  if (done < planes.size()) result = least_violation(planes, done, result, max_speed);
  return result;
}

double best_speed_along(std::span<const HalfPlane> planes, Vec2 axis, double wanted, double max_speed) {
  double lo = -max_speed, hi = max_speed;
  bool feasible = true;
  for (const HalfPlane& h : planes) {
    // (s axis - p) · n >= 0  <=>  s (axis · n) >= p · n
    const double rate = dot(axis, h.normal), need = dot(h.point, h.normal);
    if (std::fabs(rate) <= eps)
      feasible = feasible && need <= 0.0;
    else if (rate > 0.0)
      lo = std::max(lo, need / rate);
    else
      hi = std::min(hi, need / rate);
  }
  if (feasible && lo <= hi) return std::clamp(wanted, lo, hi);
  // The least worst violation max_j (p_j · n_j - s axis · n_j): convex and piecewise linear in s,
  // so its minimum lies at a bound or where two of the lines cross.
  auto worst = [&](double s) {
    double w = -std::numeric_limits<double>::infinity();
    for (const HalfPlane& h : planes) w = std::max(w, dot(h.point, h.normal) - s * dot(axis, h.normal));
    return w;
  };
  double best = -max_speed, best_worst = worst(best);
  auto consider = [&](double s) {
    if (!(s >= -max_speed && s <= max_speed)) return;
    const double w = worst(s);
    if (w < best_worst - 1e-12 || (w <= best_worst + 1e-12 && std::fabs(s - wanted) < std::fabs(best - wanted)))
      best = s, best_worst = w;
  };
  consider(max_speed);
  for (std::size_t i = 0; i < planes.size(); ++i)
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      const double ri = dot(axis, planes[i].normal), rj = dot(axis, planes[j].normal);
      if (std::fabs(ri - rj) <= eps) continue;
      consider((dot(planes[i].point, planes[i].normal) - dot(planes[j].point, planes[j].normal)) / (ri - rj));
    }
  return best;
}

bool satisfies(std::span<const HalfPlane> planes, Vec2 v, double slack) {
  return std::all_of(planes.begin(), planes.end(),
                     [&](const HalfPlane& h) { return dot(v - h.point, h.normal) >= -slack; });
}

}  // namespace vipro::navigation
