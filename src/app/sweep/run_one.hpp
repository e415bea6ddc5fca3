#pragma once
// One run of a sweep, as vipro sweep and vipro.sweep both do it: the run's model, simulated into
// its record; a run whose scene the loader refuses (its random starts inside an obstacle, say)
// becomes a refused record instead of ending the sweep.

#include <cstdint>
#include <functional>

#include "models.hpp"
#include "plan.hpp"
#include "record.hpp"

namespace vipro::app::sweep {

using Simulate = std::function<metrics::Summary(const scene::Model&)>;

// dimensions: the header's (Models::first_accepted's model), for a refused row's empty fields
Record run_one(Models& models, const Plan& plan, std::int64_t run, bool physics, std::int32_t dimensions,
               const Simulate& simulate);

}  // namespace vipro::app::sweep
