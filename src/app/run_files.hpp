#pragma once
// A run's folder read back into the Series its figures draw (vipro plot RUN_DIR): states.csv for
// the states, gain and δ, metrics.json for the verdicts and τ, robots.csv for the paths and
// tracking, network.csv for λ₂. What the files do not hold (the obstacles, the map from the plane
// back to states that the robots' δ needs, the scene's palette and figure keys) comes from the
// scene file, when it still loads.

#include <filesystem>
#include <optional>
#include <string>

#include "vipro/figure/series.hpp"
#include "vipro/render/render_def.hpp"

namespace vipro::app {

struct RunFiles {
  figure::Series series;
  std::optional<render::RenderDef> render;  // the scene's [render], when the scene loaded
  std::string note;                         // what was left out, and why ("" when nothing)
};

// `scene`: the scene file to read ("": the one metrics.json names). InputError (exit 2) for a
// folder that is not a run's, with the file and line of what is wrong.
RunFiles read_run_files(const std::filesystem::path& dir, const std::string& scene);

}  // namespace vipro::app
