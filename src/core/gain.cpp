#include "vipro/core/gain.hpp"

#include <cmath>

namespace vipro::core {

std::string_view to_string(GainMode m) {
  switch (m) {
    case GainMode::constant: return "constant";
    case GainMode::adaptive: return "adaptive";
    case GainMode::local: return "local";
    case GainMode::age: return "age";
  }
  return "?";
}

void GainDef::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (mode == GainMode::constant) {
    if (!positive(value)) throw std::invalid_argument("gain.value must be a finite number > 0");
    return;
  }
  if (!positive(min)) throw std::invalid_argument("gain.min must be a finite number > 0");
  if (!positive(max)) throw std::invalid_argument("gain.max must be a finite number > 0");
  if (min > max) throw std::invalid_argument("gain.min must not exceed gain.max");
  if (mode == GainMode::age && !positive(age_scale)) throw std::invalid_argument("gain.age_scale must be > 0");
}

}  // namespace vipro::core
