#pragma once
// What the golden-image tests (tests/render, tests/figure) share: where the goldens live and how
// two images are compared.

#include <cstdlib>
#include <filesystem>

#include "vipro/render/encode.hpp"

namespace vipro::testing {

inline const std::filesystem::path golden_dir = std::filesystem::path(VIPRO_SOURCE_DIR) / "renders" / "golden";

// pixels where some channel differs by more than 32 of 255
inline int differing(const render::Image& a, const render::Image& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    for (std::size_t c = 0; c < 3; ++c)
      if (std::abs(static_cast<int>(a.rgb[i + c]) - static_cast<int>(b.rgb[i + c])) > 32) {
        ++n;
        break;
      }
  return n;
}

}  // namespace vipro::testing
