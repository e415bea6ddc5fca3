#pragma once
// robots.start = "free": random initial states whose robots would start inside an obstacle, across
// the arena's walls or on top of another robot are drawn again, robot by robot, from the scene's
// seed (counter-based draws keyed by the robot, its coordinate and the try), so the same scene and
// seed give the same starts on every machine. A start that fits is never moved: a scene whose
// draws all fit starts as with robots.start = "drawn". Pure: no Box2D.

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "vipro/physics/physics_def.hpp"

namespace vipro::physics {

// redraws per robot before the scene is refused
constexpr std::int32_t max_start_tries = 1000;

struct FreeStartDraw {
  double low = 0.0, high = 0.0;  // initial.low and initial.high: what each coordinate is drawn from
  // a uniform draw in [0, 1) for state entry `index` (robot · D + coordinate) at try 1, 2, ...: the
  // scene's counter-based draw of its seed (core::Stream::start), given here to keep layout pure
  std::function<double(std::uint64_t index, std::uint64_t attempt)> uniform;
};

// x0: the initial state, coordinate-major (D x N), redrawn in place; "" when every robot fits, else
// why not (the robot that found no free start in max_start_tries tries)
std::string free_starts(const PhysicsDef& physics, const RobotsDef& robots, std::int32_t agents,
                        std::span<double> x0, const FreeStartDraw& draw);

}  // namespace vipro::physics
