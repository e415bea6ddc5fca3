#include "run_one.hpp"

#include <optional>
#include <utility>

namespace vipro::app::sweep {

Record run_one(Models& models, const Plan& plan, std::int64_t run, bool physics, std::int32_t dimensions,
               const Simulate& simulate) {
  auto values = plan.assignment(run);
  std::optional<scene::Model> model;
  try {
    model.emplace(models.model_for(values));
  } catch (const InputError& e) {  // the values are each valid (validated), their scene is not
    return refused(run, std::move(values), e.what(), physics, dimensions);
  }
  return from_run(run, std::move(values), simulate(*model), model->expect, physics);
}

}  // namespace vipro::app::sweep
