#pragma once
// The error a scene text (and its --set overrides) produces, as "line:column: message", or
// "no error" when it loads: what the scene tests compare against.
#include <string>
#include <vector>

#include "vipro/scene/scene.hpp"

namespace vipro::test {

inline std::string error_of(const std::string& text, std::vector<std::string> sets = {}) {
  try {
    scene::load_string(text, "s.toml", sets);
  } catch (const InputError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "no error";
}

}  // namespace vipro::test
