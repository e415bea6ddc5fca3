#pragma once
// The braking guard: the bound that keeps two robots' centres `keep` apart whatever ORCA's program
// asked for and however the robots lag behind it (a differential drive turns before it can move
// sideways; its wheels reach a new speed only at the acceleration limit). ORCA's half-planes
// hold for velocities the robots would keep for the whole horizon; the guard holds for the speeds
// they really drive, every Box2D step.
//
// Each robot of a pair bounds its own speed towards the other, c = v · e (e the unit vector from
// it to the other), by c(x), x = d − keep the gap left, so that both braking at `decel` stop
// before the gap closes even after a reaction `lag` at their present speeds:
//     2 c lag + 2 · c² / (2 decel) <= x   <=>   c <= −decel lag + √((decel lag)² + decel x).
// Both robots keep the same bound (d, e, keep are symmetric), so the pair closes at 2c at most.
// Moving away or sideways is never bounded, and standing still is always allowed: the guard can
// slow a robot but never trap it. Pure.

#include <span>

#include "vipro/physics/robot.hpp"

namespace vipro::navigation {

// the most a robot may move towards a neighbour `distance` away (m/s, >= 0)
double approach_limit(double distance, double keep, double decel, double lag);

// one neighbour's bound: speed along `towards` (unit, from the robot to the neighbour) <= `limit`
struct Approach {
  physics::Vec2 towards;
  double limit;
};

// the forward speed s (along the unit `heading`) nearest `speed` with s · (heading · towards) <=
// limit for every bound; 0 always satisfies them
double guarded_speed(double speed, physics::Vec2 heading, std::span<const Approach> bounds);

}  // namespace vipro::navigation
