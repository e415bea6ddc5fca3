#pragma once
// The approach to a goal that stays put (a [[robot]] table's goal): the go-to law's speed profile
// v = k_distance · ρ is made for tracking a target that moves (the consensus), and on a fixed goal
// its exponential tail costs ln(v_max / (k_distance · at_target)) / k_distance, 2.3 s of every
// robot's arrival for the defaults (0.33 m to 0.01 m at 1.5/s). A robot bound for a fixed goal
// brakes instead as late as the braking guard assumes it can, at half the wheels' acceleration
// limit a:
//     v(ρ) = min(v_max, √(2 a ρ), K ρ),   K = √(2 a / ρ_near),  ρ_near = 4 · position_tolerance
// (the braking curve, then, inside ρ_near where the curve's slope would grow without bound, the
// line that meets it there: a gain K the wheel servo follows without overshoot for the defaults,
// K = 10/s against its 0.04 s lag). The heading law is go_to's. 0.5 m/s to 0.01 m then takes
// about 0.5 s instead of 2.3 s. Pure.

#include "vipro/physics/controller.hpp"

namespace vipro::navigation {

// the speed (m/s, >= 0) towards a fixed goal `rho` metres away
double arrival_speed(double rho, const physics::RobotsDef& def);

// go_to with arrival_speed's profile in place of k_distance · ρ
physics::WheelCommand arrive(const physics::Pose& pose, physics::Vec2 goal, const physics::RobotsDef& def);

}  // namespace vipro::navigation
