#pragma once
// Internal: what `vipro analyze` refuses before any work, and the key each refusal points at
// (analyze_refusal.cpp): bad input gets file:line:column, as the scene loader's errors do.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::app {

// why the spectral analysis cannot take a scene ("" when it can), and the keys that make it so: the
// refusal points at the first of them the scene gave (scene::error_at)
struct AnalysisRefusal {
  std::string why;
  std::vector<std::string_view> keys;
  bool refused() const { return !why.empty(); }
  InputError error(const scene::Model& m) const { return scene::error_at(m, keys, why); }
};

analysis::LinearModel linear_model(const scene::Model& m, std::int32_t delay);
AnalysisRefusal beyond_analysis(const scene::Model& m);

}  // namespace vipro::app
