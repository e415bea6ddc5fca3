#pragma once
// What a scene needs that the split run (`mpirun -np R vipro run`, run.hpp) does not do yet. It
// asks the model alone, so it is built without MPI too (the distributed_refusal layer): the split
// run refuses with it, and `vipro analyze --ranks R` reports the same words ("split_refused").

#include <optional>
#include <string>

#include "vipro/scene/scene.hpp"

namespace vipro::distributed {

// in words, or nullopt when the scene can run over `ranks` ranks
std::optional<std::string> refusal(const scene::Model& model, int ranks);

}  // namespace vipro::distributed
