#pragma once
// Definitions of the Box2D co-simulation ([physics], [robots]). Plain structs with defaults, parsed
// and validated by the scene loader; the physics module (the only one that includes Box2D) reads them.

#include <cstdint>

namespace vipro::physics {

enum class Coupling {
  reference,  // the consensus runs on its own states and the robots track them
  feedback,   // the update uses the robots' measured positions
};

struct PhysicsDef {
  bool enabled = true;               // false: the consensus alone, no robots
  Coupling coupling = Coupling::reference;
  double period = 0.05;              // seconds of robot time per consensus step; > 0
  std::int32_t substeps = 4;         // Box2D steps per consensus step; 1..1000
  std::int32_t velocity_iterations = 8;  // Box2D solver iterations; 1..100
  std::int32_t position_iterations = 3;  // Box2D solver iterations; 1..100
};

enum class Mapping {
  lanes,  // 1-D state: robot i on its own lane, target (origin_x + scale x_i, lane_y_i)
  plane,  // 2-D state: the state is the target position
};

struct RobotsDef {
  Mapping mapping = Mapping::lanes;
};

}  // namespace vipro::physics
