#pragma once
// Optimal reciprocal collision avoidance (ORCA; van den Berg, Guy, Lin and Manocha, "Reciprocal
// n-body collision avoidance", 2011), written from the paper. Pure: no Box2D.
//
// Robot A, a disc of radius r_A at p_A moving with v_A, and B likewise. The velocity obstacle
// VO^τ_{A|B} is the set of relative velocities v_A - v_B that bring the discs into contact within
// τ seconds: a cone from the origin towards p_B - p_A, truncated by the disc of radius
// (r_A + r_B)/τ centred at (p_B - p_A)/τ. With u the shortest vector from v_A - v_B to the VO's
// boundary and n the boundary's outward normal there, A takes half the responsibility:
//
//   ORCA^τ_{A|B} = { v : (v - (v_A + u/2)) · n >= 0 }
//
// Discs that already overlap use the time step instead of τ, so that they part within one step
// (RVO2's choice for holonomic agents), or at parting_speed if that is slower: a wheeled robot
// cannot jump apart, and asking it to would leave no velocity to choose.
// A's new velocity is the one closest to its preferred velocity inside every half-plane and the
// disc |v| <= v_max (a 2-D linear program solved incrementally); when the half-planes leave no
// room, the velocity that violates the worst of them least.

#include <span>
#include <vector>

#include "vipro/physics/robot.hpp"

namespace vipro::navigation {

using physics::Vec2;

// { v : (v - point) · normal >= 0 }, |normal| = 1
struct HalfPlane {
  Vec2 point;
  Vec2 normal;
};

struct Disc {
  Vec2 position;  // m
  Vec2 velocity;  // m/s
  double radius;  // m
};

// A's half of the avoidance of B within `horizon` seconds (A's `share` of it: 1 when A gives way and
// B does nothing); overlapping discs part within `step` seconds or at `parting_speed`, whichever is
// slower
HalfPlane orca_half_plane(const Disc& a, const Disc& b, double horizon, double step, double parting_speed,
                          double share = 0.5);
// A's avoidance of a fixed point (an obstacle's point nearest A): all of it A's, as the point
// does not move: { v : (v - (v_A + u)) · n >= 0 }
HalfPlane avoid_static(const Disc& a, Vec2 point, double horizon, double step, double parting_speed);

// the velocity closest to `preferred` inside every half-plane with |v| <= max_speed; if there is
// none, the one with the least worst violation
Vec2 best_velocity(std::span<const HalfPlane> planes, Vec2 preferred, double max_speed);

// A speed along a unit `axis` (a differential-drive robot's heading: the only direction it can
// move without turning first): the s in [-max_speed, max_speed] closest to `wanted` with s·axis in
// every half-plane; if there is none, the s whose worst violation is least
double best_speed_along(std::span<const HalfPlane> planes, Vec2 axis, double wanted, double max_speed);

// whether v lies in every half-plane, up to `slack` m/s
bool satisfies(std::span<const HalfPlane> planes, Vec2 v, double slack = 1e-9);

}  // namespace vipro::navigation
